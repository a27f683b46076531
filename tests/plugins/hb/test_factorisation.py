"""The DOF-major block matrices, the nested-dissection order and the factorised solver."""

import numpy as np
import pytest
import scipy.sparse as sp

from contcore.atlas import continuation
from contcore.settings import Settings
from contcore_hb.balance import HarmonicBalance
from contcore_hb.blocks import HarmonicBlocks
from contcore_hb.ordering import nested_dissection
from contcore_hb.orbit import harmonic_balance_orbit
from contcore_oscillators.two_dof import two_dof
from tests.plugins.hb.systems import velocity_coupled


def test_nested_dissection_is_a_permutation_that_separates_a_grid():
    """A 12 x 12 grid: a permutation, and the last vertices (the top separator) split the rest."""
    n = 12
    grid = sp.kron(sp.eye(n), sp.diags([1.0, 1.0], [-1, 1], shape=(n, n))) + sp.kron(
        sp.diags([1.0, 1.0], [-1, 1], shape=(n, n)), sp.eye(n))
    order = nested_dissection(grid, leaf=8)
    assert np.array_equal(np.sort(order), np.arange(n * n))
    from scipy.sparse.csgraph import connected_components
    separator = order[-n:]
    rest = np.setdiff1d(np.arange(n * n), separator)
    parts, _ = connected_components(sp.csr_array(grid)[rest][:, rest], directed=False)
    assert parts == 2


def test_block_matrices_are_the_assembled_hill_matrices():
    """Delta_0 = J_X, Delta_1, Delta_2 in the DOF-major permuted numbering, velocity terms included."""
    balance = HarmonicBalance.of(velocity_coupled(), 3)
    X = 0.3 * np.random.default_rng(5).standard_normal((7, 2))
    blocks = HarmonicBlocks(balance)
    d2, d1, d0 = balance.hill_matrices(X, 0.9)
    delta0, delta1 = blocks.values(X, 0.9)
    eye = np.eye(balance.size)
    for data, reference in ((delta0, d0), (delta1, d1), (blocks.mass_values(), d2)):
        dense = blocks.matrix(data).toarray()
        expected = blocks.to_blocked(blocks.to_blocked(reference.toarray()).T).T
        assert np.allclose(dense, expected, atol=1e-13)
    assert np.allclose(blocks.from_blocked(blocks.to_blocked(eye)), eye)


def test_factorised_continuation_follows_the_assembled_one():
    """Two-dof from Omega = 1.1, five equal steps: the same orbits and stability either way, one LU per orbit."""
    settings = Settings(h0=0.02, hmin=0.02, hmax=0.02, max_steps=5, directions=(-1,))
    runs = [continuation(harmonic_balance_orbit(two_dof(), 1.1, harmonics=5, solver=solver, n_eigs=8),
                         ("Omega",), settings=settings) for solver in ("assembled", "factorised")]
    assembled, factorised = runs
    assert factorised.n_points == assembled.n_points == 6
    assert np.allclose(np.array(factorised.solutions), np.array(assembled.solutions), atol=1e-9)
    assert np.array_equal(factorised.column("n_unstable"), assembled.column("n_unstable"))
    assert np.all(factorised.column("hill.residual") < 1e-10)


@pytest.mark.slow
def test_shell_factorised_hill_exponents_are_the_assembled_ones():
    """Shell, H = 2, at 10 x the linear response at 146 (a nonlinear tangent): the 8 exponents
    nearest the shift from the blocked nested-dissection LU equal those of the assembled
    harmonic-major Hill matrices (COLAMD LU), each with a small residual."""
    from contcore_hb.factorisation import BalanceFactorisation
    from contcore_hb.hill import hill_exponents
    from contcore_hb.orbit import BalanceSpec, linear_coefficients
    from contcore_shell.shell_model import shell

    system = shell()
    balance = HarmonicBalance.of(system, 2)
    X = np.zeros((5, system.n))
    X[:3] = 10 * linear_coefficients(system, 146.0, system.eps)
    spec = BalanceSpec(balance=balance, n_eigs=8, solver="factorised")
    v = np.concatenate([X.ravel(), [146.0, system.eps]])
    factorised = BalanceFactorisation(spec, "hb.balance").exponents(v)
    d2, d1, d0 = balance.hill_matrices(X, 146.0)
    free = hill_exponents(d2, d1, d0, 146.0, 5, system.n, n_eigs=8, shift=spec.shift * 146.0, dense=False)
    assert factorised.exponents.size == free.exponents.size >= 4
    assert np.allclose(factorised.exponents, free.exponents, rtol=1e-9, atol=1e-9 * 146.0)
    assert np.max(factorised.residuals) < 1e-8  # measured 2.4e-9
