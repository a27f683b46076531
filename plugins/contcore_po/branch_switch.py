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
  :func:`~contcore_po.codim2.ns_curve`);
* any label of a PD, fold or NS curve of cycles (``po.eigenfunction-curve``, or the metadata
  ``codim2.sign`` / ``codim2.ns``), one free parameter: the one-parameter family of cycles
  through the point's cycle (:func:`~contcore_po.periodic_orbit_at` of its orbit unknowns).  A
  point of a fold curve is a fold of that family in its parameter, where the kernel's default
  start hyperplane ``p = p_0`` is tangent to the family: the run starts on ``T = T_0`` where
  ``T`` moves along the family, else along the family's tangent (oriented to growing ``T``);
* ``GH`` (Bautin) of a Hopf curve of equilibria (``ep.hopf-curve``), two free parameters: the
  fold curve of cycles (LPC, :func:`~contcore_po.codim2.lpc_curve_from_bautin`); ``ZH`` of a
  Hopf or fold curve (``ep.fold-curve``): the Neimark-Sacker curve
  (:func:`~contcore_po.codim2.ns_curve_from_zero_hopf`); ``HH`` of a Hopf curve: one of the two
  Neimark-Sacker curves (:func:`~contcore_po.codim2.ns_curves_from_hopf_hopf`; option
  ``curve`` = 0, the default, on the cycles of the pair of smaller frequency, 1 of larger).

A new cycle problem keeps the run's orbit options (period threshold, mesh adaptation,
tolerances); on another branch of cycles (PD, BP) the functions added to the run's problem
are re-created too.  ``options``: ``field`` (the vector field in hand instead of rebuilding
it), ``amplitude`` (size of the first cycle or perturbation), ``ntst``, ``ncol`` (mesh of
the cycles from a Hopf point; ``ntst`` of the doubled cycles), and the
:class:`~contcore_po.periodic_orbit.OrbitSpec` fields of :data:`ORBIT_OPTIONS`
(``period_threshold``, ``adaptation``, ...); the curves of cycles take only ``field``, the
curves from GH / ZH / HH points ``distance``, ``amplitude``, ``ntst``, ``settings``, ``window``,
``name`` (those of :func:`~contcore_po.codim2.lpc_curve_from_bautin`) and, at HH, ``curve``.

A run is recognised by the rebuilder name it saved (``ep.equilibrium``, ``ep.hopf-curve``,
``ep.fold-curve``, ``po.orbit``) or, where it saved none, by the metadata of its points
(``ep.dim``, ``hopf.dim``, ``fold.dim``, ``po.dim``): only saved names are read, so this
toolbox imports no other.
"""

from __future__ import annotations

import attrs
import numpy as np

from contcore.errors import ProblemSpecError
from contcore.extended_system import ExtendedSystem
from contcore.newton import WorkCounters
from contcore.rebuild import rebuilt_argument
from contcore.restart import BranchSwitch, switch_options
from contcore.step_control import generic_row
from contcore_po.collocation.mesh_adaptation import MeshAdaptation
from contcore_po.codim2 import (cycle_fold_curve, lpc_curve_from_bautin, ns_curve, ns_curve_from_zero_hopf,
                                ns_curves_from_hopf_hopf, pd_curve)
from contcore_po.codim2.extended_orbit import orbit_unknowns
from contcore_po.periodic_orbit import PERIOD, periodic_orbit_at
from contcore_po.switching import cycles_from_branch_point, cycles_from_hopf, doubled_cycles

_CURVES = {"PD": pd_curve, "SN": cycle_fold_curve, "NS": ns_curve}


def _is_equilibrium_run(point, rebuild) -> bool:
    """Whether ``point`` is a label of a run of equilibria: by the rebuilder name the equilibrium
    toolbox saves (``ep.equilibrium``), or (a run that saved none) by its ``ep.dim`` metadata.
    Only saved names are read, so this toolbox does not import that one."""
    if rebuild:
        return rebuild[0].name == "ep.equilibrium"
    return "ep.dim" in point.metadata


#: the codimension-two points of equilibrium curves this toolbox leaves, with the runs (by
#: rebuilder name, or metadata where a run saved none) they are labels of
_CODIM2_RUNS = {"GH": {"ep.hopf-curve": "hopf.dim"}, "HH": {"ep.hopf-curve": "hopf.dim"},
                "ZH": {"ep.hopf-curve": "hopf.dim", "ep.fold-curve": "fold.dim"}}
#: the switch options of the curves from those points
_CODIM2_OPTIONS = ("distance", "amplitude", "ntst", "settings", "window", "name")


def _is_equilibrium_curve_run(point, rebuild) -> bool:
    """Whether ``point`` (a ``GH``, ``ZH`` or ``HH`` label) is one of a Hopf or fold curve of
    equilibria that it can be a point of, by the saved rebuilder name or the points' metadata."""
    runs = _CODIM2_RUNS[point.kind]
    if rebuild:
        return rebuild[0].name in runs
    return any(key in point.metadata for key in runs.values())


