r"""Full-system reference for a predicted invariant torus: stroboscopic points of a forward run.

A torus predicted by the SSM reduction (a limit cycle of the reduced model) cuts the section
``t = 0 mod 2 pi / Omega`` in a closed curve (spec ssm.md 5.3).  The full model, started on
that curve and marched with a fixed number of steps per period (the paper: generalized-alpha,
500), returns to the section once per period; if the prediction is right, the returns lie on
the curve and, after ``T_s / T`` periods, cover it.  The agreement is measured by the
Hausdorff distance between the returns and the curve (a closed polyline), in the plane of
chosen outputs and their rates ``(w . x, w . x' / Omega)``, relative to the curve's diameter:

.. math::

    d_H = \max\Bigl(\max_k \operatorname{dist}(y_k, \Gamma),\; \max_{c \in \Gamma} \min_k |c - y_k|\Bigr).
"""

from __future__ import annotations

import numpy as np
from attrs import frozen

from contcore.errors import ProblemSpecError
from contcore_dynamics.implicit_schemes import ImplicitScheme, generalized_alpha
from contcore_dynamics.period_map import StepMarcher, march


def stroboscopic_march(system, z0, Omega: float, n_periods: int, *, steps_per_period: int = 500,
                       eps: float | None = None, scheme: ImplicitScheme | None = None,
                       tol: float = 1e-10) -> np.ndarray:
    """States ``(2n, n_periods + 1)`` at ``t = k 2 pi / Omega`` of one continuous run from ``z0``.

    Parameters
    ----------
    system : MechanicalSystem
    z0 : (2n,) array
        ``(x(0), x'(0))`` at forcing phase 0 (e.g. ``rom.torus(...).initial_state``).
    Omega : float
        Forcing frequency [rad/s].
    n_periods : int
        Periods to march.
    steps_per_period : int
        Fixed steps per period.
    eps : float or None
        Forcing amplitude factor (default ``system.eps``).
    scheme : ImplicitScheme or None
        Default generalized-alpha with ``rho_inf = 0.9``; the acceleration is carried across
        periods (one continuous run).
    tol : float
        Per-step balance tolerance.
    """
    if int(n_periods) < 1:
        raise ProblemSpecError(f"`n_periods` = {n_periods} must be >= 1")
    scheme = generalized_alpha(0.9) if scheme is None else scheme
    eps = system.eps if eps is None else float(eps)
    marcher = StepMarcher(system, Omega, eps, steps_per_period, scheme, tol=tol)
    _, saved, _ = march(marcher, z0, int(n_periods) * marcher.N, save_every=marcher.N,
                        restart_each_period=False)
    return saved


def output_plane(system, states: np.ndarray, outputs, Omega: float) -> np.ndarray:
    """``(2 len(outputs), k)``: ``w . x`` of each output, then ``w . x' / Omega`` (metres)."""
    n = system.n
    weights = np.stack([system.output_weights(name) for name in outputs])
    return np.concatenate([weights @ states[:n], weights @ states[n:] / Omega])


def _point_to_polyline(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Distance of each column of ``points`` to the closed polyline through ``vertices`` (columns)."""
    a = vertices
    b = np.roll(vertices, -1, axis=1)
    ab = b - a
    length2 = np.maximum(np.einsum("ij,ij->j", ab, ab), np.finfo(float).tiny)
    rel = points[:, :, None] - a[:, None, :]
    t = np.clip(np.einsum("ikj,ij->kj", rel, ab) / length2, 0.0, 1.0)
    gap = rel - t[None] * ab[:, None, :]
    return np.sqrt(np.min(np.einsum("ikj,ikj->kj", gap, gap), axis=1))


@frozen(kw_only=True)
class CurveDistance:
    """How far points lie from a closed curve, and how well they cover it.

    Parameters
    ----------
    off_curve : float
        ``max_k dist(y_k, curve)``.
    uncovered : float
        ``max over curve vertices of min_k |c - y_k|``.
    diameter : float
        Largest distance between two curve vertices.
    """

    off_curve: float
    uncovered: float
    diameter: float

    @property
    def hausdorff(self) -> float:
        """``max(off_curve, uncovered)``."""
        return max(self.off_curve, self.uncovered)

    @property
    def relative(self) -> float:
        """Hausdorff distance over the curve's diameter."""
        return self.hausdorff / self.diameter


def curve_distance(curve: np.ndarray, points: np.ndarray) -> CurveDistance:
    """Hausdorff distance between a closed polyline ``curve`` ``(d, m)`` and ``points`` ``(d, k)``."""
    curve, points = np.asarray(curve, float), np.asarray(points, float)
    if curve.ndim != 2 or points.ndim != 2 or curve.shape[0] != points.shape[0] or curve.shape[1] < 3:
        raise ProblemSpecError(
            f"`curve` {curve.shape} and `points` {points.shape} must be (d, m) and (d, k) with m >= 3"
        )
    off = float(np.max(_point_to_polyline(points, curve)))
    gaps = np.linalg.norm(curve[:, :, None] - points[:, None, :], axis=0)
    diameter = float(np.max(np.linalg.norm(curve[:, :, None] - curve[:, None, :], axis=0)))
    return CurveDistance(off_curve=off, uncovered=float(np.max(np.min(gaps, axis=1))), diameter=diameter)
