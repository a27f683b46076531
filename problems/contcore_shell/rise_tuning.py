"""Tuning the rise ``w`` of the panel for an exact ``omega_2 / omega_1`` ratio (1:2 resonance).

Solves ``omega_2(w) / omega_1(w) = ratio`` by Brent's method; each evaluation assembles the
linear model and solves one sparse eigenproblem.  The ratio is not monotone in ``w`` over
all rises (modes exchange order at small rises), so the bracket must contain one crossing;
for the paper's panel the ratio grows from 1.72 at w = 0.03 m to 2.14 at w = 0.1 m.
"""

from __future__ import annotations

import attrs
import numpy as np
from scipy.optimize import brentq

from contcore.errors import ProblemSpecError
from contcore_shell.shell_model import ShellParameters, shell_fe_model


def frequency_ratio(params: ShellParameters) -> float:
    """``omega_2 / omega_1`` of the supported panel."""
    omega, _ = shell_fe_model(params).natural_modes(2)
    return float(omega[1] / omega[0])


def tune_rise(
    params: ShellParameters | None = None,
    ratio: float = 2.0,
    bracket: tuple[float, float] = (0.035, 0.05),
    xtol: float = 1e-10,
) -> float:
    """Rise ``w`` [m] in ``bracket`` with ``omega_2 / omega_1 = ratio`` (other parameters from ``params``)."""
    params = ShellParameters() if params is None else params
    lo, hi = bracket
    if not 0 < lo < hi:
        raise ProblemSpecError(f"tune_rise: `bracket` = {bracket!r} must satisfy 0 < lo < hi")

    def mismatch(rise: float) -> float:
        return frequency_ratio(attrs.evolve(params, rise=rise)) - ratio

    f_lo, f_hi = mismatch(lo), mismatch(hi)
    if np.sign(f_lo) == np.sign(f_hi):
        raise ProblemSpecError(
            f"tune_rise: omega_2/omega_1 - {ratio} has the same sign at both ends of `bracket` = "
            f"{bracket!r} ({f_lo:+.4g}, {f_hi:+.4g}); widen or move the bracket"
        )
    return float(brentq(mismatch, lo, hi, xtol=xtol))
