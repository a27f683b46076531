r"""Tuning the rise ``a0`` of the curved beam to an internal resonance of its first two modes.

The undamped linear frequencies are :math:`\omega_k = \sqrt{\lambda_k}` with ``lambda_k`` the
eigenvalues of ``(K + H, M = I)``. The antisymmetric modes (even ``j``) do not feel the
curvature (``d_j = 0``), so ``omega = (j pi)^2`` for them; the rank-one ``H = kappa d d^T``
raises one symmetric frequency from ``pi^2`` towards (but below) ``9 pi^2``. Hence the ratio
``omega_2 / omega_1`` of the two lowest frequencies, as a function of ``a0 >= 0``, falls from
4 to 1 where the first symmetric frequency crosses ``4 pi^2`` (at ``a0_cross``) and then rises
again. A ratio in ``(1, 4)`` is met once below ``a0_cross`` (symmetric mode lowest) and, if it
is small enough, once above it (antisymmetric mode lowest: the paper's configuration). The
frequencies depend on ``a0`` only through ``sqrt(kappa) a0``.
"""

from __future__ import annotations

import numbers

import numpy as np
import scipy.linalg
import scipy.optimize

from contcore.errors import ProblemSpecError
from contcore_beam import galerkin

_UPPER_BRACKET_FACTOR = 10.0


def linear_frequencies(n: int, kappa: float, a0: float) -> np.ndarray:
    """Undamped linear natural frequencies ``sqrt(eig(K + H))``, ascending, length ``n``."""
    return np.sqrt(scipy.linalg.eigvalsh(galerkin.linear_stiffness(n, kappa, a0)))


def crossing_a0(n: int, kappa: float) -> float:
    r"""The rise at which the first symmetric frequency equals the antisymmetric ``4 pi^2``.

    ``lambda`` is an eigenvalue of ``diag(k) + kappa d d^T`` (``d = a0 delta``) away from the
    ``k_j`` iff the secular equation :math:`1 + \kappa a_0^2 \sum_j \delta_j^2 / (k_j - \lambda) = 0`
    holds; solved for ``a0`` at ``lambda = (2 pi)^4``.
    """
    _check_model("crossing_a0", n, kappa)
    k = galerkin.bending_stiffness(n)
    delta = galerkin.curvature_load(n, 1.0)
    odd = delta != 0.0
    secular = np.sum(delta[odd] ** 2 / (k[odd] - (2.0 * np.pi) ** 4))
    return float(np.sqrt(-1.0 / (kappa * secular)))


def _check_model(caller, n, kappa):
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 2:
        raise ProblemSpecError(f"{caller}: `n` = {n!r} must be an integer >= 2")
    if not isinstance(kappa, numbers.Real) or not np.isfinite(kappa) or kappa <= 0:
        raise ProblemSpecError(f"{caller}: `kappa` = {kappa!r} must be a finite number > 0")


def _check_ratio(ratio):
    if not isinstance(ratio, numbers.Real) or not np.isfinite(ratio) or ratio <= 1.0:
        raise ProblemSpecError(
            f"tune_a0: `ratio` = {ratio!r} must be a finite frequency ratio omega_2/omega_1 > 1"
        )


def _checked_bracket(bracket) -> tuple[float, float]:
    try:
        lo, hi = (float(b) for b in bracket)
    except (TypeError, ValueError):
        lo = hi = float("nan")
    if not (np.isfinite(lo) and np.isfinite(hi) and 0.0 <= lo < hi):
        raise ProblemSpecError(
            f"tune_a0: `bracket` = {bracket!r} must be two finite rises 0 <= lo < hi"
        )
    return lo, hi


def tune_a0(n: int = 5, kappa: float = 1.0, ratio: float = 2.0, bracket=None) -> float:
    """The rise ``a0`` giving ``omega_2 / omega_1 = ratio`` for the two lowest linear frequencies.

    Solved by Brent's method on ``omega_2(a0) / omega_1(a0) - ratio`` (eigenvalues of
    ``K + H``, see the module docstring for the two solution branches).

    Parameters
    ----------
    n : int
        Number of sine modes (>= 2).
    kappa : float
        Slenderness ``A L^2 / I`` (> 0).
    ratio : float
        Target frequency ratio (> 1); 2.0 for the 1:2 internal resonance.
    bracket : (float, float) or None
        Interval of ``a0`` searched. ``None``: ``(a0_cross, 10 a0_cross)``, the branch on which
        the antisymmetric mode ``sin(2 pi xi)`` is the lowest mode (the paper's choice,
        ``a0 ~ 14.2365`` for ``n = 5, kappa = 1``). Pass ``(0, a0_cross)`` (see
        :func:`crossing_a0`) for the branch on which the symmetric mode is the lowest.

    Returns
    -------
    float
        The rise ``a0`` (dimensionless, ``Z_0 / L`` scale of paper eq. overL).

    Raises
    ------
    ProblemSpecError
        If the ratio does not cross ``ratio`` inside ``bracket``; the message gives the ratios
        at both ends.
    """
    _check_model("tune_a0", n, kappa)
    _check_ratio(ratio)
    if bracket is None:
        a_cross = crossing_a0(n, kappa)
        bracket = (a_cross, _UPPER_BRACKET_FACTOR * a_cross)
    lo, hi = _checked_bracket(bracket)

    def mismatch(a0):
        omega = linear_frequencies(n, kappa, a0)
        return omega[1] / omega[0] - ratio

    g_lo, g_hi = mismatch(lo), mismatch(hi)
    if np.sign(g_lo) == np.sign(g_hi):
        raise ProblemSpecError(
            f"tune_a0: no a0 in `bracket` = ({lo:.6g}, {hi:.6g}) gives omega_2/omega_1 = {ratio}: "
            f"the ratio is {g_lo + ratio:.6g} at a0 = {lo:.6g} and {g_hi + ratio:.6g} at "
            f"a0 = {hi:.6g}; choose another bracket or ratio"
        )
    return float(scipy.optimize.brentq(mismatch, lo, hi, xtol=1e-13, rtol=4 * np.finfo(float).eps))
