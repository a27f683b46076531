"""Membrane template with drilling rotations (spec shell_fe.md, Sects. 5, 11, 12)."""

import numpy as np
import pytest

from contcore_shell.facet_geometry import FacetGeometry
from contcore_shell.membrane import basic_strain_matrix, higher_order_stiffness, membrane_stiffness


def _linear_field_dofs(geometry, grad_u, grad_v):
    """Membrane DOFs of u = grad_u . x, v = grad_v . x with theta_z = (v_x - u_y) / 2."""
    q = np.zeros((geometry.n_elements, 9))
    xy = geometry.xy
    q[:, 0::3] = xy @ grad_u
    q[:, 1::3] = xy @ grad_v
    q[:, 2::3] = 0.5 * (grad_v[0] - grad_u[1])
    return q


def _random_geometry(seed):
    rng = np.random.default_rng(seed)
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [0.3, 0.9]]) + 0.2 * rng.standard_normal((3, 2))
    return FacetGeometry.from_local_coordinates(xy[None])


def test_reference_eigenvalues(reference_triangle, section):
    k = membrane_stiffness(reference_triangle, section.membrane_matrix)[0] / section.membrane_modulus
    expected = [1.267246e-3, 2.258068e-3, 2.423154e-2, 0.5056887, 0.6448412, 1.376110]
    lam = np.linalg.eigvalsh(k)
    assert np.allclose(lam[:3], 0.0, atol=1e-14)
    assert np.allclose(lam[3:], expected, rtol=2e-6)


def test_reference_basic_part_eigenvalues(reference_triangle, section):
    b = basic_strain_matrix(reference_triangle)[0]
    k = 0.4 * b.T @ section.membrane_matrix @ b / section.membrane_modulus
    assert np.allclose(np.linalg.eigvalsh(k)[6:], [0.5056381, 0.6420833, 1.376084], rtol=2e-6)


def test_reference_diagonal(reference_triangle, section):
    k = membrane_stiffness(reference_triangle, section.membrane_matrix)[0] / section.membrane_modulus
    expected = [0.5385, 0.5385, 0.02088, 0.40866, 0.1635, 0.01903, 0.21641, 0.625, 0.0239]
    assert np.allclose(np.diag(k), expected, rtol=3e-4)


@pytest.mark.parametrize("seed", range(3))
def test_patch_test_reproduces_constant_strain_exactly(seed, section):
    geo = _random_geometry(seed)
    grad_u, grad_v = np.array([1.3e-3, -0.4e-3]), np.array([0.7e-3, 2.1e-3])
    q = _linear_field_dofs(geo, grad_u, grad_v)
    strain = np.array([grad_u[0], grad_v[1], grad_u[1] + grad_v[0]])
    assert np.allclose(basic_strain_matrix(geo)[0] @ q[0], strain, rtol=1e-12, atol=0)
    k = membrane_stiffness(geo, section.membrane_matrix)[0]
    exact = 0.5 * geo.area[0] * strain @ section.membrane_matrix @ strain
    assert 0.5 * q[0] @ k @ q[0] == pytest.approx(exact, rel=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_higher_order_part_does_no_work_in_constant_strain(seed, section):
    geo = _random_geometry(seed)
    q = _linear_field_dofs(geo, np.array([1.0, 0.3]), np.array([-0.2, 0.8]))[0]
    k_h = higher_order_stiffness(geo, section.membrane_matrix)[0]
    assert np.linalg.norm(k_h @ q) <= 1e-13 * np.linalg.norm(k_h) * np.linalg.norm(q)


def test_shifting_local_coordinates_leaves_stiffness_unchanged(section):
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [0.2, 0.8]])
    k0 = membrane_stiffness(FacetGeometry(rotation=np.eye(3)[None], xy=xy[None]), section.membrane_matrix)
    k1 = membrane_stiffness(FacetGeometry(rotation=np.eye(3)[None], xy=(xy + [3.0, -7.0])[None]), section.membrane_matrix)
    assert np.allclose(k0, k1, rtol=0, atol=1e-10 * np.abs(k0).max())
