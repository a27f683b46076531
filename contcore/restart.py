"""One restart idiom: continue from any label of any run, branch switching included.

``study.continue_from(run, label, ...)`` (:func:`continue_from`) starts a new run at a saved
labelled point in one call, the way BifurcationKit's ``continuation(br, ind, ...)`` and
COCO's restart from a saved label do (:func:`plan_from` is that run before it runs: what a
worker process of a concurrent recipe builds, :func:`planned_job`).  What the new run is depends on the point and on the
requested active parameters, and is decided by the plugins, never by the kernel (which
knows no equilibria or orbits): the hook ``contcore_branch_switch`` is asked first; the
toolbox that built the run's problem answers with a :class:`BranchSwitch`, e.g.

* ``BP`` of equilibria -> the crossing branch (``contcore_ep``);
* ``SN`` / ``HB`` of equilibria with two active parameters -> the fold / Hopf curve (``contcore_ep``);
* ``HB`` of equilibria with one parameter (and ``T``) -> the cycles born there (``contcore_po``);
* ``PD`` of cycles -> the period-doubled cycles; ``BP`` of cycles -> the second family;
  ``PD`` / ``SN`` / ``NS`` of cycles with two parameters -> their curves; any point of such a
  curve with one parameter -> the cycles through it; ``GH`` / ``ZH`` / ``HH`` of a Hopf (or
  fold) curve of equilibria with two parameters -> the LPC / NS curves (``contcore_po``).

When no plugin switches (any other label, a kind the toolbox does not switch at, or
``switch=False``), the run is a plain continuation of the run's own problem, rebuilt at
the point by the registered rebuilders (:mod:`contcore.rebuild`), with every test and
output column of the run.
"""

from __future__ import annotations

import attrs
import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly_float
from contcore.branch import Branch
from contcore.errors import ProblemSpecError, did_you_mean
from contcore.problem import Problem
from contcore.rebuild import RebuildSpec, resolve
from contcore.settings import Settings


def _optional_tangent(value):
    return None if value is None else readonly_float(value)


def _optional_directions(value):
    return None if value is None else tuple(value)


@frozen(kw_only=True, eq=False)
class BranchSwitch:
    """How the branch leaving a labelled point starts (what ``contcore_branch_switch`` returns).

    Parameters
    ----------
    problem : Problem
        The new branch's problem, ``u0`` on (or next to) the new branch.
    active : tuple of str
        The new run's active parameters (a plugin may add what its formulation needs, such
        as the period ``T`` of autonomous cycles).
    start_tangent : array or None
        Start direction over ``(u, active)`` (the kernel's ``start_tangent``).
    extrema : tuple of str
        Active parameters whose extrema are labelled ``EX`` (two-parameter curves).
    directions : tuple or None
        Default directions of the new run (``(1,)``: leave the old branch one way only);
        ``None`` keeps the parent run's.
    same_unknowns : bool
        The new problem has the parent's kind of unknowns (another branch of equilibria or of
        cycles): the functions added to the parent's problem (recipe tests, outputs) are
        re-created on it from their rebuild specifications.
    kind : str
        What the new branch is, in words (``"period-doubled cycles"``), for logs and docs.
    """

    problem: Problem
    active: tuple = field(converter=tuple)
    start_tangent: np.ndarray | None = field(default=None, converter=_optional_tangent)
    extrema: tuple = field(default=(), converter=tuple)
    directions: tuple | None = field(default=None, converter=_optional_directions)
    same_unknowns: bool = False
    kind: str = ""


#: the keyword arguments of a new run besides the fields of Settings (:func:`plan_from`)
RUN_ARGUMENTS = ("bounds", "uz", "stop")


def run_argument_names() -> set:
    """Every name a new run takes besides the switch options: fields of Settings, bounds, uz, stop."""
    return {f.name for f in attrs.fields(Settings)} | set(RUN_ARGUMENTS)


def switch_options(options: dict, allowed, what: str) -> dict:
    """The entries of ``options`` (``options=`` of :func:`plan_from`) that the branch switch
    ``what`` takes: the names ``allowed``; ``field`` (the vector field in hand) is taken by
    every switch and handled by :func:`contcore.rebuild.rebuilt_argument`.

    Raises :class:`ProblemSpecError` for any other name, with the closest names (of the switch
    and of the run's settings: a misspelt ``max_steps`` from the command line lands here too)
    and every name the switch takes.
    """
    names = set(allowed) | {"field"}
    unknown = sorted(set(options) - names)
    if unknown:
        # the switch's own names first; a misspelt setting of the run otherwise
        hint = did_you_mean(unknown, names) or did_you_mean(unknown, run_argument_names())
        raise ProblemSpecError(
            f"{what}: unknown switch option(s) {unknown}; {hint}"
            f"it takes {sorted(names)}, and the settings of the new run")
    return {k: options[k] for k in allowed if k in options}


