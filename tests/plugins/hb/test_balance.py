"""AFT residual and Jacobian against finite differences and closed forms."""

import attrs
import numpy as np
import pytest
import scipy.sparse as sp

from contcore_hb.balance import HarmonicBalance
from contcore_hb.orbit import linear_coefficients
from contcore_model.mechanical_system import MechanicalSystem
from tests.plugins.hb.systems import duffing, velocity_coupled


def _fd(fn, x, h=1e-7):
    f0 = fn(x)
    cols = []
    for i in range(x.size):
        e = np.zeros_like(x)
        e[i] = h
        cols.append((fn(x + e) - fn(x - e)) / (2 * h))
    return np.column_stack(cols), f0


@pytest.fixture
def coupled():
    system = velocity_coupled()
    balance = HarmonicBalance.of(system, 3)
    X = 0.3 * np.random.default_rng(4).standard_normal((7, 2))
    return system, balance, X


def test_jacobian_matches_finite_differences_with_velocity_terms(coupled):
    _, balance, X = coupled
    jac, _, _ = balance.jacobian(X, 0.9, 0.02)
    fd, _ = _fd(lambda v: balance.residual(v.reshape(X.shape), 0.9, 0.02).ravel(), X.ravel())
    assert np.max(np.abs(jac.toarray() - fd)) < 1e-7 * np.max(np.abs(fd))


def test_frequency_and_forcing_derivatives_match_finite_differences(coupled):
    _, balance, X = coupled
    _, d_omega, d_eps = balance.jacobian(X, 0.9, 0.02)
    fd_omega, _ = _fd(lambda w: balance.residual(X, w[0], 0.02).ravel(), np.array([0.9]))
    fd_eps, _ = _fd(lambda e: balance.residual(X, 0.9, e[0]).ravel(), np.array([0.02]))
    assert np.allclose(d_omega, fd_omega[:, 0], atol=1e-8)
    assert np.allclose(d_eps, fd_eps[:, 0], atol=1e-10)


def test_sample_by_sample_tangents_agree_with_the_tensor_path(coupled):
    """A system overriding ``internal_force_jacobian`` takes the per-sample path: same Jacobian."""
    system, balance, X = coupled

    @attrs.frozen(kw_only=True, eq=False)
    class Overriding(MechanicalSystem):
        def internal_force_jacobian(self, x, v):
            return MechanicalSystem.internal_force_jacobian(self, x, v)

    other = HarmonicBalance.of(Overriding(**{a.name: getattr(system, a.name) for a in attrs.fields(MechanicalSystem)}), 3)
    assert abs(other.jacobian(X, 0.9, 0.02)[0] - balance.jacobian(X, 0.9, 0.02)[0]).max() < 1e-13


def test_linear_response_solves_the_balance_without_nonlinearity():
    system = attrs.evolve(velocity_coupled(), nonlinearity=())
    balance = HarmonicBalance.of(system, 3)
    X = np.zeros((7, 2))
    X[:3] = linear_coefficients(system, 1.3, 0.02)
    assert np.max(np.abs(balance.residual(X, 1.3, 0.02))) < 1e-15
    assert sp.issparse(balance.jacobian(X, 1.3, 0.02)[0])


def test_single_harmonic_duffing_is_the_classical_amplitude_equation():
    """H = 1: ``((1 - W^2) A + 3 gamma A^3 / 4)^2 + (c W A)^2 = (eps F)^2`` at the HB solution."""
    system = duffing()
    balance = HarmonicBalance.of(system, 1)
    omega, X = 1.05, np.zeros((3, 1))
    X[1] = 0.5
    for _ in range(30):
        jac, _, _ = balance.jacobian(X, omega, system.eps)
        X = X - np.linalg.solve(jac.toarray(), balance.residual(X, omega, system.eps).ravel()).reshape(X.shape)
    A = np.hypot(X[1, 0], X[2, 0])
    lhs = ((1 - omega**2) * A + 0.75 * 0.5 * A**3) ** 2 + (0.02 * omega * A) ** 2
    assert np.max(np.abs(balance.residual(X, omega, system.eps))) < 1e-15
    assert lhs == pytest.approx(system.eps**2, rel=1e-12)
