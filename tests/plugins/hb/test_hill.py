"""Hill exponents against the quadratic pencil (linear systems) and collocation's monodromy."""

import attrs
import numpy as np
import pytest
import scipy.linalg as sla

from contcore.atlas import continuation
from contcore.settings import Settings
from contcore_hb.balance import HarmonicBalance
from contcore_hb.hill import hill_exponents
from contcore_hb.orbit import harmonic_balance_orbit
from contcore_oscillators.two_dof import two_dof
from contcore_po import forced_periodic_orbit
from tests.plugins.hb.systems import velocity_coupled


def _pencil_multipliers(system, omega):
    M, C, K = system.M, system.C, system.K
    n = M.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -C]])
    b = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]])
    return np.exp(2 * np.pi * sla.eigvals(a, b) / omega)


def _match(found, exact):
    return max(np.min(np.abs(exact - mu)) for mu in found)


@pytest.mark.parametrize("dense", [True, False])
def test_linear_system_exponents_are_the_pencil_eigenvalues(dense):
    system = attrs.evolve(velocity_coupled(), nonlinearity=())
    omega = 0.8
    balance = HarmonicBalance.of(system, 4)
    X = np.zeros((9, 2))
    hill = hill_exponents(*balance.hill_matrices(X, omega), omega, 9, 2, n_eigs=10, dense=dense)
    exact = _pencil_multipliers(system, omega)
    assert hill.multipliers.size == 4 and hill.complete is dense
    assert _match(hill.multipliers, exact) < 1e-10
    assert _match(exact, hill.multipliers) < 1e-10  # all four found, one per family


@pytest.fixture(scope="module")
def orbit():
    """The two-dof orbits from Omega = 1.1 down to 1.0 (past both folds and NS1: unstable), H = 8."""
    system = two_dof()
    problem = harmonic_balance_orbit(system, 1.1, harmonics=8)
    branch = continuation(problem, ("Omega",), bounds={"Omega": (1.0, 1.1)},
                          settings=Settings(h0=1e-2, hmax=0.05, max_steps=400, directions=(-1,)))
    return system, problem, branch


def test_hill_multipliers_match_the_collocation_monodromy(orbit):
    system, problem, branch = orbit
    end = int(np.argmin(branch.column("Omega")))
    u, omega = branch.solutions[end], float(branch.column("Omega")[end])
    assert omega == pytest.approx(1.0, abs=1e-9)
    X = u[:-2].reshape(17, 2)
    samples = HarmonicBalance.of(system, 8).basis
    fine = type(samples)(harmonics=8, samples=200)
    x = fine.to_samples(X)
    v = omega * fine.to_samples(fine.differentiate(X))
    coll = forced_periodic_orbit(system.first_order_field(), np.vstack([x.T, v.T]), [omega, system.eps], ntst=60)
    reference = continuation(coll, ("Omega",), settings=Settings(h0=1e-9, hmin=1e-10, max_steps=1, directions=(1,)))
    start = int(np.argmin(np.abs(reference.column("Omega") - omega)))
    mu_coll = reference.column("multipliers")[start]
    mu_hb = branch.column("multipliers")[end]
    assert _match(mu_hb, mu_coll) < 1e-8 and _match(mu_coll, mu_hb) < 1e-8
    assert branch.column("n_unstable")[end] == 2 == reference.column("n_unstable")[start]


def test_shift_invert_finds_the_dense_multipliers(orbit):
    system, problem, branch = orbit
    end = int(np.argmin(branch.column("Omega")))
    u, omega = branch.solutions[end], float(branch.column("Omega")[end])
    balance = HarmonicBalance.of(system, 8)
    X = u[:-2].reshape(17, 2)
    dense = hill_exponents(*balance.hill_matrices(X, omega), omega, 17, 2, dense=True)
    sparse = hill_exponents(*balance.hill_matrices(X, omega), omega, 17, 2, n_eigs=12, dense=False)
    assert _match(sparse.multipliers, dense.multipliers) < 1e-9
    assert np.max(sparse.residuals) < 1e-12 and np.max(dense.residuals) < 1e-12
