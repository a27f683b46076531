r"""Forced periodic response of the full two-dof system, far from resonance, without continuation.

Reference 1 (numerical): shooting, i.e. Newton on ``y(T) - y(0) = 0`` with ``T = 2 pi / Omega``,
the flow and its monodromy matrix from ``solve_ivp`` (DOP853) on the state and variational
equations of the system built by :func:`two_dof`.

Reference 2 (closed form): the regular perturbation (harmonic-balance) series in ``eps``.
With ``x1 = Re(A1 e^{i Omega t})``, ``x2 = X20 + Re(X22 e^{2 i Omega t})``:

* order eps: ``A1 = eps f1 / (1 - Omega^2 + i c1 Omega)``;
* order eps^2: ``X20 = -b2 |A1|^2 / 8``, ``X22 = -b2 A1^2 / (2 (4 - 4 Omega^2 + 2 i c2 Omega))``;
* order eps^3: ``A1 += -b1 (A1 X20 + conj(A1) X22 / 2) / (1 - Omega^2 + i c1 Omega)``.

The two agree to the next order of the series: with ``r = |A1^(3)| / |A1|`` the relative size of
one more order, the mismatch is below ``10 r`` times the last term kept (measured: 2 r to 3 r).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore_oscillators import two_dof

C1, C2, B1, B2, F1, EPS = 0.005, 0.01, 1.0, 1.0, 1.0, 0.01
SAMPLES = 64


def _flow_with_monodromy(system, omega, y0):
    n = system.n
    period = 2 * np.pi / omega
    minv = np.linalg.inv(system.M)

    def rhs(t, y):
        x, v, phi = y[:n], y[n : 2 * n], y[2 * n :].reshape(2 * n, 2 * n)
        acc = minv @ (system.forcing_at(omega * t) - system.C @ v - system.K @ x - system.internal_force(x, v))
        dfdx, dfdv = system.internal_force_jacobian(x, v)
        jac = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ (system.K + dfdx), -minv @ (system.C + dfdv)]])
        return np.concatenate([v, acc, (jac @ phi).ravel()])

    start = np.concatenate([y0, np.eye(2 * n).ravel()])
    t_eval = np.linspace(0.0, period, SAMPLES + 1)
    sol = solve_ivp(rhs, (0.0, period), start, method="DOP853", rtol=1e-12, atol=1e-15, t_eval=t_eval)
    assert sol.success, sol.message
    return sol.y[: 2 * n], sol.y[2 * n :, -1].reshape(2 * n, 2 * n)


def _shoot(system, omega, y0):
    """Newton on the periodicity residual; returns the orbit sampled at SAMPLES + 1 phases."""
    for _ in range(10):
        orbit, monodromy = _flow_with_monodromy(system, omega, y0)
        residual = orbit[:, -1] - y0
        if np.linalg.norm(residual) < 1e-13:
            return orbit
        y0 = y0 - np.linalg.solve(monodromy - np.eye(y0.size), residual)
    raise AssertionError(f"shooting did not converge: residual {np.linalg.norm(residual):.3e}")


def _harmonic(signal, k):
    """Complex amplitude ``X_k`` of ``signal = sum_k Re(X_k e^{i k Omega t})`` on one period."""
    samples = signal[:SAMPLES]
    phases = 2 * np.pi * np.arange(SAMPLES) / SAMPLES
    scale = 1.0 if k == 0 else 2.0
    return scale * np.mean(samples * np.exp(-1j * k * phases))


def _perturbation_series(omega):
    a1 = EPS * F1 / (1 - omega**2 + 1j * C1 * omega)
    x20 = -B2 * abs(a1) ** 2 / 8
    x22 = -B2 * a1**2 / (2 * (4 - 4 * omega**2 + 2j * C2 * omega))
    a3 = -B1 * (a1 * x20 + np.conj(a1) * x22 / 2) / (1 - omega**2 + 1j * C1 * omega)
    return a1, a3, x20, x22


@pytest.fixture(scope="module", params=[0.7, 1.1])
def response(request):
    omega = request.param
    system = two_dof(c1=C1, c2=C2, b1=B1, b2=B2, f1=F1, f2=0.0, eps=EPS)
    a1, *_ = _perturbation_series(omega)
    y0 = np.array([a1.real, 0.0, -omega * a1.imag, 0.0])
    orbit = _shoot(system, omega, y0)
    return omega, orbit, _perturbation_series(omega)


def test_x1_first_harmonic_matches_the_series_to_third_order(response):
    omega, orbit, (a1, a3, _, _) = response
    shot = _harmonic(orbit[0], 1)
    r = abs(a3) / abs(a1)
    assert abs(shot - (a1 + a3)) < 10 * r * abs(a3)


def test_nonlinear_correction_of_x1_is_small(response):
    _, orbit, (a1, _, _, _) = response
    assert abs(_harmonic(orbit[0], 1) - a1) < 1e-2 * abs(a1)


def test_x2_mean_matches_the_series(response):
    _, orbit, (a1, a3, x20, _) = response
    r = abs(a3) / abs(a1)
    assert abs(_harmonic(orbit[1], 0) - x20) < 10 * r * abs(x20)


def test_x2_second_harmonic_matches_the_series(response):
    _, orbit, (a1, a3, _, x22) = response
    r = abs(a3) / abs(a1)
    assert abs(_harmonic(orbit[1], 2) - x22) < 10 * r * abs(x22)
