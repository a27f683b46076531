"""Step-size control of the atlas: growth by corrector iterations, the fold-pair guard, loops.

A step ``h`` that converged in few corrector iterations grows (x1.6 for <= 2, x1.2 for 3),
one that needed many shrinks (x0.6 above 5), within ``[hmin, hmax]``.  A converged step is
refused and halved when the tangent turns by more than ``max_angle`` or when the first
active parameter probably turns twice inside it (:func:`turns_twice`).
"""

from __future__ import annotations

import numpy as np


def next_step(h: float, iterations: int, settings) -> float:
    """The step after one that converged in ``iterations`` corrector iterations."""
    factor = 1.6 if iterations <= 2 else 1.2 if iterations == 3 else 1.0 if iterations <= 5 else 0.6
    return float(np.clip(h * factor, settings.hmin, settings.hmax))


def closes(U_prev, U_new, U_start, t_start, h) -> bool:
    """Whether the step ``U_prev -> U_new`` passes the start ``U_start`` again, in the start's
    direction ``t_start`` and within ``h / 4`` (a closed loop)."""
    if U_new.shape != U_start.shape or U_prev.shape != U_start.shape:
        return False
    seg = U_new - U_prev
    lam = np.clip((U_start - U_prev) @ seg / max(seg @ seg, 1e-300), 0.0, 1.0)
    dist = np.linalg.norm(U_prev + lam * seg - U_start)
    return dist < 0.25 * h and lam < 1.0 and (seg @ t_start) > 0


def turns_twice(U0, t0, U1, t1, j: int, resolution: float = 0.0, chord: float | None = None) -> bool:
    r"""Whether component ``j`` probably has two turning points between two curve points.

    With the chord length ``h = ||U1 - U0||`` (``chord``: its length in the run's step norm,
    where the tangents are unit vectors of that norm, :mod:`contcore.step_norm`) and
    ``tau = s / h``, the cubic Hermite interpolant of ``U_j`` through the ends and their unit
    tangents has the slope

    .. math:: g(\tau) = d_0 + (6m - 4d_0 - 2d_1)\tau + 3(d_0 + d_1 - 2m)\tau^2,
              \qquad d_k = t_{k,j}, \quad m = (U_{1,j} - U_{0,j}) / h .

    If ``d_0, d_1`` have the same sign (no single fold, which the tests see) but ``g`` takes
    the other sign at its extremum inside ``(0, 1)``, the step probably holds a pair of folds:
    for ``d_0 = d_1 = d`` that is a net change ``m < d / 3``, a third of what the tangents
    predict.  Halving such steps costs a few steps near a fold pair; far from one ``m ~ d``.

    A component that the tangents move by no more than ``resolution`` over the step
    (``h max(|d_0|, |d_1|) <= resolution``, the corrector's accuracy) is constant to rounding
    there, and the shape of its interpolant is noise: near a homoclinic orbit the parameter
    of a cycle family stops moving (tangent components of 1e-13) while the period grows, and
    reading that noise as fold pairs halved every step down to ``hmin`` (AUTO demos ab, lor).
    """
    d0, d1 = float(t0[j]), float(t1[j])
    h = float(np.linalg.norm(U1 - U0)) if chord is None else float(chord)
    if h == 0.0 or d0 * d1 <= 0.0 or h * max(abs(d0), abs(d1)) <= resolution:
        return False
    m = (float(U1[j]) - float(U0[j])) / h
    b = 6.0 * m - 4.0 * d0 - 2.0 * d1
    c = 3.0 * (d0 + d1 - 2.0 * m)
    if c == 0.0:
        return False
    tau = -b / (2.0 * c)
    return 0.0 < tau < 1.0 and (d0 + b * tau + c * tau * tau) * d0 < 0.0


# a parameter that moves by less than this fraction of the step length can only hide a fold
# pair whose extent in that parameter is as small: nothing a figure, a table or a two-parameter
# curve resolves, while near a homoclinic orbit (parameter converging like exp(-c T)) every
# step would be halved for it
FOLD_GUARD_SLOPE = 1e-6


def fold_guard_resolution(newton_tol: float, h: float, p0: float, p1: float) -> float:
    """The ``resolution`` of :func:`turns_twice` for a step of length ``h`` from parameter value
    ``p0`` to ``p1``: the corrector's accuracy ``10 newton_tol (1 + |p|)``, or the motion
    ``FOLD_GUARD_SLOPE h``, whichever is larger."""
    return max(10.0 * newton_tol * (1.0 + max(abs(float(p0)), abs(float(p1)))), FOLD_GUARD_SLOPE * h)


def generic_row(size: int) -> np.ndarray:
    """A fixed pseudo-random unit row: transversal to any given curve with probability one."""
    row = np.random.default_rng(12345).standard_normal(size)
    return row / np.linalg.norm(row)
