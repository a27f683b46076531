"""Linear spectral analysis: eigenvalues, gauge, left vectors, the three algorithms."""

import numpy as np
import pytest
import scipy.sparse as sp

from contcore.errors import ProblemSpecError
from contcore_model import HarmonicForcing, MechanicalSystem
from contcore_ssm import linear_spectrum


def _chain(n, sparse, rayleigh=True, seed=0):
    rng = np.random.default_rng(seed)
    k = 1.0 + rng.random(n + 1)
    K = np.diag(k[:-1] + k[1:]) - np.diag(k[1:-1], 1) - np.diag(k[1:-1], -1)
    M = np.diag(1.0 + rng.random(n))
    C = 0.01 * M + 0.002 * K if rayleigh else 0.01 * M + np.diag(0.01 * rng.random(n))
    mats = [sp.csr_array(a) for a in (M, C, K)] if sparse else [M, C, K]
    return MechanicalSystem(M=mats[0], C=mats[1], K=mats[2], forcing=HarmonicForcing(amplitude_cos=np.ones(n)))


def test_two_dof_eigenvalues_match_closed_form(two_dof):
    spec = linear_spectrum(two_dof)
    c, k = np.array([0.005, 0.01]), np.array([1.0, 4.0])
    exact = -c / 2 + 1j * np.sqrt(k - c**2 / 4)
    np.testing.assert_allclose(spec.eigenvalues, exact, rtol=1e-14)


def test_gauge_unit_norm_largest_entry_real_positive(two_dof):
    spec = linear_spectrum(two_dof)
    for j in range(spec.n_modes):
        assert np.linalg.norm(spec.right_vector(j)) == pytest.approx(1.0, rel=1e-14)
        top = spec.phi[np.argmax(np.abs(spec.phi[:, j])), j]
        assert abs(top.imag) < 1e-15 and top.real > 0


def test_left_vectors_normalised_against_B():
    system = _chain(6, sparse=False, rayleigh=False)
    spec = linear_spectrum(system)
    from contcore_ssm.spectrum import first_order_matrices

    A, B = first_order_matrices(system)
    U = np.stack([spec.left_vector(j) for j in range(spec.n_modes)], axis=1)
    V = np.stack([spec.right_vector(j) for j in range(spec.n_modes)], axis=1)
    np.testing.assert_allclose(U.conj().T @ B @ V, np.eye(spec.n_modes), atol=1e-12)
    residual = U.conj().T @ A - spec.eigenvalues[:, None] * (U.conj().T @ B)
    assert np.max(np.abs(residual)) < 1e-12


def test_proportional_shortcut_equals_dense_qz():
    system = _chain(12, sparse=False)
    dense = linear_spectrum(system, n_modes=4, method="dense")
    modal = linear_spectrum(system, n_modes=4, method="proportional")
    np.testing.assert_allclose(modal.eigenvalues, dense.eigenvalues, rtol=1e-12)
    np.testing.assert_allclose(modal.phi, dense.phi, atol=1e-10)
    np.testing.assert_allclose(modal.theta, dense.theta, atol=1e-10)


def test_sparse_shift_invert_equals_dense_qz():
    dense = linear_spectrum(_chain(30, sparse=False, rayleigh=False), n_modes=3, method="dense")
    sparse = linear_spectrum(_chain(30, sparse=True, rayleigh=False), n_modes=3, method="shift_invert")
    np.testing.assert_allclose(sparse.eigenvalues, dense.eigenvalues, rtol=1e-10)
    np.testing.assert_allclose(sparse.phi, dense.phi, atol=1e-8)
    np.testing.assert_allclose(sparse.theta, dense.theta, atol=1e-8)


@pytest.mark.parametrize("rayleigh", [True, False])
def test_sparse_spectra_are_the_same_bit_for_bit_on_every_call(rayleigh):
    # undamped modes (Rayleigh damping) or the first-order pencil: ARPACK's own random start
    # made both differ at round-off from call to call
    system = _chain(40, sparse=True, rayleigh=rayleigh)
    first, second = (linear_spectrum(system, n_modes=3, method="proportional" if rayleigh else "shift_invert")
                     for _ in range(2))
    assert np.array_equal(first.eigenvalues, second.eigenvalues) and np.array_equal(first.phi, second.phi)


def test_proportional_rejects_non_proportional_damping():
    with pytest.raises(ProblemSpecError, match="proportional"):
        linear_spectrum(_chain(12, sparse=True, rayleigh=False), n_modes=3, method="proportional")


def test_unknown_method_is_named():
    with pytest.raises(ProblemSpecError, match="qz"):
        linear_spectrum(_chain(4, sparse=False), method="qz")
