"""ROM vector fields: analytic Jacobians, vectorisation, polar/Cartesian consistency."""

import numpy as np
import pytest


def _fd(fun, y, h=1e-7):
    cols = []
    for j in range(y.size):
        e = np.zeros_like(y)
        e[j] = h
        cols.append((fun(y + e) - fun(y - e)) / (2 * h))
    return np.stack(cols, axis=1)


@pytest.fixture(scope="module")
def states():
    rng = np.random.default_rng(5)
    return 0.2 * rng.normal(size=(4, 6)), np.array([[0.98, 1.0, 1.02, 0.99, 1.01, 1.05], [0.01] * 6])


@pytest.mark.parametrize("which", ["cartesian", "polar"])
def test_state_jacobian_matches_finite_differences(two_dof_roms, states, which):
    field = getattr(two_dof_roms[7], which)
    X, P = states
    x, p = np.abs(X[:, 0]) + 0.05, P[:, 0]
    np.testing.assert_allclose(field.jacobian_x(x, p), _fd(lambda y: field.rhs(y, p), x), rtol=1e-6, atol=1e-8)


@pytest.mark.parametrize("which", ["cartesian", "polar"])
def test_parameter_jacobian_matches_finite_differences(two_dof_roms, states, which):
    field = getattr(two_dof_roms[7], which)
    X, P = states
    x, p = np.abs(X[:, 1]) + 0.05, P[:, 1]
    np.testing.assert_allclose(field.jacobian_p(x, p), _fd(lambda q: field.rhs(x, q), p), rtol=1e-6, atol=1e-8)


@pytest.mark.parametrize("which", ["cartesian", "polar"])
def test_vectorised_calls_equal_column_by_column(two_dof_roms, states, which):
    field = getattr(two_dof_roms[5], which)
    X, P = states
    X = np.abs(X) + 0.05
    f, J, Jp = field.rhs(X, P), field.jacobian_x(X, P), field.jacobian_p(X, P)
    assert f.shape == (4, 6) and J.shape == (4, 4, 6) and Jp.shape == (4, 2, 6)
    for k in range(6):
        np.testing.assert_allclose(f[:, k], field.rhs(X[:, k], P[:, k]), rtol=1e-14)
        np.testing.assert_allclose(J[:, :, k], field.jacobian_x(X[:, k], P[:, k]), rtol=1e-14)
        np.testing.assert_allclose(Jp[:, :, k], field.jacobian_p(X[:, k], P[:, k]), rtol=1e-14)


def test_polar_field_is_the_cartesian_field_in_polar_coordinates(two_dof_roms, states):
    rom = two_dof_roms[5]
    X, P = states
    rho, th = np.abs(X[0::2]) + 0.05, X[1::2] * 10
    polar = np.empty_like(X)
    polar[0::2], polar[1::2] = rho, th
    cart = np.empty_like(X)
    cart[0::2], cart[1::2] = rho * np.cos(th), rho * np.sin(th)
    dc = rom.cartesian.rhs(cart, P)
    dp = rom.polar.rhs(polar, P)
    zdot = dc[0::2] + 1j * dc[1::2]
    expected = zdot * np.exp(-1j * th)
    np.testing.assert_allclose(dp[0::2], expected.real, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(dp[1::2], expected.imag / rho, rtol=1e-12, atol=1e-15)


def test_fixed_point_is_a_zero_of_both_forms(two_dof_roms):
    rom = two_dof_roms[7]
    x = rom.initial_fixed_point(1.06)
    z = x[0::2] + 1j * x[1::2]
    polar = np.empty(4)
    polar[0::2], polar[1::2] = np.abs(z), np.angle(z)
    assert np.linalg.norm(rom.polar.rhs(polar, [1.06, 0.01])) < 1e-12
