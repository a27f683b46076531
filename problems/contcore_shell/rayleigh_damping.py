r"""Rayleigh damping ``C = alpha M + beta K`` fitted to two modal damping ratios.

A mode of natural frequency ``omega`` gets ``zeta(omega) = (alpha / omega + beta omega) / 2``.
Requiring ``zeta(omega_1) = zeta(omega_2) = zeta`` gives (spec shell_fe.md, Sect. 10)

.. math:: \beta = \frac{2\zeta}{\omega_1 + \omega_2},\qquad
          \alpha = \frac{2\zeta\,\omega_1\omega_2}{\omega_1 + \omega_2}.
"""

from __future__ import annotations

import numpy as np

from contcore.errors import ProblemSpecError


def rayleigh_coefficients(omega_1: float, omega_2: float, damping_ratio: float) -> tuple[float, float]:
    """``(alpha [1/s], beta [s])`` giving damping ratio ``damping_ratio`` at ``omega_1`` and ``omega_2`` [rad/s]."""
    for name, value in (("omega_1", omega_1), ("omega_2", omega_2)):
        if not np.isfinite(value) or value <= 0:
            raise ProblemSpecError(f"rayleigh_coefficients: `{name}` = {value!r} must be a positive frequency")
    if not np.isfinite(damping_ratio) or damping_ratio < 0:
        raise ProblemSpecError(
            f"rayleigh_coefficients: `damping_ratio` = {damping_ratio!r} must be non-negative"
        )
    total = omega_1 + omega_2
    return 2 * damping_ratio * omega_1 * omega_2 / total, 2 * damping_ratio / total


def modal_damping_ratios(omega: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    """``zeta = (alpha / omega + beta omega) / 2`` at natural frequencies ``omega`` [rad/s]."""
    omega = np.asarray(omega, dtype=float)
    return 0.5 * (alpha / omega + beta * omega)
