"""The ``contcore`` command: list, run, demo, show, plot, report, resume, continue.

Problems and recipes come from the plugin manager (entry-point group ``contcore``); this
module knows none of them by import.  Every setting is checked against the recipe's
declared options before a study folder is created; a bad one is reported in one line with
exit status 2.  The numerics, matplotlib and networkx are imported only by the commands
that need them, so ``contcore --help`` stays fast.
"""

from __future__ import annotations

import argparse
import json
import logging
import shutil
import sys
from pathlib import Path

from contcore.errors import ContcoreError, ProblemSpecError, did_you_mean


class UsageError(ProblemSpecError):
    """A command-line argument that argparse refused (reported like every other bad input)."""


class _Parser(argparse.ArgumentParser):
    """argparse, reporting a bad argument in one line (exit status 2, no usage block)."""

    def error(self, message):
        raise UsageError(f"{message} (see `{self.prog} --help`)")


def parse_value(text: str):
    """``"0.7:1.1"`` -> (0.7, 1.1); numbers -> int/float; ``true``/``false``; else the string.

    Used for recipes of third-party packages that declare no option types.
    """
    if ":" in text:
        return tuple(parse_value(part) for part in text.split(":"))
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(text.lower(), text)


def parse_settings(items) -> dict:
    """``["eps=0.03", "Omega=0.7:1.1"]`` -> ``{"eps": "0.03", "Omega": "0.7:1.1"}`` (text, typed later)."""
    out = {}
    for item in items or ():
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise ProblemSpecError(f"--set expects name=value (e.g. --set eps=0.02), got {item!r}")
        out[name.strip()] = value.strip()
    return out


def _event_values(name: str, text: str, pairs: bool) -> dict:
    """``"Omega:0.9:1.0"`` -> ``{"Omega": (0.9, 1.0)}`` (``stop``, ``uz``; ``bounds`` with ``pairs``)."""
    parts = [part.strip() for part in text.split(":")]
    try:
        values = tuple(float(v) for v in parts[1:])
    except ValueError:
        values = ()
    if not parts[0] or not values or (pairs and len(values) != 2):
        example = "Omega:0.9:1.05" if pairs else "Omega:1.05 (or amp.x1:0.2:0.3)"
        raise ProblemSpecError(f"--set {name}={text!r}: expected NAME:{'lo:hi' if pairs else 'v1[:v2...]'}, "
                               f"e.g. --set {name}={example}")
    return {parts[0]: values}


def _weights(text: str) -> dict:
    """``"T:0,Omega:2"`` -> ``{"T": 0.0, "Omega": 2.0}`` (``parameter_weights``; the names and
    values are checked by the run, :func:`contcore.step_norm.check_weights`)."""
    out = {}
    for pair in text.split(","):
        name, sep, value = (part.strip() for part in pair.partition(":"))
        try:
            weight = float(value)
        except ValueError:
            weight = None
        if not sep or not name or weight is None or name in out:
            raise ProblemSpecError(f"--set parameter_weights={text!r}: expected NAME:w[,NAME:w...] with one "
                                   "weight per active parameter, e.g. --set parameter_weights=T:0")
        out[name] = weight
    return out


def run_arguments(texts: dict) -> tuple:
    """``--set`` texts of ``resume`` / ``continue`` -> ``(run arguments, switch options)``.

    Fields of :class:`~contcore.settings.Settings` (``max_steps=50``) are parsed by
    :func:`parse_value`; ``stop``, ``uz`` (``NAME:v1:v2``) and ``bounds`` (``NAME:lo:hi``) become
    the run's dictionaries, ``parameter_weights`` (``NAME:w[,NAME:w...]``, e.g. ``T:0``) the
    weights of active parameters in its step norm (:mod:`contcore.step_norm`); every other name
    is a switch option (``amplitude=2e-3``, ``ntst=30``: :func:`contcore.restart.plan_from`),
    checked by the switch that takes it.
    """
    from contcore.restart import RUN_ARGUMENTS, run_argument_names

    arguments, options = {}, {}
    for name, text in texts.items():
        if name == "parameter_weights":
            arguments[name] = _weights(text)
        elif name in RUN_ARGUMENTS:
            arguments[name] = _event_values(name, text, pairs=name == "bounds")
        elif name in run_argument_names():
            arguments[name] = parse_value(text)
        else:
            options[name] = parse_value(text)
    return arguments, options


