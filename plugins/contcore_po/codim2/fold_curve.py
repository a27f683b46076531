"""Curves of folds (saddle-nodes) of cycles in two parameters."""

from __future__ import annotations

from contcore.curve_start import CurveStart
from contcore_model.vector_field import VectorField
from contcore_po.codim2.extended_orbit import eigenfunction_curve


def cycle_fold_curve(field: VectorField, point, params, *, name: str = "cycle_fold_curve",
                     parent=None) -> CurveStart:
    r"""The curve of folds of cycles through a labelled ``SN`` point of a cycle branch.

    The orbit is continued with the null vector of its linearised collocation problem for
    the multiplier +1 (:mod:`contcore_po.codim2.eigenfunction` with ``sigma = +1``): for a
    forced orbit ``w' = T f_x w``, ``w(1) = w(0)``; for an autonomous orbit
    ``w' = T f_x w + beta f``, ``w(1) = w(0)`` with the phase condition on ``w``, i.e. the
    null vector ``(w, beta)`` of the orbit's Jacobian in ``(x, T)``, which exists where the
    multiplier 1 is double (a fold, generically a Jordan block).  A branch point of cycles
    satisfies the same equations; this function does not tell them apart.

    Parameters
    ----------
    field : VectorField
        The vector field of the run that found ``point``.
    point : SpecialPoint
        An ``SN`` point of a :func:`contcore_po.periodic_orbit` run.
    params : pair of str
        The two system parameters freed along the curve.
    name : str
        Problem name.
    parent : tuple, optional
        ``(run, label)`` of ``point`` (branch-graph edge).

    Returns
    -------
    CurveStart
        Problem with unknown slices ``po.x``, ``po.T`` (autonomous), ``po.p``, ``eig.w``,
        ``eig.beta`` (autonomous); columns as for :func:`~contcore_po.codim2.pd_curve` with
        the critical multiplier the one nearest +1; ``active = params (+ ("T",))``.
    """
    return eigenfunction_curve(field, point, params, 1.0, name=name, parent=parent)