def _curve_from_equilibria(point, rebuild, free, plugins, options):
    """The cycle curve that starts at the GH / ZH / HH ``point`` of an equilibrium curve."""
    field = rebuilt_argument("field", rebuild, point, plugins, options)
    what = {"GH": "fold curve of cycles from a Bautin point", "ZH": "torus curve from a zero-Hopf point",
            "HH": "torus curve from a Hopf-Hopf point"}[point.kind]
    chosen = switch_options(options, _CODIM2_OPTIONS + (("curve",) if point.kind == "HH" else ()), what)
    if point.kind == "GH":
        start = lpc_curve_from_bautin(field, point, free, **chosen)
    elif point.kind == "ZH":
        start = ns_curve_from_zero_hopf(field, point, free, **chosen)
    else:
        which = chosen.pop("curve", 0)
        if which not in (0, 1):
            raise ProblemSpecError(f"{what}: option `curve` = {which!r} must be 0 (the cycles of the smaller "
                                   "frequency) or 1 (of the larger)")
        start = ns_curves_from_hopf_hopf(field, point, free, **chosen)[which]
    kind = "LPC curve" if point.kind == "GH" else "NS curve"
    return BranchSwitch(problem=start.problem, active=start.active, start_tangent=start.tangent,
                        extrema=start.curve_parameters, kind=f"{kind} of cycles")


def _is_cycle_curve_run(point, rebuild) -> bool:
    """Whether ``point`` is a label of a PD, fold or NS curve of cycles (its saved rebuilder, or
    the metadata ``codim2.sign`` / ``codim2.ns`` of a run that saved none)."""
    if rebuild:
        return rebuild[0].name == "po.eigenfunction-curve"
    return "codim2.sign" in point.metadata or "codim2.ns" in point.metadata


#: below this T component of the unit tangent the family's period is taken as constant (a fold
#: of cycles is then started along the tangent itself, not on the hyperplane T = T_0)
FOLD_PERIOD_SLOPE = 1e-6


