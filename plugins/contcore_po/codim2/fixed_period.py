r"""Families of cycles at a fixed (large) period with two system parameters free.

Near a homoclinic orbit the period of a cycle family grows without bound, so the curve of
cycles of one large fixed period ``T`` in a parameter plane approximates the homoclinic
bifurcation curve (AUTO's cheap homoclinic approach, Doedel et al., AUTO-07p manual,
demos ``pp2``, ``ab``).  The problem is the ordinary periodic-orbit problem of
:func:`contcore_po.orbit_problem` with ``"T"`` *not* among the active parameters: the
period stays at its value at the start point and two system parameters move instead.
Where such a family exists only above a critical value of one parameter (the paper's
critical ``eps`` below which no homoclinic orbit exists), that parameter has an extremum
along the curve, labelled ``EX``.
"""

from __future__ import annotations


from contcore.errors import ProblemSpecError
from contcore_model.vector_field import check_curve_parameters
from contcore.curve_start import CurveStart
from contcore_model.vector_field import VectorField
from contcore_po.codim2.extended_orbit import orbit_unknowns
from contcore_po.periodic_orbit import OrbitSpec, orbit_problem, rotations_of


def fixed_period_family(field: VectorField, point, params, *, name: str = "fixed_period",
                        parent=None, **options) -> CurveStart:
    """Cycles of the period of ``point`` (e.g. a ``Tinf`` label), with ``params`` free.

    Parameters
    ----------
    field : VectorField
        Autonomous vector field of the run that found ``point``.
    point : SpecialPoint
        A point of a :func:`contcore_po.periodic_orbit` run (mesh metadata, ``u``).
    params : pair of str
        The two system parameters freed along the family.
    name : str
        Problem name.
    parent : tuple, optional
        ``(run, label)`` of ``point`` (branch-graph edge).
    **options
        Further :class:`~contcore_po.periodic_orbit.OrbitSpec` fields (``adaptation``,
        ``unstable_tol``).

    Returns
    -------
    CurveStart
        The periodic-orbit problem (tests PD, SN, NS and the usual columns) with
        ``active = params`` and ``EX`` events requested for both.
    """
    if not field.autonomous:
        raise ProblemSpecError(
            f"fixed_period_family: {field.name!r} is forced, its period is fixed by the forcing "
            "frequency already; continue its orbits in two parameters with the frequency fixed instead"
        )
    params = check_curve_parameters(field, params)
    segment, v = orbit_unknowns(field, point)
    x, period, p = segment.split(v)
    options.setdefault("rotations", rotations_of(point.metadata))
    spec = OrbitSpec(field=field, ncol=segment.mesh.ncol, periods=1, name=name, **options)
    problem = orbit_problem(spec, segment.mesh, x, period, p)
    return CurveStart(problem=problem, active=params, curve_parameters=params, parent=parent)
