"""Dominant Floquet multipliers by ARPACK and by block Krylov-Schur, with residual bounds
(``contcore_dynamics.floquet_arnoldi``).

Independent reference: every eigenvalue of the dense monodromy of the same discrete map,
assembled column by column by :func:`contcore_dynamics.structural_integration.integrate_with_sensitivities`
(another marcher, its own Newton iteration and derivative code) and diagonalised by LAPACK.
"""

import numpy as np
import scipy.linalg
import pytest

from contcore.errors import ProblemSpecError
from contcore_dynamics.floquet_arnoldi import (EnergyCoordinates, FloquetSpectrum, block_dominant_multipliers,
                                              dominant_multipliers)
from contcore_dynamics.implicit_schemes import newmark
from contcore_dynamics.krylov_shooting import LinearModes, shoot_krylov
from contcore_dynamics.period_map import StepMarcher
from contcore_dynamics.period_tangent import tangent_march
from contcore_dynamics.structural_integration import NewtonSettings, integrate_with_sensitivities
from contcore_beam import beam
from contcore_shell.shell_model import shell

N, OMEGA = 20, 146.0


def _energy_eigenvalues(system, coordinates, z, Omega, steps):
    n = system.n
    flow = integrate_with_sensitivities(system, z[:n], z[n:], Omega=Omega, steps_per_period=steps, scheme=newmark(),
                                        newton=NewtonSettings(tol=1e-12))
    eigenvalues = np.linalg.eigvals(coordinates.to_energy(flow.jacobian @ coordinates.from_energy(np.eye(2 * n))))
    return eigenvalues[np.argsort(-np.abs(eigenvalues))]


def test_beam_multipliers_on_one_circle_are_within_their_bounds():
    """The beam's modal damping is mass-proportional: all ten multipliers share one modulus
    in the linear limit (0.9984 at 39.3, within 6e-5 of each other on the orbit)."""
    system = beam()
    steps, Omega = 50, 39.3
    coordinates = EnergyCoordinates.of(LinearModes.of(system))
    z = shoot_krylov(system, np.zeros(2 * system.n), Omega, steps_per_period=steps, tol=1e-11,
                     max_newton=20).initial_state
    tangent = tangent_march(StepMarcher(system, Omega, system.eps, steps, newmark(), tol=1e-13), z)
    spectrum = dominant_multipliers(tangent.apply, coordinates, k=8, ncv=10, tol=1e-12)
    eigenvalues = _energy_eigenvalues(system, coordinates, z, Omega, steps)
    distance = np.array([np.min(np.abs(eigenvalues - mu)) for mu in spectrum.multipliers])
    # measured: distances 3e-16 - 4e-15, bounds 3e-15 - 4e-15
    assert spectrum.converged and np.all(distance <= spectrum.bounds + spectrum.noise)
    assert np.allclose(np.abs(spectrum.multipliers), np.abs(eigenvalues[:8]), rtol=0, atol=1e-12)


@pytest.fixture(scope="module")
def panel():
    """A 72-DOF shell panel's orbit near its first mode, its exact tangent and dense monodromy."""
    system = shell(n_width=2, n_length=4)
    n = system.n
    coordinates = EnergyCoordinates.of(LinearModes.of(system))
    z = shoot_krylov(system, np.zeros(2 * n), OMEGA, steps_per_period=N, tol=1e-11).initial_state
    tangent = tangent_march(StepMarcher(system, OMEGA, system.eps, N, newmark(), tol=1e-12), z)
    spectrum = dominant_multipliers(tangent.apply, coordinates, k=12, ncv=60, tol=1e-12)
    return tangent, coordinates, _energy_eigenvalues(system, coordinates, z, OMEGA, N), spectrum


def _nearest(eigenvalues, mu):
    return np.array([np.min(np.abs(eigenvalues - m)) for m in mu])


def _assert_within_bounds_of_the_dense_monodromy(tangent, coordinates, spectrum):
    dense = coordinates.to_energy(tangent.dense() @ coordinates.from_energy(np.eye(2 * tangent.n)))
    assert spectrum.converged and spectrum.multipliers.size == 12
    # a bound is a backward error: the multiplier is within kappa_i times it of the dense
    # eigenvalue (Bauer-Fike, first order), kappa_i = 1 / |y_i^H x_i| for unit left and right
    # eigenvectors.  The dense reference is itself 2n products, each column off by about the
    # products' round-off `noise`, so its own error is ||E||_2 <= ||E||_F ~ sqrt(2n) noise
    # (measured: distances 1e-13 - 2.8e-12, bounds 1.8e-12 - 2.6e-12, noise 7.5e-13 - 9e-13,
    # kappa 1.00 - 1.0005; with the reference's error counted once, as a single product's, it
    # failed one run in six)
    eigenvalues, left, right = scipy.linalg.eig(dense, left=True, right=True)
    nearest = np.array([np.argmin(np.abs(eigenvalues - m)) for m in spectrum.multipliers])
    kappa = 1.0 / np.abs(np.sum(left[:, nearest].conj() * right[:, nearest], axis=0))
    distance = np.abs(eigenvalues[nearest] - spectrum.multipliers)
    reference_error = np.sqrt(dense.shape[0]) * spectrum.noise
    assert np.all(distance <= kappa * (spectrum.bounds + reference_error)), (distance, kappa, spectrum.bounds)


def test_every_multiplier_is_within_its_bound_of_the_dense_monodromy(panel):
    """The dense monodromy: every column propagated with the stored factorisations."""
    tangent, coordinates, _, spectrum = panel
    _assert_within_bounds_of_the_dense_monodromy(tangent, coordinates, spectrum)
    assert np.max(spectrum.bounds) < 1e-9


