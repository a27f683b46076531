"""Rayleigh damping fit (spec shell_fe.md, Sect. 10)."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_shell.rayleigh_damping import modal_damping_ratios, rayleigh_coefficients

OMEGA = [149.2239, 298.7812, 339.7355, 353.5618, 426.1677]


def test_fit_gives_the_requested_ratio_at_both_modes():
    alpha, beta = rayleigh_coefficients(OMEGA[0], OMEGA[1], 0.002)
    assert np.allclose(modal_damping_ratios(OMEGA[:2], alpha, beta), 0.002, rtol=1e-14)


def test_reference_model_damping_ratios_of_higher_modes():
    alpha, beta = rayleigh_coefficients(OMEGA[0], OMEGA[1], 0.002)
    assert alpha == pytest.approx(0.3980785, rel=1e-6) and beta == pytest.approx(8.928469e-6, rel=1e-6)
    assert np.allclose(modal_damping_ratios(OMEGA[2:], alpha, beta), [2.102524e-3, 2.141338e-3, 2.369557e-3], rtol=1e-6)


@pytest.mark.parametrize("args, name", [((-1.0, 2.0, 0.1), "omega_1"), ((1.0, np.nan, 0.1), "omega_2"), ((1.0, 2.0, -0.1), "damping_ratio")])
def test_bad_inputs_are_rejected_by_name(args, name):
    with pytest.raises(ProblemSpecError, match=name):
        rayleigh_coefficients(*args)
