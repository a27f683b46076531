"""Autonomous SSM of the two-DOF 1:2 system: coefficients, symmetry, invariance, formulations, gauge."""

import numpy as np
import pytest

from contcore_ssm import LinearSpectrum, linear_spectrum, reduce
from contcore_ssm.autonomous_ssm import compute_autonomous_ssm


def _beta(rom, mode, exponents):
    return next(t.coefficient for t in rom.resonant_monomials if t.mode == mode and t.exponents == exponents)


def test_order_two_coefficients_in_the_stated_gauge(two_dof_roms):
    rom = two_dof_roms[3]
    assert _beta(rom, 0, (0, 1, 1, 0)) == pytest.approx(0.2236075j, abs=1e-7)
    assert _beta(rom, 1, (2, 0, 0, 0)) == pytest.approx(0.2795094j, abs=1e-7)


def test_order_two_coefficients_match_closed_form(two_dof_roms):
    rom = two_dof_roms[3]
    phi, theta = rom.spectrum.phi, rom.spectrum.theta
    gamma1 = -1.0 * np.conj(theta[0, 0]) * np.conj(phi[0, 0]) * phi[1, 1]
    gamma4 = -1.0 * np.conj(theta[1, 1]) * phi[0, 0] ** 2
    assert _beta(rom, 0, (0, 1, 1, 0)) == pytest.approx(gamma1, rel=1e-12)
    assert _beta(rom, 1, (2, 0, 0, 0)) == pytest.approx(gamma4, rel=1e-12)


def test_normal_form_gauge_cubic_coefficient(two_dof_roms):
    # spec §2.4: -0.140625 i in the normal-form gauge u_i^* B W_m = 0
    assert _beta(two_dof_roms[3], 0, (2, 1, 0, 0)) == pytest.approx(-0.140625j, abs=2e-6)


def test_normal_form_gauge_holds(two_dof, two_dof_roms):
    rom = two_dof_roms[5]
    from contcore_ssm.spectrum import first_order_matrices

    _, B = first_order_matrices(two_dof)
    U = np.stack([rom.spectrum.left_vector(j) for j in (0, 1)], axis=1)
    U = np.stack([U[:, 0], np.conj(U[:, 0]), U[:, 1], np.conj(U[:, 1])], axis=1)
    basis = rom.ssm.basis
    for col in np.flatnonzero(basis.orders >= 2):
        for a in np.flatnonzero(rom.ssm.R[:, col]):
            assert abs(np.vdot(U[:, a], B @ rom.ssm.W[:, col])) < 1e-12


def test_conjugate_symmetry_of_a_full_solve(two_dof):
    spec = linear_spectrum(two_dof)
    full = compute_autonomous_ssm(two_dof, spec, (0, 1), (1, 2), 5, use_symmetry=False)
    half = compute_autonomous_ssm(two_dof, spec, (0, 1), (1, 2), 5, use_symmetry=True)
    conj = full.basis.conjugate
    scale = np.abs(full.W).max()
    assert np.abs(full.W[:, conj] - np.conj(full.W)).max() < 1e-12 * scale
    swap = np.array([1, 0, 3, 2])
    assert np.abs(full.R[:, conj] - np.conj(full.R[swap])).max() < 1e-12 * np.abs(full.R).max()
    assert np.abs(full.W - half.W).max() < 1e-12 * scale


@pytest.mark.parametrize("order", [3, 5])
def test_invariance_residual_decays_like_rho_to_the_order(two_dof_roms, order):
    rom = two_dof_roms[order]
    ratio = rom.invariance_residual(0.08) / rom.invariance_residual(0.04)
    assert ratio == pytest.approx(2.0**order, rel=0.1)


