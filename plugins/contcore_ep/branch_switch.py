"""Where a run of equilibria can be left from a labelled point (hook ``contcore_branch_switch``).

* ``BP`` (one active parameter, the run's): the crossing branch of equilibria, started a step
  along the second null vector of ``H_U`` (:func:`contcore.switching.switch_at_branch_point`);
  the functions added to the run's problem are re-created on it.
* ``SN`` with two active parameters of the field: the fold curve (:func:`contcore_ep.fold_curve`).
* ``HB`` with two active parameters of the field: the Hopf curve (:func:`contcore_ep.hopf_curve`).

The cycles born at an ``HB`` point are the periodic-orbit toolbox's (``contcore_po``).
"""

from __future__ import annotations

from contcore.errors import ProblemSpecError
from contcore.rebuild import rebuilt_argument
from contcore.restart import BranchSwitch, switch_options
from contcore.switching import switch_at_branch_point
from contcore_ep.equilibrium import equilibrium_problem
from contcore_ep.fold_curve import fold_curve
from contcore_ep.hopf_curve import hopf_curve

#: the rebuilder of the problems this toolbox switches from
BASE = "ep.equilibrium"


def is_equilibrium_run(point, rebuild) -> bool:
    """Whether ``point`` is a label of a run of :func:`~contcore_ep.equilibrium_problem`: by the
    run's rebuilder, or (a run that saved none) by the points' ``ep.dim`` metadata."""
    if rebuild:
        return rebuild[0].name == BASE
    return "ep.dim" in point.metadata


def branch_switch(point, rebuild, active, run_active, plugins, options):
    """The :class:`~contcore.restart.BranchSwitch` at ``point`` of a run of equilibria, or ``None``."""
    if point.kind not in ("BP", "SN", "HB") or not is_equilibrium_run(point, rebuild):
        return None
    kwargs = {k: v for k, v in rebuild[0].kwargs.items() if k != "field"} if rebuild else {}
    field = rebuilt_argument("field", rebuild, point, plugins, options)
    if point.kind == "BP":
        chosen = switch_options(options, ("step",), "the crossing branch of equilibria")
        if tuple(active) != tuple(run_active):
            raise ProblemSpecError(
                f"a branch point of equilibria switches onto the crossing branch with the run's active "
                f"parameters {tuple(run_active)}, not {tuple(active)}")
        dim = field.dim
        problem = equilibrium_problem(field, point.u[:dim], point.u[dim:], **kwargs)
        problem, tangent = switch_at_branch_point(problem, point, run_active, step=chosen.get("step", 1e-3))
        return BranchSwitch(problem=problem, active=run_active, start_tangent=tangent, directions=(1, -1),
                            same_unknowns=True, kind="crossing branch of equilibria")
    if len(active) != 2 or not all(a in field.parameters for a in active):
        return None
    switch_options(options, (), "fold curve" if point.kind == "SN" else "Hopf curve")
    curve = fold_curve if point.kind == "SN" else hopf_curve
    dense_limit = kwargs.get("dense_limit", 200)
    start = curve(field, point, params=tuple(active), dense_limit=dense_limit)
    return BranchSwitch(problem=start.problem, active=start.active, start_tangent=start.tangent,
                        extrema=start.curve_parameters,
                        kind="fold curve" if point.kind == "SN" else "Hopf curve")
