"""The paper's two coupled oscillators with 1:2 internal resonance, continued as a forced system.

``x1'' + c1 x1' + x1 + b1 x1 x2 = eps f1 cos(Omega t)``,
``x2'' + c2 x2' + 4 x2 + b2 x1^2 = eps f2 cos(Omega t)`` with c1 = 0.005, c2 = 0.01,
b1 = b2 = 1, f1 = 1, f2 = 0, eps = 0.01 (paper Sect. 3).  Coming down from Omega = 1.1 the
frequency response passes two folds of the right peak of the M-shaped curve and the two
Neimark-Sacker points (the paper's secondary Hopf points HB1, HB2) around Omega = 1.  Folds
and NS points are checked against shooting written here: fixed points of the period map
(DOP853 with the variational equations) with ``det(DP - I) = 0`` (fold), respectively
``Re prod_{i<j} (mu_i mu_j - 1) = 0`` with a complex pair ``mu`` of ``DP`` (NS).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore.atlas import continuation
from contcore.settings import Settings
from contcore_model.vector_field import VectorField
from contcore_po import forced_periodic_orbit

C1, C2, B1, B2, F1, F2 = 0.005, 0.01, 1.0, 1.0, 1.0, 0.0


def _rhs(t, x, p):
    omega, eps = p[0], p[1]
    force = eps * np.cos(omega * t)
    return np.array([
        x[2],
        x[3],
        -C1 * x[2] - x[0] - B1 * x[0] * x[1] + F1 * force,
        -C2 * x[3] - 4 * x[1] - B2 * x[0] ** 2 + F2 * force,
    ])


def _dfdx(t, x, p):
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([
        [zero, zero, one, zero],
        [zero, zero, zero, one],
        [-1 - B1 * x[1], -B1 * x[0], -C1 * one, zero],
        [-2 * B2 * x[0], -4 * one, zero, -C2 * one],
    ])


def _period_map(x0, omega):
    """``(P(x0), DP(x0))`` over one forcing period, DOP853 on state and variational equations."""
    p = np.array([omega, 0.01])

    def full(t, y):
        x, phi = y[:4], y[4:].reshape(4, 4)
        return np.concatenate([_rhs(t, x, p), (_dfdx(t, x, p) @ phi).ravel()])

    sol = solve_ivp(full, (0.0, 2 * np.pi / omega), np.concatenate([x0, np.eye(4).ravel()]),
                    method="DOP853", rtol=1e-12, atol=1e-14)
    return sol.y[:4, -1], sol.y[4:, -1].reshape(4, 4)


def _fold_test(dp):
    return np.linalg.det(dp - np.eye(4))


def _ns_test(dp):
    mu = np.linalg.eigvals(dp)
    i, j = np.triu_indices(4, k=1)
    return np.real(np.prod(mu[i] * mu[j] - 1.0))


def _shooting_point(x0, omega, test):
    """Newton on ``(P(x0) - x0, test(DP))`` over ``(x0, Omega)``, central-difference Jacobian."""
    def g(z):
        px, dp = _period_map(z[:4], z[4])
        return np.concatenate([px - z[:4], [test(dp)]])

    z = np.append(np.asarray(x0, float), omega)
    for _ in range(6):
        gz = g(z)
        jac = np.stack([(g(z + e) - g(z - e)) / 2e-7 for e in 1e-7 * np.eye(5)], axis=1)
        step = np.linalg.solve(jac, -gz)
        z = z + step
        if np.linalg.norm(step) < 1e-10:
            break
    return z, np.linalg.eigvals(_period_map(z[:4], z[4])[1])


@pytest.fixture(scope="module")
def frc():
    field = VectorField(dim=4, parameters=("Omega", "eps"), f=_rhs, dfdx=_dfdx, autonomous=False,
                        period_parameter="Omega", state_names=("x1", "x2", "v1", "v2"))
    omega, eps = 1.1, 0.01
    t = np.arange(64) * 2 * np.pi / omega / 64
    amplitude = eps / (1 - omega**2)  # linear response as the start guess
    samples = np.array([amplitude * np.cos(omega * t), 0 * t, -amplitude * omega * np.sin(omega * t), 0 * t])
    problem = forced_periodic_orbit(field, samples, [omega, eps], ntst=30, ncol=4)
    return continuation(problem, active=("Omega",), bounds={"Omega": (0.95, 1.1)},
                        settings=Settings(h0=0.01, hmax=1.0, directions=(-1,), max_steps=2000))


def test_two_folds_and_two_neimark_sacker_points(frc):
    assert frc.status == "ok"
    assert [sp.kind for sp in frc.special_points if sp.kind in ("SN", "NS")] == ["SN", "SN", "NS", "NS"]
    n = frc.columns["n_unstable"]
    ns = sorted(sp.index for sp in frc.special("NS"))
    assert np.all(n[ns[0] + 1 : ns[1] - 1] == 2)  # unstable between the two NS points


@pytest.mark.parametrize("kind, test", [("SN", _fold_test), ("NS", _ns_test)])
def test_points_match_shooting(frc, kind, test):
    for point in frc.special(kind):
        omega = point.params["Omega"]
        z, mu = _shooting_point(point.u[:4], omega, test)
        assert abs(z[4] - omega) < 1e-9  # 1e-11 .. 4e-11 measured
        assert np.linalg.norm(z[:4] - point.u[:4]) < 1e-8
        assert np.max(np.abs(np.sort_complex(mu) - np.sort_complex(point.columns["multipliers"]))) < 1e-6
        if kind == "NS":
            assert np.min(np.abs(np.abs(mu[np.abs(mu.imag) > 1e-6]) - 1.0)) < 1e-7
