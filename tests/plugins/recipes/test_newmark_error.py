"""Newmark shooting against harmonic balance at one Omega: the difference is Newmark's O(h^2)."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_oscillators.two_dof import two_dof
from contcore_recipes.newmark_error import newmark_check


def test_shooting_tends_to_harmonic_balance_at_second_order():
    """Two-dof at Omega = 1.2 (eps = 0.01, x1 about 0.023): shooting with 50 and 100 Newmark steps
    per period against HB with H = 6 and 10.  The HB orbits agree to far below the shooting
    differences (spectral convergence), the differences fall by 4 when N doubles (order 2 to
    0.02; measured 1.993: the h^4 term), and Richardson's extrapolation of the two amplitudes
    lands on the HB amplitude 30 times closer than the finer orbit (measured 150)."""
    check = newmark_check(two_dof(), 1.2, steps=(50, 100), harmonics=(6, 10), output="x1")
    assert max(check.newton_residuals) < 1e-12
    truncation = check.balance_differences()[0]
    assert truncation < 1e-3 * check.state_differences[-1]
    assert check.orders == pytest.approx([2.0], abs=0.02)
    amplitude_order = np.log2(abs(check.amplitude_differences[0] / check.amplitude_differences[1]))
    assert amplitude_order == pytest.approx(2.0, abs=0.02)
    reference = check.reference.amplitude
    assert abs(check.extrapolated_amplitude - reference) < abs(check.amplitudes[-1] - reference) / 30


def test_one_step_count_is_refused():
    with pytest.raises(ProblemSpecError, match="two step counts"):
        newmark_check(two_dof(), 1.05, steps=(64,), harmonics=(8,), output="x1")
