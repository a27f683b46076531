"""PSD of sampled signals: peak location, Parseval, peaked versus broadband."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_dynamics.reference_systems import henon
from contcore_dynamics.spectrum import power_spectral_density


def henon_sequence(n=4096):
    dmap, x, out = henon(), np.array([0.1, 0.1]), []
    for _ in range(n + 100):
        x = dmap.image(x, [1.4, 0.3])
        out.append(x[0])
    return np.array(out[100:])


def test_peak_of_a_sine_is_at_its_frequency():
    t = np.arange(4096) / 50.0
    spec = power_spectral_density(np.sin(2 * np.pi * 3.0 * t), sample_rate=50.0, method="periodogram")
    assert spec.peak_frequencies(1)[0] == pytest.approx(3.0, abs=50.0 / 4096)


def test_integral_of_the_density_is_the_variance():
    rng = np.random.default_rng(1)
    values = rng.standard_normal(8192)
    spec = power_spectral_density(values, sample_rate=2.0, window="boxcar", method="periodogram")
    df = spec.frequency[1] - spec.frequency[0]
    assert np.sum(spec.density) * df == pytest.approx(np.var(values), rel=1e-10)


def test_quasi_periodic_sequence_has_isolated_peaks():
    k = np.arange(4096)
    rho = np.sqrt(2.0) - 1.0
    values = np.cos(2 * np.pi * rho * k) + 0.3 * np.cos(4 * np.pi * rho * k + 1.0)
    assert power_spectral_density(values).peak_power_fraction() > 0.99


def test_henon_sequence_is_broadband():
    assert power_spectral_density(henon_sequence()).peak_power_fraction() < 0.5


def test_short_signal_is_rejected():
    with pytest.raises(ProblemSpecError, match="values"):
        power_spectral_density(np.ones(3))