def resumed_direction(point, directions) -> int:
    """The direction (+1 or -1, relative to ``point.tangent``) in which a run resumed at its
    labelled ``point`` goes on: along the saved tangent, which points along the point's own
    sweep, except at the start of a run whose saved ``directions`` never went forward (a run
    started at the upper end of a window, ``directions = (-1,)``): its start is saved with the
    forward tangent, and the run went the other way.
    """
    start = point.direction == 1 and point.step == 0.0
    return -1 if start and directions is not None and 1 not in tuple(directions) else 1


def _names(active) -> tuple:
    return (active,) if isinstance(active, str) else tuple(active)


def _specs(manifest, where: str):
    entries = manifest.get("rebuild")
    if not isinstance(entries, list):
        return None
    return tuple(RebuildSpec.from_json(entry, where) for entry in entries)


def _settings(saved: dict, settings, overrides: dict, directions) -> Settings:
    fields = {f.name for f in attrs.fields(Settings)}
    unknown = sorted(set(overrides) - fields)
    if unknown:
        raise ProblemSpecError(
            f"continue_from: unknown setting(s) {unknown}; {did_you_mean(unknown, fields | set(RUN_ARGUMENTS))}"
            f"give `bounds`, `uz`, `stop`, `settings`, fields of Settings: {sorted(fields)}, or switch "
            "options in `options`")
    if settings is not None:
        if not isinstance(settings, Settings):
            raise ProblemSpecError(f"continue_from: `settings` = {settings!r} must be a contcore.Settings")
        base = attrs.asdict(settings)
    else:
        base = {k: v for k, v in saved.items() if k in fields}
        if directions is not None:
            base["directions"] = directions
    return Settings(**{**base, **overrides})


def _inherited(given, saved, problem: Problem, outputs: bool) -> dict:
    """``given``, or the parent run's ``saved`` entries that the new problem has names for."""
    if given is not None:
        return given
    names = set(problem.parameters) | (set(problem.output_names) if outputs else set())
    return {k: v for k, v in (saved or {}).items() if k in names}


def continue_from(study, run: str, label: int, *, overwrite: bool = False, **kwargs) -> Branch:
    """Continue from label ``label`` of run ``run`` of ``study`` (see the module docstring):
    :func:`plan_from` with ``kwargs``, run into ``study`` (``overwrite``: replace a run of that name).
    """
    return plan_from(study, run, label, **kwargs).run_in(study, overwrite=overwrite)


@frozen(kw_only=True, eq=False)
class PlannedRun:
    """A run that starts at a labelled point, ready for :meth:`contcore.study.Study.run`.

    Parameters
    ----------
    name : str
        The new run's name.
    problem : Problem
        Its problem (``u0`` at, or next to, the labelled point).
    arguments : dict
        The other keyword arguments of ``Study.run`` (``active``, ``bounds``, ``uz``, ``stop``,
        ``settings``, ``parent``, ``start_tangent``, ...).
    """

    name: str
    problem: Problem
    arguments: dict

    def run_in(self, study, *, overwrite: bool = False) -> Branch:
        """``study.run(name, problem, **arguments)``."""
        return study.run(self.name, self.problem, overwrite=overwrite, **self.arguments)


def planned_job(folder, run: str, label: int, kwargs: dict):
    """``(problem, Study.run arguments)`` of :func:`plan_from` on the study in ``folder``.

    The ``build`` of a :class:`contcore_recipes.concurrent_runs.RunJob`-like job that a worker
    process runs: it opens the study read-only (its runs are not written meanwhile), so that
    independent restarts (the curves from every PD label, a cascade level) run concurrently
    with exactly the problems :func:`continue_from` would build.  ``kwargs`` must pickle
    (``extend`` a module-level function or a :func:`functools.partial` of one).
    """
    from contcore.study import Study

    planned = plan_from(Study(folder), run, label, **kwargs)
    return planned.problem, planned.arguments