def _plugin_manager():
    """The plugin manager; each package that failed to load is reported once on stderr."""
    from contcore.plugin_manager import get_plugin_manager, skipped_plugins

    pm = get_plugin_manager()
    for name, reason in skipped_plugins(pm):
        print(f"contcore: warning: plugin {name!r} skipped: {reason}", file=sys.stderr)
    return pm


def _lookup(pm, problem: str, recipe: str | None):
    """The problem entry and (if ``recipe``) the recipe entry; unknown names get suggestions."""
    from contcore.plugin_manager import problems, recipes

    known = problems(pm)
    if problem not in known:
        raise ProblemSpecError(f"no problem {problem!r}; {did_you_mean(problem, known)}installed problems: "
                               f"{', '.join(sorted(known))}")
    if recipe is None:
        return known[problem], None
    own = {r: e for (p, r), e in recipes(pm).items() if p == problem}
    if recipe not in own:
        raise ProblemSpecError(f"no recipe {recipe!r} for problem {problem!r}; {did_you_mean(recipe, own)}"
                               f"its recipes: {', '.join(sorted(own))}")
    return known[problem], own[recipe]


def _is_study(path: Path) -> bool:
    return (path / "study.json").exists()


def _prepare_folder(out: Path, overwrite: bool) -> bool:
    """Check that ``out`` may receive a new study; return whether it has to be created."""
    if out.exists() and not out.is_dir():
        raise ProblemSpecError(f"--out {out}: is a file; give a folder")
    if out.is_dir() and any(out.iterdir()):
        if not _is_study(out):
            raise ProblemSpecError(f"--out {out}: folder is not empty and not a study; give a new folder")
        if not overwrite:
            raise ProblemSpecError(f"--out {out}: a study is already there; give another folder or pass "
                                   "--overwrite to replace it")
        from contcore.study_lock import StudyLock

        lock = StudyLock(out)
        lock.acquire()  # a study another process is writing is never removed under it
        try:
            shutil.rmtree(out)
        finally:
            lock.release()
    return not out.exists()


def cmd_list(args) -> int:
    from contcore.plugin_manager import executors, problems, recipes, toolboxes

    pm = _plugin_manager()
    print("toolboxes:")
    for name, entry in sorted(toolboxes(pm).items()):
        print(f"  {name:10s} {entry.description}")
    print("problems:")
    for name, entry in sorted(problems(pm).items()):
        params = ", ".join(f"{k}={v}" for k, v in entry.parameters.items())
        print(f"  {name:10s} {entry.description}\n             parameters: {params}\n             outputs: {', '.join(entry.outputs)}")
    print("recipes (contcore run PROBLEM RECIPE --help lists their options):")
    for (prob, name), entry in sorted(recipes(pm).items()):
        print(f"  {prob} {name:12s} {entry.description}")
    ex = executors(pm)
    if ex:
        print("executors:")
        for name, entry in sorted(ex.items()):
            print(f"  {name:10s} {entry.description}")
    return 0


def run_help(problem_entry, recipe_entry) -> str:
    """The text of ``contcore run PROBLEM RECIPE --help``."""
    lines = [f"contcore run {problem_entry.name} {recipe_entry.name}: {recipe_entry.description}", ""]
    if recipe_entry.help:
        lines.append(recipe_entry.help)
    else:
        lines.append("problem parameters (--set name=value):")
        lines += [f"  {k} = {v}" for k, v in problem_entry.parameters.items()]
        lines.append("recipe options: not declared by its package")
    lines += ["", f"outputs: {', '.join(problem_entry.outputs)}",
              "other arguments: --out FOLDER, --overwrite, --workers N, --executor NAME, --progress-every SECONDS"]
    return "\n".join(lines)


def _run_recipe(problem: str, recipe: str, settings: dict, out: Path, overwrite: bool = False,
                every: float = 10.0) -> int:
    pm = _plugin_manager()
    problem_entry, entry = _lookup(pm, problem, recipe)
    if entry.check is not None:
        checked = entry.check(settings)
    else:
        checked = {k: parse_value(v) if isinstance(v, str) else v for k, v in settings.items()}
    created = _prepare_folder(out, overwrite)

    from contcore.progress import Progress
    from contcore.study import Study

    progress = Progress(every=every)
    study = Study(out, progress=progress, recipe=recipe)
    try:
        # one writer for the whole recipe, so no second writer slips in between its runs
        with study.writing():
            runs = entry.run(study, **checked)
    except BaseException:
        progress.done()
        if created and not study.runs:
            shutil.rmtree(out, ignore_errors=True)  # a run that wrote nothing leaves no folder
        raise
    progress.done()
    _report_runs(study, runs, problem_entry, recipe, checked)
    return 0


