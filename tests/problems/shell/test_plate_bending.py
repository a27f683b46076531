"""Allman's cubic plate-bending triangle in hybrid form (spec shell_fe.md, Sects. 6, 11, 12)."""

import numpy as np
import pytest

from contcore_shell.facet_geometry import FacetGeometry
from contcore_shell.plate_bending import bending_stiffness


def _random_geometry(seed):
    rng = np.random.default_rng(seed)
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [0.3, 0.9]]) + 0.2 * rng.standard_normal((3, 2))
    return FacetGeometry.from_local_coordinates(xy[None])


def test_reference_eigenvalues(reference_triangle, section):
    k = bending_stiffness(reference_triangle, section.bending_matrix)[0] / section.bending_rigidity
    lam = np.linalg.eigvalsh(k)
    expected = [0.400451, 0.434259, 0.632929, 1.326968, 13.30984, 53.19164]
    assert np.allclose(lam[:3], 0.0, atol=1e-12)
    assert np.allclose(lam[3:], expected, rtol=2e-6)


def test_reference_first_row(reference_triangle, section):
    k = bending_stiffness(reference_triangle, section.bending_matrix)[0] / section.bending_rigidity
    expected = [29.4, 6.14706, -7.29176, -9.15, 2.15, -4.945, -20.25, 7.90294, -0.96324]
    assert np.allclose(k[0], expected, rtol=1e-5)


@pytest.mark.parametrize("seed", range(3))
def test_patch_test_reproduces_constant_curvature_energy(seed, section):
    geo = _random_geometry(seed)
    a, b, c, d, e, f = 0.3, -0.7, 1.1, 0.2, -0.5, 0.9  # w = a x^2 + b xy + c y^2 + d x + e y + f
    x, y = geo.xy[0, :, 0], geo.xy[0, :, 1]
    w = a * x**2 + b * x * y + c * y**2 + d * x + e * y + f
    w_x, w_y = 2 * a * x + b * y + d, b * x + 2 * c * y + e
    q = np.column_stack([w, w_y, -w_x]).ravel()  # theta_x = w_y, theta_y = -w_x
    kappa = np.array([2 * a, 2 * c, 2 * b])
    exact = 0.5 * geo.area[0] * kappa @ section.bending_matrix @ kappa
    k = bending_stiffness(geo, section.bending_matrix)[0]
    assert 0.5 * q @ k @ q == pytest.approx(exact, rel=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_rigid_plate_motions_are_zero_energy(seed, section):
    geo = _random_geometry(seed)
    x, y = geo.xy[0, :, 0], geo.xy[0, :, 1]
    k = bending_stiffness(geo, section.bending_matrix)[0]
    for w, w_x, w_y in ((np.ones(3), 0 * x, 0 * x), (x, np.ones(3), 0 * x), (y, 0 * x, np.ones(3))):
        q = np.column_stack([w, w_y, -w_x]).ravel()
        assert np.linalg.norm(k @ q) <= 1e-12 * np.linalg.norm(k)


def test_shifting_local_coordinates_leaves_stiffness_unchanged(section):
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [0.2, 0.8]])
    k0 = bending_stiffness(FacetGeometry(rotation=np.eye(3)[None], xy=xy[None]), section.bending_matrix)
    k1 = bending_stiffness(FacetGeometry(rotation=np.eye(3)[None], xy=(xy + [3.0, -7.0])[None]), section.bending_matrix)
    assert np.allclose(k0, k1, rtol=0, atol=1e-9 * np.abs(k0).max())
