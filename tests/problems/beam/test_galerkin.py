"""Closed-form Galerkin integrals of paper eq. (matrix) against Gauss-Legendre quadrature."""

import numpy as np
import pytest

from contcore_beam import galerkin

N = 7
NODES = 80  # exact for the trigonometric integrands of up to 2 N half-waves to machine precision


def _quadrature():
    x, w = np.polynomial.legendre.leggauss(NODES)
    return 0.5 * (x + 1), 0.5 * w


def _shape_derivatives(xi):
    """Phi_j and its derivatives of order 1..4 written out independently, shape (5, N, len(xi))."""
    k = np.pi * np.arange(1, N + 1)[:, None]
    s, c = np.sin(k * xi), np.cos(k * xi)
    r2 = np.sqrt(2.0)
    return np.stack([r2 * s, r2 * k * c, -r2 * k**2 * s, -r2 * k**3 * c, r2 * k**4 * s])


def test_mode_shapes_are_orthonormal():
    xi, w = _quadrature()
    phi = galerkin.mode_shapes(N, xi)
    np.testing.assert_allclose((phi * w) @ phi.T, np.eye(N), atol=1e-13)


def test_mode_shapes_satisfy_the_pinned_boundary_conditions():
    ends = np.array([0.0, 1.0])
    phi, _, phi2, _, _ = _shape_derivatives(ends)
    np.testing.assert_allclose(galerkin.mode_shapes(N, ends), 0.0, atol=1e-13)
    np.testing.assert_allclose(phi2, 0.0, atol=1e-10)
    np.testing.assert_allclose(galerkin.mode_shapes(N, ends), phi, atol=1e-15)


def test_bending_stiffness_is_the_integral_of_phi_times_its_fourth_derivative():
    xi, w = _quadrature()
    d = _shape_derivatives(xi)
    k = (d[0] * w) @ d[4].T
    np.testing.assert_allclose(k, np.diag(galerkin.bending_stiffness(N)), rtol=1e-13, atol=1e-9)


def test_b_is_the_integral_of_phi_times_its_second_derivative():
    xi, w = _quadrature()
    d = _shape_derivatives(xi)
    b = (d[0] * w) @ d[2].T
    np.testing.assert_allclose(b, np.diag(galerkin.second_derivative_diagonal(N)), rtol=1e-13, atol=1e-11)


@pytest.mark.parametrize("a0", [14.2365, -3.0])
def test_curvature_load_is_the_integral_of_phi_times_phi0_second_derivative(a0):
    xi, w = _quadrature()
    phi0_xx = -8.0 * a0 * np.ones_like(xi)
    d = (_shape_derivatives(xi)[0] * w) @ phi0_xx
    np.testing.assert_allclose(galerkin.curvature_load(N, a0), d, rtol=1e-13, atol=1e-11)


def test_curvature_load_matches_the_spec_values():
    expected = [-102.5388, 0.0, -34.1796, 0.0, -20.5078]
    np.testing.assert_allclose(galerkin.curvature_load(5, 14.2365), expected, atol=5e-5)


def test_stiffness_adds_the_rank_one_curvature_term():
    d = galerkin.curvature_load(N, 2.0)
    expected = np.diag((np.pi * np.arange(1, N + 1)) ** 4) + 3.0 * np.outer(d, d)
    np.testing.assert_allclose(galerkin.linear_stiffness(N, 3.0, 2.0), expected, rtol=1e-15)


def test_point_load_is_the_mode_shape_at_the_load():
    quarter = np.sin(np.pi / 4)
    expected = 5.0 * np.sqrt(2.0) * np.array([quarter, 1.0, quarter, 0.0, -quarter])
    np.testing.assert_allclose(galerkin.point_load(5, 5.0, 0.25), expected, atol=1e-14)
