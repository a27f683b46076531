"""The ``contcore`` command: list, run, demo, show, plot, resume.

Problems and recipes come from the plugin manager (entry-point group ``contcore``); this
module knows none of them by import.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

import numpy as np

from contcore import __version__
from contcore.errors import ContcoreError, ProblemSpecError
from contcore.plotting import plot_branch, save_figure
from contcore.plugin_manager import executors, get_plugin_manager, problems, recipes, toolboxes
from contcore.study import Study

DEMO = ("two-dof", "frc-qo")


def parse_value(text: str):
    """``"0.7:1.1"`` -> (0.7, 1.1); numbers -> int/float; ``true``/``false``; else the string."""
    if ":" in text:
        return tuple(parse_value(part) for part in text.split(":"))
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(text.lower(), text)


def parse_settings(items) -> dict:
    """``["eps=0.03", "Omega=0.7:1.1"]`` -> ``{"eps": 0.03, "Omega": (0.7, 1.1)}``."""
    out = {}
    for item in items or ():
        name, sep, value = item.partition("=")
        if not sep or not name:
            raise ProblemSpecError(f"--set expects name=value, got {item!r}")
        out[name.strip()] = parse_value(value.strip())
    return out


class Progress:
    """One status line on an interactive terminal; silent otherwise."""

    def __init__(self, stream=sys.stderr):
        self.stream = stream
        self.enabled = stream.isatty()

    def __call__(self, run, point):
        if not self.enabled:
            return
        params = ", ".join(f"{k}={v:.6g}" for k, v in point.params.items())
        found = ", ".join(f"{s.kind}{s.label}" for s in run._specials[-6:])
        self.stream.write(f"\r{run.name}: {len(run.points())} points  {params}  [{found}]\x1b[K")
        self.stream.flush()

    def done(self):
        if self.enabled:
            self.stream.write("\n")


def _table(study: Study, run: str, outputs=()) -> list:
    branch = study.load(run)
    rows = []
    for sp_ in branch.special_points:
        row = {"run": run, "label": sp_.label, "type": sp_.kind,
               **{k: round(float(v), 8) for k, v in sp_.params.items()}}
        for key, col in branch.columns.items():
            if key.startswith("amp.") and key[4:] in outputs:
                row[f"||{key[4:]}||inf"] = float(col[sp_.index])
        if "n_unstable" in branch.columns:
            row["stable"] = bool(branch.columns["n_unstable"][sp_.index] == 0)
        rows.append(row)
    return rows


def _format(rows) -> str:
    if not rows:
        return "(no special points)"
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    cells = [[f"{r[k]:.6g}" if isinstance(r.get(k), float) else str(r.get(k, "")) for k in keys] for r in rows]
    widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
    head = "  ".join(k.ljust(w) for k, w in zip(keys, widths))
    return "\n".join([head, "-" * len(head)] + ["  ".join(c[i].ljust(widths[i]) for i in range(len(keys))) for c in cells])


def _figures(study: Study, runs, outputs, x="Omega") -> list:
    """One PNG per output overlaying every run (solid stable, dashed unstable)."""
    written = []
    folder = study.folder / "figures"
    folder.mkdir(exist_ok=True)
    colors = {0: "C0", 1: "m", 2: "r", 3: "k"}
    for out in outputs:
        ax = None
        for k, run in enumerate(runs):
            branch = study.load(run)
            if f"amp.{out}" not in branch.columns or x not in branch.columns:
                continue
            ax = plot_branch(branch, x, f"amp.{out}", ax=ax, color=colors.get(k, f"C{k}"), label=run)
        if ax is None:
            continue
        ax.set_ylabel(f"||{out}||_inf")
        ax.legend(loc="best", fontsize=8)
        path = folder / f"{x}_{out}.png"
        zoom = _zoom_window(study, runs, x)
        save_figure(ax, path)
        written.append(path)
        if zoom is not None:
            ax, inside = None, []
            for k, run in enumerate(runs):
                branch = study.load(run)
                if f"amp.{out}" not in branch.columns or x not in branch.columns:
                    continue
                ax = plot_branch(branch, x, f"amp.{out}", ax=ax, color=colors.get(k, f"C{k}"), label=run)
                xs = branch.columns[x]
                inside.append(branch.columns[f"amp.{out}"][(xs >= zoom[0]) & (xs <= zoom[1])])
            values = np.concatenate(inside) if inside else np.zeros(0)
            if ax is None or values.size == 0:  # no run has points inside the window
                continue
            margin = 0.05 * (values.max() - values.min() + 1e-12)
            ax.set_xlim(*zoom)
            ax.set_ylim(values.min() - margin, values.max() + margin)
            ax.set_ylabel(f"||{out}||_inf")
            ax.legend(loc="best", fontsize=8)
            path = folder / f"{x}_{out}_zoom.png"
            save_figure(ax, path)
            written.append(path)
    return written


def _zoom_window(study: Study, runs, x):
    """The x-range of the narrowest run when it covers under half of the widest (e.g. FRC-QO)."""
    spans = [(float(np.min(c)), float(np.max(c))) for c in
             (study.load(r).columns.get(x) for r in runs) if c is not None and c.size]
    if len(spans) < 2:
        return None
    widest = max(hi - lo for lo, hi in spans)
    lo, hi = min(spans, key=lambda s: s[1] - s[0])
    if hi - lo >= 0.5 * widest or hi <= lo:
        return None
    pad = 0.1 * (hi - lo)
    return lo - pad, hi + pad


def cmd_list(args) -> int:
    pm = get_plugin_manager()
    print("toolboxes:")
    for name, entry in sorted(toolboxes(pm).items()):
        print(f"  {name:10s} {entry.description}")
    print("problems:")
    for name, entry in sorted(problems(pm).items()):
        params = ", ".join(f"{k}={v}" for k, v in entry.parameters.items())
        print(f"  {name:10s} {entry.description}\n             parameters: {params}\n             outputs: {', '.join(entry.outputs)}")
    print("recipes:")
    for (prob, name), entry in sorted(recipes(pm).items()):
        print(f"  {prob} {name:12s} {entry.description}")
    ex = executors(pm)
    if ex:
        print("executors:")
        for name, entry in sorted(ex.items()):
            print(f"  {name:10s} {entry.description}")
    return 0


def _run_recipe(problem: str, recipe: str, settings: dict, out: Path, workers: int) -> int:
    pm = get_plugin_manager()
    known = recipes(pm)
    if (problem, recipe) not in known:
        names = ", ".join(f"{p} {r}" for p, r in sorted(known))
        raise ProblemSpecError(f"no recipe {recipe!r} for problem {problem!r}; installed: {names}")
    entry = known[(problem, recipe)]
    progress = Progress()
    study = Study(out, progress=progress)
    if workers != 1:
        settings = {**settings, "workers": workers}
    runs = entry.run(study, **settings)
    progress.done()
    outputs = problems(pm)[problem].outputs
    rows = [row for run in runs for row in _table(study, run, outputs)]
    print(_format(rows))
    for path in _figures(study, runs, outputs):
        print(f"figure: {path}")
    print(f"study: {study.folder}")
    return 0


def cmd_run(args) -> int:
    return _run_recipe(args.problem, args.recipe, parse_settings(args.set), Path(args.out), args.workers)


def cmd_demo(args) -> int:
    return _run_recipe(*DEMO, {}, Path(args.out), 1)


def _split_target(target: str):
    path = Path(target)
    if (path / "study.json").exists():
        return Study(path), None
    if (path.parent / "study.json").exists():
        return Study(path.parent), path.name
    raise ProblemSpecError(f"{target!r} is neither a study folder nor STUDY/RUN (no study.json found)")


def cmd_show(args) -> int:
    study, run = _split_target(args.target)
    runs = [run] if run else study.runs
    if args.json:
        out = {r: {**{k: v for k, v in study.manifest(r).items() if k != "settings"}} for r in runs}
        print(json.dumps(out, indent=2))
        return 0
    for r in runs:
        m = study.manifest(r)
        parent = f" from {m['parent'][0]}:{m['parent'][1]}" if m.get("parent") else ""
        print(f"run {r} ({m['problem']}{parent}): {m['status']}, {m['n_points']} points — {m['message']}")
        print(_format(_table(study, r, tuple(k[4:] for k in study.load(r).columns if k.startswith("amp.")))))
        print()
    return 0


def cmd_plot(args) -> int:
    study, run = _split_target(args.target)
    runs = [run] if run else study.runs
    ax = None
    for k, r in enumerate(runs):
        branch = study.load(r)
        y = args.y or next((c for c in branch.columns if c.startswith("amp.")), None)
        if y is None or args.x not in branch.columns or y not in branch.columns:
            continue
        ax = plot_branch(branch, args.x, y, ax=ax, color=f"C{k}", label=r)
    if ax is None:
        raise ProblemSpecError(f"no run of {args.target!r} has columns {args.x!r} and {args.y!r}")
    ax.legend(loc="best", fontsize=8)
    out = Path(args.out or study.folder / "figures" / f"{args.x}_{(args.y or 'amp').replace(' ', '_')}.png")
    out.parent.mkdir(parents=True, exist_ok=True)
    save_figure(ax, out)
    print(f"figure: {out}")
    return 0


def cmd_resume(args) -> int:
    study, run = _split_target(args.target)
    if run is None:
        raise ProblemSpecError("resume needs STUDY/RUN")
    branch = study.load(run)
    label = args.label if args.label is not None else branch.special_points[-1].label
    progress = Progress()
    study.progress = progress
    new = study.resume(run, label, new_name=args.name, **parse_settings(args.set))
    progress.done()
    print(f"resumed {run} from label {label} as {new.name}: {new.status}, {new.n_points} points — {new.message}")
    print(_format(_table(study, new.name)))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="contcore", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"contcore {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress of the numerics")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="installed toolboxes, problems, recipes and executors").set_defaults(func=cmd_list)
    demo = sub.add_parser("demo", help="the main job: SSM reduction, FRC-PO and FRC-QO of the two-dof system")
    demo.add_argument("--out", default="contcore-demo", help="study folder (default: contcore-demo)")
    demo.set_defaults(func=cmd_demo)
    run = sub.add_parser("run", help="run a recipe of a problem into a study")
    run.add_argument("problem")
    run.add_argument("recipe")
    run.add_argument("--set", action="append", metavar="NAME=VALUE", help="parameter, order=5, Omega=lo:hi")
    run.add_argument("--out", default="contcore-study")
    run.add_argument("--workers", type=int, default=1)
    run.set_defaults(func=cmd_run)
    show = sub.add_parser("show", help="tables of runs and special points")
    show.add_argument("target", help="STUDY or STUDY/RUN")
    show.add_argument("--json", action="store_true")
    show.set_defaults(func=cmd_show)
    plot = sub.add_parser("plot", help="plot a column against another")
    plot.add_argument("target", help="STUDY or STUDY/RUN")
    plot.add_argument("--x", default="Omega")
    plot.add_argument("--y", default=None, help="column, e.g. amp.x1 (default: first amp.* column)")
    plot.add_argument("--out", default=None)
    plot.set_defaults(func=cmd_plot)
    resume = sub.add_parser("resume", help="continue a run from a labelled point")
    resume.add_argument("target", help="STUDY/RUN")
    resume.add_argument("--label", type=int, default=None, help="default: the last label")
    resume.add_argument("--name", default=None)
    resume.add_argument("--set", action="append", metavar="NAME=VALUE",
                        help="override a setting of the run, e.g. max_steps=50")
    resume.set_defaults(func=cmd_resume)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.ERROR,
                        format="%(levelname)s %(name)s: %(message)s")
    try:
        return args.func(args)
    except ContcoreError as exc:
        print(f"contcore: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\ncontcore: interrupted; every computed point is saved in the study", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