@pytest.fixture(scope="module")
def block_spectrum(panel):
    tangent, coordinates, _, _ = panel
    return block_dominant_multipliers(tangent.apply, coordinates, k=12, block=4, max_dim=120, tol=1e-12)


def test_every_block_multiplier_is_within_its_bound_of_the_dense_monodromy(panel, block_spectrum):
    """The block method restarts (a 120-vector basis on a 144-dimensional space; the panel's
    20-step multipliers spread round a ring, the hardest case: 1280 products against ARPACK's
    596) and meets the same statement."""
    tangent, coordinates, _, _ = panel
    _assert_within_bounds_of_the_dense_monodromy(tangent, coordinates, block_spectrum)
    assert np.max(block_spectrum.bounds) < 1e-9 and block_spectrum.n_products > 120


def test_the_block_multipliers_are_the_dominant_ones(panel, block_spectrum):
    _, _, eigenvalues, _ = panel
    assert np.allclose(np.abs(block_spectrum.multipliers), np.abs(eigenvalues[:12]), rtol=0, atol=1e-9)


def test_separation_stops_the_block_method_once_every_bound_separates_its_multiplier(panel, block_spectrum):
    tangent, coordinates, eigenvalues, _ = panel
    loose = block_dominant_multipliers(tangent.apply, coordinates, k=12, block=4, max_dim=120, tol=1e-12,
                                       separation=0.1, start=block_spectrum.start_block())
    assert loose.converged and loose.separated
    assert loose.n_products < block_spectrum.n_products
    # the bounds are still backward errors: each multiplier within its bound of the dense one
    # (the operator is normal to 1e-3 here: kappa_i <= 1.001)
    assert np.all(_nearest(eigenvalues, loose.multipliers) <= 1.001 * loose.bounds + 1e-10)


def test_the_multipliers_are_those_of_the_independent_sensitivities(panel):
    _, _, eigenvalues, spectrum = panel
    # integrate_with_sensitivities marches with its own Newton iteration and COLAMD LUs:
    # measured 5e-12 - 5.8e-11 apart
    assert np.all(_nearest(eigenvalues, spectrum.multipliers) <= 1e-10)


def test_the_computed_multipliers_are_the_dominant_ones(panel):
    _, _, eigenvalues, spectrum = panel
    assert np.allclose(np.abs(spectrum.multipliers), np.abs(eigenvalues[:12]), rtol=0, atol=1e-9)


def test_energy_coordinates_make_the_monodromy_nearly_normal(panel):
    tangent, coordinates, _, _ = panel
    n = tangent.n
    physical = tangent.dense()
    energy = coordinates.to_energy(physical @ coordinates.from_energy(np.eye(2 * n)))
    # Bauer-Fike's kappa(X): measured 1.09 here against 4.5e5 in (x, x')
    assert np.linalg.cond(np.linalg.eig(energy)[1]) < 1.5
    assert np.linalg.cond(np.linalg.eig(physical)[1]) > 1e4


def test_separation_and_instability_count_use_the_bounds():
    spectrum = FloquetSpectrum(multipliers=[1.1, 1.0 + 1e-9, 0.5], bounds=[1e-8, 1e-8, 1e-8], converged=True,
                               n_products=0)
    assert spectrum.n_unstable == 1 and not spectrum.separated
    clear = FloquetSpectrum(multipliers=[1.1, 0.9], bounds=[1e-8, 1e-8], converged=True, n_products=0)
    assert clear.separated and clear.n_unstable == 1
    assert not FloquetSpectrum(multipliers=[1.1, 0.9], bounds=[1e-8, 1e-8], converged=False, n_products=0).separated


def test_bad_requests_are_named(panel):
    tangent, coordinates, _, _ = panel
    with pytest.raises(ProblemSpecError, match="`k`"):
        dominant_multipliers(tangent.apply, coordinates, k=0)
    with pytest.raises(ProblemSpecError, match="`separation`"):
        block_dominant_multipliers(tangent.apply, coordinates, k=4, separation=1.0)
    with pytest.raises(ProblemSpecError, match="`max_dim`"):
        block_dominant_multipliers(tangent.apply, coordinates, k=12, block=8, max_dim=20)


@pytest.mark.parametrize("method", ["arpack", "block"])
def test_a_complex_pair_cut_by_k_is_kept_whole(panel, method):
    # k = 11 on the panel's ring of pairs cuts the sixth pair: its conjugate is added, so that
    # the cycle tests (NS, a product over pairs) are those of a set closed under conjugation.
    # With the pair split, the shell's shooting run reported an NS at 145.79 on its saddle
    # branch (issue 19)
    from contcore_model.cycle_stability import bifurcation_tests

    tangent, coordinates, eigenvalues, twelve = panel
    if method == "arpack":
        spectrum = dominant_multipliers(tangent.apply, coordinates, k=11, ncv=60, tol=1e-12,
                                        v0=twelve.start_vector())
    else:  # three blocks of 48 span the panel's 144 dimensions (1280 products in blocks of 4)
        spectrum = block_dominant_multipliers(tangent.apply, coordinates, k=11, block=48, max_dim=144, tol=1e-12)
    mu = spectrum.multipliers
    assert abs(eigenvalues[10].imag) > 1e-3 and mu.size == 12
    assert np.all(_nearest(mu, np.conj(mu)) <= 1e-14)
    assert np.all(_nearest(eigenvalues, mu) <= 1e-10)
    tests, dense = bifurcation_tests(mu), bifurcation_tests(eigenvalues[:12])
    assert all(np.isclose(tests[e], dense[e], rtol=1e-6, atol=0) for e in ("PD", "SN", "NS"))
