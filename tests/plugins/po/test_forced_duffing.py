"""Frequency response of a forced Duffing oscillator against shooting with solve_ivp.

``x'' + c x' + x + k x^3 = F cos(Omega t)`` with c = 0.1, k = 1, F = 0.5 has a hardening
frequency response with two folds in Omega in (0.5, 2.5).  The shooting reference below is
independent of the collocation: a periodic orbit is a fixed point of the period map ``P``
integrated by scipy's DOP853, its multipliers are the eigenvalues of ``DP`` (variational
equations), and a fold solves ``P(x0) = x0, det(DP(x0) - I) = 0`` for ``(x0, Omega)``.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore.atlas import continuation
from contcore.settings import Settings
from contcore_model.vector_field import VectorField
from contcore_po import forced_periodic_orbit

C, K, F = 0.1, 1.0, 0.5


def _rhs(t, x, p):
    omega, c, k, f = p[0], p[1], p[2], p[3]
    return np.array([x[1], -c * x[1] - x[0] - k * x[0] ** 3 + f * np.cos(omega * t)])


def _dfdx(t, x, p):
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, one], [-1 - 3 * p[2] * x[0] ** 2, -p[1] * one]])


def _period_map(x0, omega):
    """``(P(x0), DP(x0))`` by DOP853 on the state and the variational equations."""
    p = np.array([omega, C, K, F])

    def full(t, y):
        x, phi = y[:2], y[2:].reshape(2, 2)
        return np.concatenate([_rhs(t, x, p), (_dfdx(t, x, p) @ phi).ravel()])

    y0 = np.concatenate([x0, np.eye(2).ravel()])
    sol = solve_ivp(full, (0.0, 2 * np.pi / omega), y0, method="DOP853", rtol=1e-12, atol=1e-13)
    return sol.y[:2, -1], sol.y[2:, -1].reshape(2, 2)


def _shooting_fold(x0, omega):
    """Newton on ``(P(x0) - x0, det(DP - I))`` over ``(x0, Omega)`` with difference Jacobian."""
    def g(z):
        px, dp = _period_map(z[:2], z[2])
        return np.concatenate([px - z[:2], [np.linalg.det(dp - np.eye(2))]])

    z = np.array([x0[0], x0[1], omega])
    for _ in range(12):
        gz = g(z)
        jac = np.empty((3, 3))
        for j in range(3):
            dz = np.zeros(3)
            dz[j] = 1e-7
            jac[:, j] = (g(z + dz) - g(z - dz)) / 2e-7
        step = np.linalg.solve(jac, -gz)
        z = z + step
        if np.linalg.norm(step) < 1e-11:
            break
    return z


@pytest.fixture(scope="module")
def duffing_branch():
    field = VectorField(dim=2, parameters=("Omega", "c", "k", "F"), f=_rhs, dfdx=_dfdx,
                        autonomous=False, period_parameter="Omega", state_names=("x", "v"))
    p = np.array([0.5, C, K, F])
    period = 2 * np.pi / p[0]
    transient = solve_ivp(lambda t, x: _rhs(t, x, p), (0, 60 * period), [0.0, 0.0], rtol=1e-10,
                          atol=1e-12, dense_output=True)
    samples = transient.sol(59 * period + np.arange(64) * period / 64)
    problem = forced_periodic_orbit(field, samples, p, ntst=30, ncol=4)
    return continuation(problem, active=("Omega",), bounds={"Omega": (0.5, 2.5)},
                        settings=Settings(h0=0.05, hmax=1.0, directions=(1,)))


def test_branch_spans_the_frequency_range(duffing_branch):
    br = duffing_branch
    assert br.status == "ok"
    assert br.columns["Omega"][0] == pytest.approx(0.5) and br.columns["Omega"][-1] == pytest.approx(2.5)


def test_orbits_are_periodic_under_direct_integration(duffing_branch):
    br = duffing_branch
    for i in np.linspace(0, br.n_points - 1, 6).astype(int):
        x0, omega = br.solutions[i][:2], br.columns["Omega"][i]
        px, _ = _period_map(x0, omega)
        assert np.linalg.norm(px - x0) < 1e-8 * max(1.0, np.linalg.norm(x0))


def test_multipliers_match_shooting(duffing_branch):
    br = duffing_branch
    for i in np.linspace(0, br.n_points - 1, 8).astype(int):
        _, dp = _period_map(br.solutions[i][:2], br.columns["Omega"][i])
        ref = np.sort_complex(np.linalg.eigvals(dp))
        got = np.sort_complex(br.columns["multipliers"][i])
        assert np.max(np.abs(got - ref)) < 1e-8


def test_two_folds_match_shooting(duffing_branch):
    folds = duffing_branch.special("SN")
    assert len(folds) == 2
    for fold in folds:
        omega = fold.params["Omega"]
        z = _shooting_fold(np.asarray(fold.u[:2]), omega)
        assert abs(z[2] - omega) < 1e-9  # 2e-12 measured
        assert np.linalg.norm(z[:2] - fold.u[:2]) < 1e-8
    assert [f.params["Omega"] > 2.0 for f in folds] == [True, False]  # upper fold first


def test_stability_changes_at_the_folds(duffing_branch):
    br = duffing_branch
    n = br.columns["n_unstable"]
    first, second = sorted(f.index for f in br.special("SN"))
    assert n[first - 1] == 0 and n[second - 1] == 1 and n[-1] == 0
    assert np.all(n[first + 1 : second - 1] == 1)
