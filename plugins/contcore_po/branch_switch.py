"""Where a run can be left for cycles, or a run of cycles left (hook ``contcore_branch_switch``).

``free`` below are the requested active parameters other than the period ``T`` (which the
new run frees itself where the cycles are autonomous).

* ``HB`` of a run of equilibria (``ep.equilibrium``), one free parameter: the cycles born
  there (:func:`~contcore_po.switching.cycles_from_hopf`), leaving in the direction of growing
  amplitude only;
* ``PD`` of a run of cycles (``po.orbit``), one free parameter: the period-doubled cycles
  (:func:`~contcore_po.switching.doubled_cycles`);
* ``BP`` of cycles, the run's parameters: the second family
  (:func:`~contcore_po.switching.cycles_from_branch_point`);
* ``PD`` / ``SN`` / ``NS`` of cycles, two free parameters: their curves
  (:func:`~contcore_po.codim2.pd_curve`, :func:`~contcore_po.codim2.cycle_fold_curve`,
  :func:`~contcore_po.codim2.ns_curve`).

A new cycle problem keeps the run's orbit options (period threshold, mesh adaptation,
tolerances); on another branch of cycles (PD, BP) the functions added to the run's problem
are re-created too.  ``options``: ``field`` (the vector field in hand instead of rebuilding
it), ``amplitude`` (size of the first cycle or perturbation), ``ntst``, ``ncol`` (mesh of
the cycles from a Hopf point; ``ntst`` of the doubled cycles), and the
:class:`~contcore_po.periodic_orbit.OrbitSpec` fields of :data:`ORBIT_OPTIONS`
(``period_threshold``, ``adaptation``, ...); the curves take only ``field``.
"""

from __future__ import annotations

from contcore.errors import ProblemSpecError
from contcore.rebuild import rebuilt_argument
from contcore.restart import BranchSwitch
from contcore_po.collocation.mesh_adaptation import MeshAdaptation
from contcore_po.codim2 import cycle_fold_curve, ns_curve, pd_curve
from contcore_po.periodic_orbit import PERIOD
from contcore_po.switching import cycles_from_branch_point, cycles_from_hopf, doubled_cycles

_CURVES = {"PD": pd_curve, "SN": cycle_fold_curve, "NS": ns_curve}


def _is_equilibrium_run(point, rebuild) -> bool:
    """Whether ``point`` is a label of a run of equilibria: by the rebuilder name the equilibrium
    toolbox saves (``ep.equilibrium``), or (a run that saved none) by its ``ep.dim`` metadata.
    Only saved names are read, so this toolbox does not import that one."""
    if rebuild:
        return rebuild[0].name == "ep.equilibrium"
    return "ep.dim" in point.metadata


def _is_cycle_run(point, rebuild) -> bool:
    """Whether ``point`` is a label of a run of cycles (not of a two-parameter curve of cycles):
    by the run's rebuilder, or (a run that saved none) by the points' metadata."""
    if rebuild:
        return rebuild[0].name == "po.orbit"
    meta = point.metadata
    return "po.dim" in meta and "codim2.sign" not in meta and "codim2.ns" not in meta


def _orbit_options(rebuild) -> dict:
    """The run's :class:`~contcore_po.periodic_orbit.OrbitSpec` options (``po.orbit`` kwargs)."""
    options = {k: v for k, v in rebuild[0].kwargs.items() if k != "field"} if rebuild else {}
    if options.get("adaptation") is not None:
        options["adaptation"] = MeshAdaptation(**options["adaptation"])
    return options


def _cycle_active(field, free) -> tuple:
    return tuple(free) + ((PERIOD,) if field.autonomous else ())


#: switch options that are fields of the new problem's OrbitSpec (they override the run's)
ORBIT_OPTIONS = ("period_threshold", "adaptation", "unstable_tol", "trivial_tol", "name")


def _pick(options: dict, names, what: str) -> dict:
    """The switch options ``names`` (and ``field``) allow; any other is refused by name."""
    unknown = sorted(set(options) - set(names) - {"field"})
    if unknown:
        raise ProblemSpecError(f"{what}: unknown switch option(s) {unknown}; it takes "
                               f"{sorted(set(names) | {'field'})}")
    return {k: options[k] for k in names if k in options}


def branch_switch(point, rebuild, active, run_active, plugins, options):
    """The :class:`~contcore.restart.BranchSwitch` at ``point``, or ``None``."""
    free = tuple(a for a in active if a != PERIOD)
    if point.kind == "HB" and len(free) == 1 and _is_equilibrium_run(point, rebuild):
        field = rebuilt_argument("field", rebuild, point, plugins, options)
        chosen = _pick(options, ("amplitude", "ntst", "ncol", *ORBIT_OPTIONS), "cycles from a Hopf point")
        start = cycles_from_hopf(field, point, **chosen)
        new_active = (free[0], PERIOD)
        return BranchSwitch(problem=start.problem, active=new_active, start_tangent=start.start_tangent(new_active),
                            directions=(1,), kind="cycles born at the Hopf point")
    if point.kind not in ("PD", "BP", "SN", "NS") or not _is_cycle_run(point, rebuild):
        return None
    field = rebuilt_argument("field", rebuild, point, plugins, options)
    orbit = _orbit_options(rebuild)
    if point.kind == "PD" and len(free) == 1:
        chosen = {**orbit, **_pick(options, ("amplitude", "ntst", *ORBIT_OPTIONS), "doubled cycles")}
        start = doubled_cycles(field, point, **chosen)
        new_active = _cycle_active(field, free)
        return BranchSwitch(problem=start.problem, active=new_active, start_tangent=start.start_tangent(new_active),
                            same_unknowns=True, kind="period-doubled cycles")
    if point.kind == "BP":
        if tuple(active) != tuple(run_active):
            raise ProblemSpecError(
                f"a branch point of cycles switches onto the second family with the run's active "
                f"parameters {tuple(run_active)}, not {tuple(active)}")
        chosen = {**orbit, **_pick(options, ("amplitude", *ORBIT_OPTIONS), "second family of cycles")}
        start = cycles_from_branch_point(field, point, run_active, **chosen)
        return BranchSwitch(problem=start.problem, active=run_active, start_tangent=start.start_tangent(run_active),
                            same_unknowns=True, kind="second family of cycles")
    if len(free) == 2 and point.kind in _CURVES:
        _pick(options, (), f"{point.kind} curve of cycles")
        start = _CURVES[point.kind](field, point, free)
        return BranchSwitch(problem=start.problem, active=start.active, start_tangent=start.tangent,
                            extrema=start.curve_parameters, kind=f"{point.kind} curve of cycles")
    return None
