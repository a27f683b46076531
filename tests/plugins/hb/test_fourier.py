"""The real Fourier basis: transforms, derivative, alias-free products, peak."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_hb.fourier import FourierBasis, alias_free_samples, peak


def test_samples_are_the_series_at_the_phases():
    basis = FourierBasis(harmonics=3, samples=11)
    X = np.random.default_rng(0).standard_normal((7, 2))
    tau = basis.phases
    k = np.arange(1, 4)
    direct = X[0] + np.cos(np.outer(tau, k)) @ X[1::2] + np.sin(np.outer(tau, k)) @ X[2::2]
    assert np.allclose(basis.to_samples(X), direct, atol=1e-14)
    assert np.allclose(basis.synthesis @ X, direct, atol=1e-14)


def test_coefficients_invert_the_samples():
    basis = FourierBasis(harmonics=4, samples=13)
    X = np.random.default_rng(1).standard_normal((9, 3))
    assert np.allclose(basis.to_coefficients(basis.to_samples(X)), X, atol=1e-14)
    assert np.allclose(basis.analysis @ basis.synthesis, np.eye(9), atol=1e-14)


def test_derivative_matches_the_differentiated_series():
    basis = FourierBasis(harmonics=3, samples=64)
    X = np.random.default_rng(2).standard_normal((7, 1))
    h = 1e-6
    shifted = FourierBasis(harmonics=3, samples=64)
    tau = shifted.phases
    k = np.arange(1, 4)

    def series(t):
        return X[0] + np.cos(np.outer(t, k)) @ X[1::2] + np.sin(np.outer(t, k)) @ X[2::2]

    fd = (series(tau + h) - series(tau - h)) / (2 * h)
    assert np.allclose(basis.to_samples(basis.differentiate(X)), fd, atol=1e-8)


def test_cubic_products_are_exact_with_alias_free_sampling():
    """The retained harmonics of x^3 agree with a 10x oversampled transform at N = 4 H + 1."""
    H = 5
    X = np.random.default_rng(3).standard_normal((2 * H + 1, 1))
    exact, fine = FourierBasis(harmonics=H, samples=alias_free_samples(H, 3)), FourierBasis(harmonics=H, samples=400)
    coarse = FourierBasis(harmonics=H, samples=alias_free_samples(H, 3) - 1)
    cube = lambda b: b.to_coefficients(b.to_samples(X) ** 3)  # noqa: E731
    assert np.allclose(cube(exact), cube(fine), atol=1e-12)
    assert not np.allclose(cube(coarse), cube(fine), atol=1e-6)  # one sample fewer aliases


def test_peak_of_a_known_polynomial():
    # g = cos t + 0.5 sin 2t: g' = -sin t + cos 2t = 0 at sin t = 1/2 -> t = pi/6, g = sqrt(3)/2 + sqrt(3)/4
    a = np.array([0.0, 1.0, 0.0, 0.0, 0.5])
    assert peak(a) == pytest.approx(3 * np.sqrt(3) / 4, rel=1e-14)


def test_too_few_samples_are_refused():
    with pytest.raises(ProblemSpecError, match="N > 2 H"):
        FourierBasis(harmonics=4, samples=8)
