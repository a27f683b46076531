"""Matrix-free products, the mean-tangent preconditioner and matrix-free Hill exponents."""

import attrs
import numpy as np
import pytest

from contcore_hb.balance import HarmonicBalance
from contcore_hb.hill import hill_exponents, hill_exponents_matrix_free
from contcore_hb.linearisation import Linearisation
from tests.plugins.hb.systems import velocity_coupled


@pytest.fixture
def state():
    system = velocity_coupled()
    balance = HarmonicBalance.of(system, 3)
    X = 0.3 * np.random.default_rng(5).standard_normal((7, 2))
    return balance, X, Linearisation(balance, X, 0.9)


def test_products_equal_the_assembled_jacobian(state):
    balance, X, lin = state
    jac, d_omega, _ = balance.jacobian(X, 0.9, 0.02)
    Y = np.random.default_rng(6).standard_normal(X.shape)
    assert np.allclose(lin.apply(Y).ravel(), jac @ Y.ravel(), atol=1e-13)
    assert np.allclose(lin.d_omega(X).ravel(), d_omega, atol=1e-13)
    d2, d1, _ = balance.hill_matrices(X, 0.9)
    assert np.allclose(lin.hill_damping(Y).ravel(), d1 @ Y.ravel(), atol=1e-13)


def test_preconditioner_is_the_exact_inverse_without_nonlinearity():
    system = attrs.evolve(velocity_coupled(), nonlinearity=())
    balance = HarmonicBalance.of(system, 3)
    lin = Linearisation(balance, np.zeros((7, 2)), 0.9)
    R = np.random.default_rng(7).standard_normal((7, 2))
    for sigma in (0.0, 0.05):
        assert np.allclose(lin.apply_shifted(lin.precondition(R, sigma), sigma), R, atol=1e-12)


def test_gmres_solve_inverts_the_jacobian(state):
    balance, X, lin = state
    R = np.random.default_rng(8).standard_normal(X.shape)
    assert np.allclose(lin.apply(lin.solve(R)), R, atol=1e-9)


def test_matrix_free_exponents_are_the_assembled_shift_invert_exponents(state):
    balance, X, lin = state
    assembled = hill_exponents(*balance.hill_matrices(X, 0.9), 0.9, 7, 2, n_eigs=8, shift=1e-3, dense=False)
    free = hill_exponents_matrix_free(lin, 0.9, 7, 2, n_eigs=8, shift=1e-3, rtol=1e-10)
    assert free.multipliers.size == assembled.multipliers.size >= 2
    assert np.allclose(free.exponents, assembled.exponents, atol=1e-8)
    assert np.max(free.residuals) < 1e-9


def test_matrix_free_continuation_follows_the_assembled_one():
    """Two-dof from Omega = 1.1, five equal steps: the same orbits and stability either way."""
    from contcore.atlas import continuation
    from contcore.settings import Settings
    from contcore_hb.orbit import harmonic_balance_orbit
    from contcore_oscillators.two_dof import two_dof

    settings = Settings(h0=0.02, hmin=0.02, hmax=0.02, max_steps=5, directions=(-1,), krylov_rtol=1e-11,
                        max_krylov=60)
    runs = [continuation(harmonic_balance_orbit(two_dof(), 1.1, harmonics=5, solver=free, n_eigs=8),
                         ("Omega",), settings=settings) for free in ("assembled", "matrix-free")]
    assembled, free = runs
    assert free.n_points == assembled.n_points == 6
    assert np.allclose(np.array(free.solutions), np.array(assembled.solutions), atol=1e-8)
    assert np.array_equal(free.column("n_unstable"), assembled.column("n_unstable"))