def _report_runs(study, runs, problem_entry, recipe, settings) -> None:
    from contcore.tables import format_rows, run_rows, write_tables

    branches = [study.load(r) for r in runs]
    outputs = problem_entry.outputs or None
    print(format_rows([row for b in branches for row in run_rows(b, outputs)]))
    for path in write_tables(study, runs, outputs):
        print(f"table: {path}")
    for path in study_figures(study, branches, problem_entry.outputs, problem_entry.name, recipe,
                              units=problem_entry.units, order=settings.get("order")):
        print(f"figure: {path}")
    print(f"study: {study.folder}")


def study_figures(study, branches, outputs, problem: str, recipe: str | None, units=None, order=None) -> list:
    """Write the study's figures (:func:`contcore.plotting.study_figures`) to ``STUDY/figures``."""
    from contcore.plotting import parent_kinds, save_figure
    from contcore.plotting import study_figures as figures

    folder = study.folder / "figures"
    folder.mkdir(exist_ok=True)
    written = []
    for name, fig in figures(branches, outputs, problem, recipe, parent_kinds(study, branches), units, order):
        save_figure(fig, folder / name)
        written.append(folder / name)
    return written


def cmd_run(args) -> int:
    if args.problem is None:
        if not args.help:
            raise UsageError("run needs PROBLEM and RECIPE (see `contcore list` and `contcore run --help`)")
        build_parser()._subparsers_by_name["run"].print_help()
        return 0
    if args.recipe is None or args.help:
        pm = _plugin_manager()
        if args.recipe is None:
            from contcore.plugin_manager import recipes

            _lookup(pm, args.problem, None)
            names = ", ".join(sorted(r for p, r in recipes(pm) if p == args.problem))
            if not args.help:
                raise UsageError(f"run needs a RECIPE for {args.problem}: {names}")
            print(f"recipes of {args.problem}: {names}")
            return 0
        print(run_help(*_lookup(pm, args.problem, args.recipe)))
        return 0
    settings = parse_settings(args.set)
    if args.workers is not None:
        settings["workers"] = args.workers
    if args.executor is not None:
        settings["executor"] = args.executor
    return _run_recipe(args.problem, args.recipe, settings, Path(args.out), args.overwrite, args.progress_every)


def demo_recipe(pm, problem: str | None = None) -> tuple:
    """``(problem, recipe)`` that ``contcore demo`` runs: the recipe a problem declares as its
    demo (:attr:`contcore.registry.ProblemEntry.demo`); ``problem`` picks one of several."""
    from contcore.plugin_manager import problems

    declared = {name: entry.demo for name, entry in problems(pm).items() if entry.demo}
    if problem is not None:
        if problem not in declared:
            raise ProblemSpecError(f"problem {problem!r} declares no demo; problems with a demo: "
                                   f"{', '.join(sorted(declared)) or 'none'}")
        return problem, declared[problem]
    if len(declared) != 1:
        raise ProblemSpecError(
            f"{'no installed problem declares' if not declared else 'several problems declare'} a demo "
            f"({', '.join(sorted(declared)) or 'none'}); name one: contcore demo PROBLEM, or use contcore run")
    return next(iter(declared.items()))


def cmd_demo(args) -> int:
    problem, recipe = demo_recipe(_plugin_manager(), args.problem)
    return _run_recipe(problem, recipe, {}, Path(args.out), args.overwrite, args.progress_every)


def _split_target(target: str):
    from contcore.study import Study

    path = Path(target)
    if _is_study(path):
        return Study(path), None
    if _is_study(path.parent):
        return Study(path.parent), path.name
    raise ProblemSpecError(f"{target!r} is neither a study folder nor STUDY/RUN (no study.json found)")


def cmd_show(args) -> int:
    from contcore.tables import format_rows, run_rows

    study, run = _split_target(args.target)
    runs = [run] if run else study.runs
    if args.json:
        out = {r: {k: v for k, v in study.manifest(r).items() if k != "settings"} for r in runs}
        print(json.dumps(out, indent=2))
        return 0
    for r in runs:
        m = study.manifest(r)
        parent = f" from {m['parent'][0]}:{m['parent'][1]}" if m.get("parent") else ""
        print(f"run {r} ({m['problem']}{parent}): {study.status_text(r)}, {m['n_points']} points — {m['message']}")
        print(format_rows(run_rows(study.load(r))))
        print()
    return 0


