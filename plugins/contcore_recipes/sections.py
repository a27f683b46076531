r"""Stroboscopic sections of ROM attractors against the full system (paper Figs. chaos&isola, chaos_x2).

The reduced model ``rom.cartesian`` is autonomous (rotating frame), so its states sampled
every forcing period ``T = 2 pi / Omega`` map to points of the full system's
period-``T`` map at forcing phase 0 (``rom.poincare_points``, spec ssm.md §5.3):

* :func:`rom_section` — such points along an attractor of the ROM after a transient;
* :func:`cycle_curve` — the closed curve of a torus: one period of a ROM limit cycle, densely
  sampled at any times, mapped by the same parametrisation;
* :func:`full_section` — the full system (``system.first_order_field()``) integrated from a
  point of the ROM's section and sampled every ``T``;
* :func:`section_distance` — for each full-system point the distance to the nearest ROM
  point, divided by the diameter of the ROM's point set

  .. math:: d_k = \min_j \Vert z^{full}_k - z^{rom}_j \Vert / \operatorname{diam}\{z^{rom}_j\}.

  For a torus against its dense curve this is the distance to the curve; for a chaotic
  attractor it measures how far the full system's points lie from the ROM's cloud.
"""

from __future__ import annotations

import numpy as np

from contcore.errors import ProblemSpecError
from contcore_dynamics import integrate, stroboscopic_section


def rom_section(rom, x0, omega: float, eps: float, *, n_transient: int, n_periods: int,
                rtol: float = 1e-9, atol: float = 1e-11) -> np.ndarray:
    """Full states ``(2n, n_periods)`` of the ROM trajectory from ``x0`` at ``t = k 2 pi / Omega``.

    The first ``n_transient`` forcing periods are integrated and dropped.
    """
    if int(n_periods) < 1 or int(n_transient) < 0:
        raise ProblemSpecError(f"`n_periods` = {n_periods} must be >= 1 and `n_transient` = {n_transient} >= 0")
    period = 2 * np.pi / float(omega)
    times = period * np.arange(int(n_transient), int(n_transient) + int(n_periods))
    traj = integrate(rom.cartesian, np.asarray(x0, float), [omega, eps], (0.0, times[-1] + 0.5 * period),
                     t_eval=times, rtol=rtol, atol=atol)
    return rom.poincare_points(traj.state, omega, eps)


def cycle_curve(rom, cycle_states, omega: float, eps: float) -> np.ndarray:
    """Full states ``(2n, m)`` of the torus' section curve from ROM states ``(2M, m)`` along one period."""
    return rom.poincare_points(np.asarray(cycle_states, float), omega, eps)


def full_section(rom, z0, omega: float, eps: float, *, n_periods: int, n_transient: int = 0,
                 rtol: float = 1e-8, atol: float = 1e-10) -> np.ndarray:
    """Full-system states ``(2n, n_periods)`` of the period-``2 pi / Omega`` map from full state ``z0``."""
    section = stroboscopic_section(rom.system.first_order_field(), np.asarray(z0, float), [omega, eps],
                                   n_periods=int(n_periods), n_transient=int(n_transient), rtol=rtol, atol=atol)
    return section.states


def section_distance(points, reference) -> np.ndarray:
    """``d_k``: distance of each column of ``points`` to the nearest column of ``reference`` / its diameter."""
    points, reference = np.asarray(points, float), np.asarray(reference, float)
    if points.ndim != 2 or reference.ndim != 2 or points.shape[0] != reference.shape[0]:
        raise ProblemSpecError(
            f"`points` {points.shape} and `reference` {reference.shape} must be (dim, k) arrays of one dim"
        )
    centre = reference.mean(axis=1, keepdims=True)
    diameter = 2.0 * float(np.max(np.linalg.norm(reference - centre, axis=0)))
    nearest = np.empty(points.shape[1])
    for start in range(0, points.shape[1], 256):  # chunks keep the distance matrix small
        block = points[:, start : start + 256]
        nearest[start : start + block.shape[1]] = np.min(
            np.linalg.norm(block[:, :, None] - reference[:, None, :], axis=0), axis=1)
    return nearest / diameter
