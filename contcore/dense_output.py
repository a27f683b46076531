r"""Dense output of a run: its parameters and outputs between the stored points.

While a run progresses the atlas records at every point, besides the parameters and the
outputs, their derivatives along the branch (:func:`branch_slopes`): the column
``ds:<name>`` holds ``d name / ds``, with ``s`` the arclength along the point's unit tangent
``t = (t_u, t_mu)`` over the unknowns and the active parameters (Keller's pseudo-arclength
tangent, which the atlas has at every point):

* a parameter: the tangent's component for an active one (``mu_k = g_k(u)`` is an unknown of
  the continuation), ``0`` for a fixed one;
* an output ``y(u)``: the forward difference ``(y(u + delta t_u) - y(u)) / delta`` with
  ``delta = 1e-7 (1 + ||u||_inf)``, one extra evaluation of the outputs per point (error
  ``O(delta)``, far below what a figure shows).

Between neighbours ``k`` and ``k + 1`` of the branch, at signed arclengths ``s_k`` and
``s_{k+1}`` (the column ``arclength``, ``Delta = s_{k+1} - s_k``), every such column ``c``
is the cubic Hermite interpolant

.. math::

    c(\tau) = (2\tau^3 - 3\tau^2 + 1)\, c_k + (\tau^3 - 2\tau^2 + \tau)\, \Delta c'_k
            + (-2\tau^3 + 3\tau^2)\, c_{k+1} + (\tau^3 - \tau^2)\, \Delta c'_{k+1},
    \qquad \tau \in [0, 1],

with ``c'_j = direction_j * ds:c_j`` the derivative in the signed arclength (a point of the
backward sweep has its tangent pointing away from the start, towards decreasing ``s``).
Its distance to the curve is ``O(h^4)`` in the step ``h``, against ``O(h^2)`` for the straight
chord (de Boor, *A Practical Guide to Splines*, ch. IV): the pseudo-arclength of a step differs
from the arclength by ``O(h^3)`` and the tangent's length in that parameter by ``O(h^2)``,
errors along the curve that move the drawn point on it, not off it, to that order.

A problem whose mesh adapts along the run is drawn the same way, exactly: the interpolation
needs the columns and their derivatives only, never two solutions on one mesh.  Only the
unit of arclength can change at an adaptation: the tangent moved onto the new mesh has a
length ``r != 1`` there before the atlas normalises it, so the step that follows measures
``s`` in units ``r`` times the old ones.  The first point recorded after that step stores
``r`` in the column ``arclength-scale`` (``1`` without adaptation), and the derivatives of the
point the step left from are divided by it.  Matrix-free problems need nothing more either
(the tangent is the atlas's; no Jacobian is assembled here).

The plotted columns are evaluated at as many values of ``tau`` as make every drawn piece
short (:data:`VISIBLE`); intervals already that short keep their chord.  A column without
derivatives (a test column such as ``multipliers``, a column added after the run, a run
stored before contcore recorded them) has no dense output: :class:`DenseOutputUnavailable`
says so, and the figures draw that run through its stored points with a note saying why.
"""

from __future__ import annotations

import numpy as np
from attrs import frozen

from contcore.errors import ContcoreError


class DenseOutputUnavailable(ContcoreError):
    """Run ``run``'s curve cannot be evaluated between its points, for ``reason``."""

    def __init__(self, run: str, reason: str):
        super().__init__(f"run {run!r}: {reason}")
        self.run, self.reason = run, reason


#: Largest move of a drawn piece, as a fraction of each column's range over the run: 2
#: pixels of a 1000-pixel axis, 20 pixels where a figure zooms tenfold onto part of the run
#: (the FRC-QO zoom).  An interval over which some column moves by more is cut into pieces;
#: a chord of 20 pixels is within a fraction of a pixel of the curve (its sagitta ``L^2 / 8 R``
#: is 0.25 pixel at a radius of curvature of 200 pixels).
VISIBLE = 2e-3

#: Prefix of the columns holding derivatives along the branch (``ds:Omega``, ``ds:amp.x1``).
SLOPE = "ds:"
#: Column holding the arclength unit of a step relative to its start point's (module docstring).
SCALE = "arclength-scale"
#: Relative step of the forward difference of the outputs: about the square root of the
#: machine precision, which balances truncation and rounding errors.
DIFFERENCE_STEP = 1e-7


def bookkeeping(column: str) -> bool:
    """Whether ``column`` is one of the dense output's own (``ds:<name>``, ``arclength-scale``),
    which tables and displays leave out."""
    return column.startswith(SLOPE) or column == SCALE


@frozen(kw_only=True)
class DenseColumns:
    """Columns of a run on values of ``tau`` in each interval between its points.

    ``values[name][k]`` runs from point ``k`` (``tau = 0``) to point ``k + 1`` (``tau = 1``)
    in ``pieces[k]`` equal steps of ``tau`` (``pieces[k] = 1``: the two stored ends only).
    """

    values: dict
    pieces: np.ndarray

    @property
    def dense(self) -> np.ndarray:
        """Which intervals were evaluated between their points."""
        return self.pieces > 1