def cmd_plot(args) -> int:
    from contcore.plotting import fixed_parameters, frc_figure, recipe_of, root_problem, save_figure, title_for

    from contcore.plugin_manager import problems

    study, run = _split_target(args.target)
    branches = [study.load(r) for r in ([run] if run else study.runs)]
    problem = root_problem(study, branches[0]) if branches else "?"
    # the problem declares its figure's axes; else x is the first active parameter
    entry = problems(_plugin_manager()).get(problem)
    axes = entry.figure if entry is not None and entry.figure else ()
    x = args.x or (axes[0] if axes else (branches[0].active[0] if branches else None))
    y = args.y or (axes[1] if axes else None)
    if y is None:
        from contcore.dense_output import bookkeeping

        names = [c for c in branches[0].columns if not bookkeeping(c)] if branches else []
        raise ProblemSpecError(f"problem {problem!r} declares no default figure columns; give --y COLUMN "
                               f"(columns: {', '.join(names) or 'none'})")
    fig = frc_figure(branches, x, y, title=title_for(problem, recipe_of(branches), fixed_parameters(branches)))
    if fig is None:
        raise ProblemSpecError(f"no run of {args.target!r} has columns {x!r} and {y!r}")
    # amp.x1 -> x1: the figure is named after the quantity, not its column prefix
    stem = f"{x}_{y.rsplit('.', 1)[-1]}".replace(" ", "_")
    out = Path(args.out or study.folder / "figures" / f"{stem}.png")
    out.parent.mkdir(parents=True, exist_ok=True)
    save_figure(fig, out)
    print(f"figure: {out}")
    return 0


def cmd_report(args) -> int:
    from contcore.report import write_report

    study, run = _split_target(args.target)
    if run is not None:
        raise ProblemSpecError("report needs a STUDY folder, not STUDY/RUN")
    print(f"report: {write_report(study, args.out)}")
    return 0


def cmd_resume(args) -> int:
    from contcore.progress import Progress
    from contcore.tables import format_rows, run_rows

    study, run = _split_target(args.target)
    if run is None:
        raise ProblemSpecError("resume needs STUDY/RUN")
    branch = study.load(run)
    label = args.label if args.label is not None else branch.special_points[-1].label
    progress = Progress(every=args.progress_every)
    study.progress = progress
    overrides, options = run_arguments(parse_settings(args.set))
    if options:
        from contcore.restart import run_argument_names

        raise ProblemSpecError(
            f"resume: unknown setting(s) {sorted(options)}; "
            f"{did_you_mean(sorted(options), run_argument_names() | {'parameter_weights'})}"
            f"resume takes {sorted(run_argument_names() | {'parameter_weights'})}; switch options go to "
            "`contcore continue`")
    new = study.resume(run, label, new_name=args.name, **overrides)
    progress.done()
    print(f"resumed {run} from label {label} as {new.name}: {new.status}, {new.n_points} points — {new.message}")
    print(format_rows(run_rows(new)))
    return 0


def cmd_continue(args) -> int:
    from contcore.progress import Progress
    from contcore.tables import format_rows, run_rows

    study, run = _split_target(args.target)
    if run is None:
        raise ProblemSpecError("continue needs STUDY/RUN")
    active = None if args.active is None else tuple(a.strip() for a in args.active.split(",") if a.strip())
    overrides, options = run_arguments(parse_settings(args.set))
    progress = Progress(every=args.progress_every)
    study.progress = progress
    new = study.continue_from(run, args.label, name=args.name, active=active, switch=not args.no_switch,
                              options=options, **overrides)
    progress.done()
    print(f"continued {run} from label {args.label} as {new.name} ({', '.join(new.active)} free): "
          f"{new.status}, {new.n_points} points — {new.message}")
    print(format_rows(run_rows(new)))
    return 0


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive number of seconds")
    return value


