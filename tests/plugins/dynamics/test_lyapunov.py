"""Lyapunov exponents against published values and closed forms."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_dynamics.lyapunov import lyapunov_spectrum, map_lyapunov_spectrum
from contcore_dynamics.reference_systems import henon, lorenz, stuart_landau_pair, van_der_pol

LORENZ_P = [10.0, 28.0, 8.0 / 3.0]
LORENZ_MLE = 0.9056  # Sprott (2003)
HENON_MLE = 0.41922  # Sprott (2003)


def test_lorenz_maximum_exponent_matches_published_value_within_three_percent():
    est = lyapunov_spectrum(lorenz(), [1.0, 1.0, 1.0], LORENZ_P, t_total=200.0, t_transient=20.0,
                            rtol=1e-8, atol=1e-10)
    assert est.maximum == pytest.approx(LORENZ_MLE, rel=0.03)


def test_lorenz_spectrum_sums_to_the_constant_divergence():
    est = lyapunov_spectrum(lorenz(), [1.0, 1.0, 1.0], LORENZ_P, t_total=100.0, t_transient=20.0,
                            n_exponents=3, rtol=1e-8, atol=1e-10)
    # the sum of all exponents is the time average of div f = -(sigma + 1 + beta)
    assert est.exponents.sum() == pytest.approx(-(10.0 + 1.0 + 8.0 / 3.0), abs=1e-3)
    assert abs(est.exponents[1]) < 0.02


@pytest.mark.slow
def test_lorenz_maximum_exponent_long_run_within_one_percent():
    est = lyapunov_spectrum(lorenz(), [1.0, 1.0, 1.0], LORENZ_P, t_total=3000.0, t_transient=20.0,
                            rtol=1e-8, atol=1e-10)
    assert est.maximum == pytest.approx(LORENZ_MLE, rel=0.01)


def test_henon_exponents_match_published_value_and_jacobian_determinant():
    est = map_lyapunov_spectrum(henon(), [0.1, 0.1], [1.4, 0.3], n_iterations=20000,
                                n_transient=100, n_exponents=2)
    assert est.maximum == pytest.approx(HENON_MLE, rel=0.01)
    # |det Dg| = b everywhere, so the exponents sum to log b
    assert est.exponents.sum() == pytest.approx(np.log(0.3), abs=1e-10)


def test_stable_limit_cycle_has_a_zero_and_a_negative_exponent():
    est = lyapunov_spectrum(van_der_pol(), [2.0, 0.0], [1.0], t_total=150.0, t_transient=30.0,
                            n_exponents=2)
    assert abs(est.exponents[0]) < 0.01
    assert est.exponents[1] < -0.5


def test_stable_torus_has_two_zero_exponents_and_the_radial_rates():
    est = lyapunov_spectrum(stuart_landau_pair(), [0.5, 0.0, 0.0, 0.5], [1.0, np.sqrt(2.0)],
                            t_total=100.0, t_transient=20.0, n_exponents=4)
    # on |z| = 1 the radial rate of (1 - |z|^2) z is 1 - 3 = -2; the angles are neutral
    np.testing.assert_allclose(est.exponents, [0.0, 0.0, -2.0, -2.0], atol=0.02)


def test_running_estimate_ends_at_the_reported_exponent():
    est = lyapunov_spectrum(van_der_pol(), [2.0, 0.0], [1.0], t_total=20.0, dt=0.5)
    assert est.running.shape == (40, 1)
    assert est.running[-1, 0] == est.maximum
    np.testing.assert_allclose(est.times, 0.5 * np.arange(1, 41))


def test_too_many_exponents_is_rejected_with_the_argument_named():
    with pytest.raises(ProblemSpecError, match="n_exponents"):
        lyapunov_spectrum(van_der_pol(), [2.0, 0.0], [1.0], t_total=1.0, n_exponents=3)


@pytest.mark.slow
def test_two_dof_rom_chaotic_attractor_has_the_published_exponent():
    """Paper Sect. 3.3: the O(7) SSM ROM of the coupled oscillators at Omega = 1.0027,
    eps = 0.01 is chaotic with maximum Lyapunov exponent 0.001 (Fig. chaos_x2, right)."""
    from contcore_oscillators.two_dof import two_dof
    from contcore_ssm import reduce

    rom = reduce(two_dof(eps=0.01), master=(0, 1), order=7, resonance=(1, 2))
    period = 2 * np.pi / 1.0027
    est = lyapunov_spectrum(rom.cartesian, [0.01, 0.0, 0.0, 0.0], [1.0027, 0.01],
                            t_total=20000 * period, t_transient=1500 * period, dt=10 * period,
                            rtol=1e-8, atol=1e-10)
    assert est.maximum == pytest.approx(1e-3, abs=2e-4)
    assert est.maximum > 3 * est.spread()