def _cycles_through(point, rebuild, free, plugins, options):
    """The one-parameter family of cycles through the cycle of a point of a curve of cycles."""
    field = rebuilt_argument("field", rebuild, point, plugins, options)
    chosen = switch_options(options, ORBIT_OPTIONS, "cycles through a point of a curve of cycles")
    _, orbit = orbit_unknowns(field, point)
    problem = periodic_orbit_at(field, attrs.evolve(point, u=orbit), **chosen)
    active = _cycle_active(field, free)
    # a point of a fold curve is a fold of the family in its parameter, where the kernel's
    # start hyperplane p = p_0 is tangent to the family: start along the family's tangent
    # (the null vector of H_U, a regular point of the family), oriented to growing T
    values = problem.parameter_values(problem.u0)
    system = ExtendedSystem(problem, active, values, WorkCounters())
    U = np.concatenate([problem.u0, [values[a] for a in active]])
    tangent = system.tangent(U, generic_row(U.size))
    if tangent is None:
        raise ProblemSpecError(
            f"label {point.label} ({point.kind}): the cycle is a singular point of its one-parameter "
            f"family in {free} (a branch point); free another parameter")
    if PERIOD in active:
        k = problem.dim + active.index(PERIOD)
        if tangent[k] < 0:
            tangent = -tangent
        if float(point.metadata.get("codim2.sign", 0.0)) > 0 and tangent[k] > FOLD_PERIOD_SLOPE:
            # where T moves along the family, the hyperplane T = T_0 (growing T) cuts it as well
            # and is what the isola recipes have always started a fold's family with
            tangent = np.zeros_like(tangent)
            tangent[k] = 1.0
    return BranchSwitch(problem=problem, active=active, start_tangent=tangent,
                        kind="cycles through a point of a curve of cycles")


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


def branch_switch(point, rebuild, active, run_active, plugins, options):
    """The :class:`~contcore.restart.BranchSwitch` at ``point``, or ``None``."""
    free = tuple(a for a in active if a != PERIOD)
    if point.kind == "HB" and len(free) == 1 and _is_equilibrium_run(point, rebuild):
        field = rebuilt_argument("field", rebuild, point, plugins, options)
        chosen = switch_options(options, ("amplitude", "ntst", "ncol", *ORBIT_OPTIONS), "cycles from a Hopf point")
        start = cycles_from_hopf(field, point, **chosen)
        new_active = (free[0], PERIOD)
        return BranchSwitch(problem=start.problem, active=new_active, start_tangent=start.start_tangent(new_active),
                            directions=(1,), kind="cycles born at the Hopf point")
    if point.kind in _CODIM2_RUNS and len(free) == 2 and _is_equilibrium_curve_run(point, rebuild):
        return _curve_from_equilibria(point, rebuild, free, plugins, options)
    if len(free) == 1 and _is_cycle_curve_run(point, rebuild):
        return _cycles_through(point, rebuild, free, plugins, options)
    if point.kind not in ("PD", "BP", "SN", "NS") or not _is_cycle_run(point, rebuild):
        return None
    field = rebuilt_argument("field", rebuild, point, plugins, options)
    orbit = _orbit_options(rebuild)
    if point.kind == "PD" and len(free) == 1:
        chosen = {**orbit, **switch_options(options, ("amplitude", "ntst", *ORBIT_OPTIONS), "doubled cycles")}
        start = doubled_cycles(field, point, **chosen)
        new_active = _cycle_active(field, free)
        return BranchSwitch(problem=start.problem, active=new_active, start_tangent=start.start_tangent(new_active),
                            same_unknowns=True, kind="period-doubled cycles")
    if point.kind == "BP":
        if tuple(active) != tuple(run_active):
            raise ProblemSpecError(
                f"a branch point of cycles switches onto the second family with the run's active "
                f"parameters {tuple(run_active)}, not {tuple(active)}")
        chosen = {**orbit, **switch_options(options, ("amplitude", *ORBIT_OPTIONS), "second family of cycles")}
        start = cycles_from_branch_point(field, point, run_active, **chosen)
        return BranchSwitch(problem=start.problem, active=run_active, start_tangent=start.start_tangent(run_active),
                            same_unknowns=True, kind="second family of cycles")
    if len(free) == 2 and point.kind in _CURVES:
        switch_options(options, (), f"{point.kind} curve of cycles")
        start = _CURVES[point.kind](field, point, free)
        return BranchSwitch(problem=start.problem, active=start.active, start_tangent=start.tangent,
                            extrema=start.curve_parameters, kind=f"{point.kind} curve of cycles")
    return None