def test_first_and_second_order_formulations_agree(two_dof):
    second = reduce(two_dof, master=(0, 1), order=5, resonance=(1, 2), formulation="second")
    first = reduce(two_dof, master=(0, 1), order=5, resonance=(1, 2), formulation="first")
    np.testing.assert_allclose(first.dynamics.beta, second.dynamics.beta, rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(first.ssm.W, second.ssm.W, rtol=1e-11, atol=1e-12)


def test_physical_response_independent_of_eigenvector_gauge(two_dof, two_dof_roms):
    spec = linear_spectrum(two_dof)
    c = np.array([0.3 * np.exp(0.7j), 2.5 * np.exp(-2.1j)])
    regauged = LinearSpectrum(spec.eigenvalues, spec.phi * c, spec.theta / np.conj(c), "dense")
    other = reduce(two_dof, master=(0, 1), order=5, resonance=(1, 2), spectrum=regauged)
    rom = two_dof_roms[5]
    assert abs(_beta(other, 0, (0, 1, 1, 0)) - _beta(rom, 0, (0, 1, 1, 0))) > 1e-2  # coefficients do change
    for Omega in (0.95, 1.06):
        a = rom.periodic_orbit(rom.initial_fixed_point(Omega), Omega)
        b = other.periodic_orbit(other.initial_fixed_point(Omega), Omega)
        for out in ("x1", "x2"):
            assert other.amplitude(out, b) == pytest.approx(rom.amplitude(out, a), rel=1e-10)


def test_velocity_dependent_nonlinearity_keeps_the_invariance_rate(two_dof):
    from contcore_model import MechanicalSystem, PolynomialTensor

    extra = (
        PolynomialTensor(n=2, rows=[1], cols=[[2, 3]], values=[0.2]),  # 0.2 v1 v2 in row 2
        PolynomialTensor(n=2, rows=[0], cols=[[0, 0, 2]], values=[0.3]),  # 0.3 x1^2 v1 in row 1
    )
    system = MechanicalSystem(M=two_dof.M, C=two_dof.C, K=two_dof.K, nonlinearity=two_dof.nonlinearity + extra,
                              forcing=two_dof.forcing, eps=two_dof.eps)
    for form in ("second", "first"):
        rom = reduce(system, master=(0, 1), order=4, resonance=(1, 2), formulation=form)
        ratio = rom.invariance_residual(0.06) / rom.invariance_residual(0.03)
        assert ratio == pytest.approx(2.0**4, rel=0.15)


def test_sparse_storage_with_shift_invert_gives_the_dense_reduced_model():
    import scipy.sparse as sp

    from contcore_model import HarmonicForcing, MechanicalSystem, PolynomialTensor

    n = 30
    rng = np.random.default_rng(11)
    K = 2.5 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    K[0, 0] = 0.6
    C = 0.004 * np.eye(n) + np.diag(0.003 * rng.random(n))  # not proportional
    i = np.arange(n - 1)
    quad = PolynomialTensor(n=n, rows=np.r_[i, i + 1], cols=np.r_[np.stack([i, i + 1], 1), np.stack([i, i], 1)],
                            values=np.r_[0.5 * np.ones(n - 1), -0.3 * np.ones(n - 1)])
    cubic = PolynomialTensor(n=n, rows=i, cols=np.stack([i, i, i + 1], 1), values=np.ones(n - 1))
    load = HarmonicForcing(amplitude_cos=np.r_[1.0, np.zeros(n - 1)])

    def build(mats):
        return MechanicalSystem(M=mats[0], C=mats[1], K=mats[2], nonlinearity=(quad, cubic), forcing=load, eps=0.01)

    dense = reduce(build([np.eye(n), C, K]), master=(0,), order=5)
    sparse = reduce(build([sp.csr_array(a) for a in (np.eye(n), C, K)]), master=(0,), order=5,
                    spectral_method="shift_invert")
    assert sparse.spectrum.method == "shift_invert"
    np.testing.assert_allclose(sparse.dynamics.beta, dense.dynamics.beta, rtol=1e-8)
    np.testing.assert_allclose(sparse.ssm.W, dense.ssm.W, rtol=1e-7, atol=1e-9 * np.abs(dense.ssm.W).max())
    np.testing.assert_allclose(sparse.forced_response_coefficient(0.75), dense.forced_response_coefficient(0.75),
                               rtol=1e-8)