def plan_from(study, run: str, label: int, *, name=None, active=None, switch: bool = True,
              problem=None, extend=None, options=None, plugins=None, bounds=None, uz=None,
              stop=None, extrema=None, settings=None, parameter_weights=None, **overrides) -> PlannedRun:
    """The run :func:`continue_from` starts at label ``label`` of run ``run`` of ``study``.

    Parameters
    ----------
    study : Study
        Holds ``run``; the new run is written next to it, with the branch-graph edge
        ``run -> name`` labelled by the point's type.
    name : str or None
        The new run (default ``f"{run}-from{label}"``, or ``f"{run}-{kind}{label}"`` for a
        switch, e.g. ``frc_po-hb4``).
    active : sequence of str or None
        The new run's active parameters (default: the run's).  Two parameters at an SN, HB
        or PD point ask for its two-parameter curve.
    switch : bool
        Ask the plugins to switch branches at the point (``False``: continue the same branch).
    problem : Problem, callable or None
        For a plain continuation: the problem (or ``problem(point)``) instead of rebuilding
        it (as :meth:`contcore.study.Study.resume`).
    extend : callable or None
        ``extend(problem) -> problem`` adding the new run's own functions (a recipe's outputs
        and tests) to the problem it starts with; without it a switch onto a branch of the
        same kind (``BranchSwitch.same_unknowns``) re-creates the parent's added functions.
    options : dict or None
        Keyword arguments for the plugin's switch: at an HB of equilibria ``amplitude`` (of the
        first cycle), ``ntst`` and ``ncol`` (its mesh); at a PD ``amplitude`` (of the doubled
        cycle's perturbation) and ``ntst``; at a BP of equilibria ``step``, of cycles
        ``amplitude``; at HH ``curve``; and ``field``: the vector field in hand, instead of
        rebuilding it from the run's spec.  Each switch refuses a name it does not take
        (:func:`switch_options`); ``contcore continue --set`` passes every name that is not a
        setting here.
    plugins : pluggy.PluginManager or None
        Where hooks and rebuilders are looked up (default :func:`contcore.get_plugin_manager`).
    bounds, uz, stop : dict or None
        Of the new run; by default the run's, as far as the new problem has those names.
    extrema : sequence of str or None
        Active parameters whose extrema are labelled ``EX`` (default: the switch's, e.g. both
        parameters of a curve, or the run's for a plain continuation).
    settings : Settings or None
        The new run's settings; by default the run's, with ``overrides`` (fields of
        :class:`~contcore.settings.Settings`) applied.
    parameter_weights : dict or None
        Weights of the active parameters in the new run's step norm (:mod:`contcore.step_norm`);
        by default the run's for a plain continuation with its active parameters, none for a
        switch or other active parameters (the weights name the run's).
    """
    from contcore.plugin_manager import get_plugin_manager

    pm = plugins if plugins is not None else get_plugin_manager()
    branch = study.load(run)
    point = branch.point(int(label))
    manifest = study.manifest(run)
    where = str(study.folder / run / "run.json")
    saved = dict(manifest.get("settings") or {})
    run_active = tuple(manifest["active"])
    wanted = run_active if active is None else _names(active)
    chosen = None
    if switch:
        chosen = pm.hook.contcore_branch_switch(point=point, rebuild=_specs(manifest, where), active=wanted,
                                                run_active=run_active, plugins=pm, options=dict(options or {}))
    if chosen is not None:
        if not isinstance(chosen, BranchSwitch):
            raise ProblemSpecError(
                f"a plugin's contcore_branch_switch returned {type(chosen).__name__}, not a "
                "contcore.restart.BranchSwitch")
        new = chosen.problem
        if extend is not None:
            new = extend(new)
        elif chosen.same_unknowns:
            specs = _specs(manifest, where) or ()
            for spec in specs[1:]:
                new = resolve(pm, spec, point, new)
        kwargs = {"start_tangent": chosen.start_tangent, "extrema": chosen.extrema}
        new_active, directions = chosen.active, chosen.directions
        default_name = f"{run}-{point.kind.lower()}{point.label}"
    else:
        if options:
            raise ProblemSpecError(
                f"continue_from: no installed plugin switches branches at label {label} ({point.kind}) "
                f"of run {run!r} with active parameters {wanted}, so the switch options {sorted(options)} "
                f"would be ignored; {did_you_mean(sorted(options), run_argument_names())}leave them out "
                "for a plain continuation")
        new = study._problem_at(problem, point, manifest, pm)
        if extend is not None:
            new = extend(new)
        same = wanted == run_active
        kwargs = {"start_tangent": point.tangent if same else None, "skip_start_events": True,
                  "extrema": tuple(saved.get("extrema", ())) if same else (),
                  "parameter_weights": saved.get("parameter_weights") if same else None}
        step = point.step if np.isfinite(point.step) and point.step > 0 else None
        if same and step is not None:
            kwargs["start_step"] = step
        new_active, directions = wanted, ((resumed_direction(point, saved.get("directions")),) if same else None)
        default_name = f"{run}-from{label}"
    if extrema is not None:
        kwargs["extrema"] = _names(extrema)
    if parameter_weights is not None:
        kwargs["parameter_weights"] = parameter_weights
    settings = _settings(saved, settings, overrides, directions)
    if "start_step" in kwargs:
        kwargs["start_step"] = min(max(kwargs["start_step"], settings.hmin), settings.hmax)
    return PlannedRun(name=name or default_name, problem=new, arguments={
        "active": new_active, "bounds": _inherited(bounds, saved.get("bounds"), new, False),
        "uz": _inherited(uz, saved.get("uz"), new, True), "stop": _inherited(stop, saved.get("stop"), new, False),
        "settings": settings, "parent": (run, int(point.label)), **kwargs})