def branch_slopes(problem, active, U: np.ndarray, tangent: np.ndarray, columns, scale: float = 1.0) -> dict:
    """The columns ``ds:<name>`` of a point (module docstring) and its ``arclength-scale``.

    Parameters
    ----------
    problem : Problem
        The problem the point was computed with.
    active : tuple of str
        The run's active parameters (their values follow ``problem.dim`` in ``U``).
    U, tangent : ndarray
        The point's unknowns and active parameters, and its unit tangent over them.
    columns : mapping
        The point's columns, holding the outputs' values at ``U``.
    scale : float
        Arclength unit of the step that reached the point relative to the point it left from
        (``1`` where no mesh adaptation came between).
    """
    dim = problem.dim
    slopes = {SLOPE + name: float(tangent[dim + active.index(name)]) if name in active else 0.0
              for name in problem.parameters}
    if problem.outputs:
        u = np.asarray(U[:dim], float)
        delta = DIFFERENCE_STEP * (1.0 + float(np.max(np.abs(u), initial=0.0)))
        moved = problem.output_values(u + delta * np.asarray(tangent[:dim], float))
        slopes.update({SLOPE + name: (value - float(columns[name])) / delta for name, value in moved.items()})
    slopes[SCALE] = float(scale)
    return slopes


def check_dense(branch, names) -> None:
    """Raise :class:`DenseOutputUnavailable` unless ``names`` of ``branch`` can be evaluated densely."""
    missing = [n for n in names if SLOPE + n not in branch.columns]
    if missing:
        raise DenseOutputUnavailable(
            branch.name, f"no derivative along the branch for {', '.join(map(repr, missing))} (parameters and "
            f"outputs get one, column '{SLOPE}<name>', while a run progresses; a test column, a column added "
            "after the run and a run stored by an older contcore have none: rerun it)")
    if SCALE not in branch.columns:
        raise DenseOutputUnavailable(branch.name, f"derivatives along the branch but no column {SCALE!r} (its "
                                     "arclength unit along mesh adaptations): rerun it")


def hermite(c0, d0, c1, d1, delta: float, tau: np.ndarray) -> np.ndarray:
    """Values at ``tau`` of the cubic Hermite interpolant of the module docstring."""
    tau = np.asarray(tau, float)
    return ((2 * tau**3 - 3 * tau**2 + 1) * c0 + (tau**3 - 2 * tau**2 + tau) * delta * d0
            + (-2 * tau**3 + 3 * tau**2) * c1 + (tau**3 - tau**2) * delta * d1)


def hermite_slope(c0, d0, c1, d1, delta: float, tau: np.ndarray) -> np.ndarray:
    """Slopes ``d/ds`` (``s = tau delta``) at ``tau`` of the interpolant :func:`hermite`."""
    tau = np.asarray(tau, float)
    return ((6 * tau**2 - 6 * tau) * (c0 - c1) / delta + (3 * tau**2 - 4 * tau + 1) * d0
            + (3 * tau**2 - 2 * tau) * d1)


def _pieces(branch, names, threshold: float, most: int) -> np.ndarray:
    """Pieces per interval: its largest move over ``threshold`` of a column's range, rounded up
    (at most ``most``; 1 where no column moves by more)."""
    moves = np.zeros(max(np.asarray(branch.column(SCALE)).size - 1, 0))
    for name in names:
        v = np.asarray(branch.column(name), float)
        span = np.nanmax(v) - np.nanmin(v) if np.isfinite(v).any() else 0.0
        if span > 0:
            moves = np.fmax(moves, np.abs(np.diff(v)) / span)
    if threshold <= 0:
        return np.full(moves.size, most)
    return np.clip(np.ceil(moves / threshold), 1, most).astype(int)


def _interval_slopes(branch, name: str):
    """Derivatives of column ``name`` in the signed arclength at the start and at the end of
    every interval, each in the arclength unit of the step that computed the interval."""
    s = np.asarray(branch.column("arclength"), float)
    slope = np.asarray(branch.column("direction"), float) * np.asarray(branch.column(SLOPE + name), float)
    scale = np.asarray(branch.column(SCALE), float)
    start, end = slope[:-1].copy(), slope[1:].copy()
    # the end computed later (farther from the run's start along its sweep) reached from the
    # other one: a mesh adaptation before that step rescaled the other end's arclength
    later_is_end = np.abs(s[1:]) >= np.abs(s[:-1])
    start[later_is_end] /= scale[1:][later_is_end]
    end[~later_is_end] /= scale[:-1][~later_is_end]
    return start, end


def dense_columns(branch, names, per_interval: int = 64, threshold: float = VISIBLE) -> DenseColumns:
    """``names`` (parameters or outputs) of ``branch`` between its points (module docstring).

    An interval is cut into pieces over which no column moves by more than ``threshold`` of
    its range over the run, at most ``per_interval`` (``threshold = 0``: ``per_interval``
    pieces everywhere).  Raises :class:`DenseOutputUnavailable` (see :func:`check_dense`).
    """
    check_dense(branch, names)
    pieces = _pieces(branch, names, threshold, int(per_interval))
    delta = np.diff(np.asarray(branch.column("arclength"), float))
    pieces[delta == 0] = 1  # a point recorded twice (an event at a step's end)
    values = {}
    for name in names:
        c = np.asarray(branch.column(name), float)
        start, end = _interval_slopes(branch, name)
        values[name] = [hermite(c[k], start[k], c[k + 1], end[k], delta[k], np.linspace(0.0, 1.0, pieces[k] + 1))
                        for k in range(c.size - 1)]
        for k, row in enumerate(values[name]):  # the stored points themselves, to the last bit
            row[0], row[-1] = c[k], c[k + 1]
    return DenseColumns(values=values, pieces=pieces)
