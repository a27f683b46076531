"""Curves of period-doubling points of cycles in two parameters."""

from __future__ import annotations

from contcore.curve_start import CurveStart
from contcore_model.vector_field import VectorField
from contcore_po.codim2.extended_orbit import eigenfunction_curve


def pd_curve(field: VectorField, point, params, *, name: str = "pd_curve", parent=None) -> CurveStart:
    r"""The curve of period doublings through a labelled ``PD`` point of a cycle branch.

    The orbit is continued together with the discrete Floquet eigenfunction of the
    multiplier -1 (:mod:`contcore_po.codim2.eigenfunction` with ``sigma = -1``):
    ``w' = T f_x w``, ``w(1) = -w(0)``, ``|w| = 1``.  Works for autonomous cycles (period
    ``T`` free: ``active = params + ("T",)``) and for forced ones (period tied to ``Omega``).

    Parameters
    ----------
    field : VectorField
        The vector field of the run that found ``point``.
    point : SpecialPoint
        A ``PD`` point of a :func:`contcore_po.periodic_orbit` run (its mesh metadata is used).
    params : pair of str
        The two system parameters freed along the curve.
    name : str
        Problem name.
    parent : tuple, optional
        ``(run, label)`` of ``point`` (branch-graph edge).

    Returns
    -------
    CurveStart
        Problem with unknown slices ``po.x``, ``po.T`` (autonomous), ``po.p``, ``eig.w``;
        columns ``multipliers``, ``critical_multiplier`` (the one nearest -1),
        ``critical_error``, ``period``, ``n_unstable``.
    """
    return eigenfunction_curve(field, point, params, -1.0, name=name, parent=parent)