def build_parser() -> argparse.ArgumentParser:
    from contcore import __version__

    parser = _Parser(prog="contcore", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"contcore {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress of the numerics")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    parser._subparsers_by_name = {}

    def add(name, help_text, func, **kwargs):
        p = sub.add_parser(name, help=help_text, **kwargs)
        p.set_defaults(func=func)
        parser._subparsers_by_name[name] = p
        return p

    add("list", "installed toolboxes, problems, recipes and executors", cmd_list)
    for name, text, func in (("demo", "run the recipe an installed problem declares as its demo (two-dof: "
                                      "SSM reduction, FRC-PO and FRC-QO)", cmd_demo),
                             ("run", "run a recipe of a problem into a study", cmd_run)):
        p = add(name, text, func, add_help=name != "run")
        if name == "demo":
            p.add_argument("problem", nargs="?", help="a problem declaring a demo (default: the only one)")
        if name == "run":
            p.add_argument("-h", "--help", action="store_true",
                           help="show this help; with PROBLEM RECIPE: its parameters and options")
            p.add_argument("problem", nargs="?", help="problem name (contcore list)")
            p.add_argument("recipe", nargs="?", help="recipe name (contcore list)")
            p.add_argument("--set", action="append", metavar="NAME=VALUE",
                           help="problem parameter or recipe option, e.g. eps=0.02, order=5, Omega=0.9:1.05")
            p.add_argument("--workers", default=None,
                           help="parallel workers of a recipe's independent runs and sweeps (an integer >= 1, "
                                "checked with the options)")
            p.add_argument("--executor", default=None,
                           help="executor of those workers: process (default), dask or serial (contcore list)")
        p.add_argument("--out", default=f"contcore-{name if name == 'demo' else 'study'}",
                       help="study folder (created; must be new unless --overwrite)")
        p.add_argument("--overwrite", action="store_true", help="replace an existing study in --out")
        p.add_argument("--progress-every", type=_seconds, default=10.0, metavar="SECONDS",
                       help="seconds between progress lines when stderr is not a terminal (default 10)")
    show = add("show", "tables of runs and special points", cmd_show)
    show.add_argument("target", help="STUDY or STUDY/RUN")
    show.add_argument("--json", action="store_true")
    plot = add("plot", "plot a column against another", cmd_plot)
    plot.add_argument("target", help="STUDY or STUDY/RUN")
    plot.add_argument("--x", default=None, help="column (default: the problem's declared figure axes, "
                      "else the first active parameter)")
    plot.add_argument("--y", default=None, help="column, e.g. amp.x1 (default: the problem's declared figure axes)")
    plot.add_argument("--out", default=None)
    report = add("report", "one self-contained HTML page of a study (figures, tables, branch graph)", cmd_report)
    report.add_argument("target", help="STUDY")
    report.add_argument("--out", default=None, help="HTML file (default STUDY/report.html)")
    resume = add("resume", "continue a run from a labelled point", cmd_resume)
    resume.add_argument("target", help="STUDY/RUN")
    resume.add_argument("--label", type=int, default=None, help="default: the last label")
    resume.add_argument("--name", default=None)
    resume.add_argument("--set", action="append", metavar="NAME=VALUE",
                        help="override a setting of the run, e.g. max_steps=50, stop=Omega:1.05, "
                             "bounds=Omega:0.9:1.1, parameter_weights=T:0 (weights in the step norm)")
    resume.add_argument("--progress-every", type=_seconds, default=10.0, metavar="SECONDS")
    cont = add("continue", "start a new run at a labelled point, switching branches there (HB -> cycles, "
               "PD -> doubled, BP -> other branch, two parameters -> curves)", cmd_continue)
    cont.add_argument("target", help="STUDY/RUN")
    cont.add_argument("--label", type=int, required=True)
    cont.add_argument("--active", default=None, help="comma-separated active parameters (default: the run's)")
    cont.add_argument("--name", default=None)
    cont.add_argument("--no-switch", action="store_true", help="continue the run's own branch")
    cont.add_argument("--set", action="append", metavar="NAME=VALUE",
                      help="a setting of the new run (max_steps=50, stop=Omega:1.05, bounds=Omega:0.9:1.1, "
                           "parameter_weights=T:0) or an "
                           "option of the switch: amplitude (first cycle at an HB, perturbation at a PD), ntst and "
                           "ncol (mesh of the new cycles), step (at a BP of equilibria), curve (HH: 0 or 1)")
    cont.add_argument("--progress-every", type=_seconds, default=10.0, metavar="SECONDS")
    return parser


def main(argv=None) -> int:
    try:
        args = build_parser().parse_args(argv)
        logging.basicConfig(level=logging.INFO if args.verbose else logging.ERROR,
                            format="%(levelname)s %(name)s: %(message)s")
        return args.func(args)
    except ContcoreError as exc:
        print(f"contcore: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"contcore: error: {exc.strerror or exc} ({exc.filename or 'no file'}); every point "
              "computed before is saved", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("\ncontcore: interrupted; every computed point is saved in the study", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
