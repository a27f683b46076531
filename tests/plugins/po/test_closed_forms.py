"""Periodic orbits, periods and Floquet multipliers against closed forms."""

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from contcore.atlas import continuation
from contcore.settings import Settings
from contcore_po import periodic_orbit


@pytest.fixture(scope="module")
def hopf_branch(sl_field, sl_samples):
    vf = sl_field
    t, x = sl_samples(1.0, 1.0, 0.0)
    problem = periodic_orbit(vf, t, 1.05 * x, {"mu": 1.0, "omega": 1.0, "beta": 0.0, "lam": 0.5},
                             ntst=20, ncol=4)
    return continuation(problem, active=("mu", "T"), bounds={"mu": (0.1, 2.0)},
                        settings=Settings(h0=0.05, hmax=0.3))


def test_hopf_normal_form_radius_and_period(hopf_branch):
    br = hopf_branch
    assert br.status == "ok" and br.n_points > 10
    mu = br.columns["mu"]
    assert mu.min() == pytest.approx(0.1) and mu.max() == pytest.approx(2.0)
    for u, m in zip(br.solutions, mu):
        x = u[:-5].reshape(-1, 3)
        radius_error = np.abs(np.hypot(x[:, 0], x[:, 1]) - np.sqrt(m))
        assert np.max(radius_error[::4]) < 1e-9  # mesh points: O(h^8); 2.3e-10 at worst (mu = 2)
        assert np.max(radius_error) < 2e-8  # interior base points: O(h^5); 5.1e-9 at worst
    assert np.max(np.abs(br.columns["T"] - 2 * np.pi)) < 1e-9


def test_hopf_normal_form_multipliers(hopf_branch):
    br = hopf_branch
    mu, T = br.columns["mu"], br.columns["T"]
    expected = np.sort(np.stack([np.exp(-2 * mu * T), np.exp(-0.5 * T)], axis=1), axis=1)
    got = np.sort(br.columns["multipliers"].real, axis=1)
    assert np.max(np.abs(got - expected)) < 1e-9
    assert np.max(np.abs(br.columns["multipliers"].imag)) < 1e-12
    assert np.all(br.columns["n_unstable"] == 0)
    assert np.max(br.columns["floquet.trivial_error"]) < 1e-8


def test_stuart_landau_period_and_floquet_exponent(sl_field, sl_samples):
    vf = sl_field
    p = {"mu": 0.5, "omega": 2.0, "beta": 1.0, "lam": -0.1}  # lam < 0: one unstable direction
    t, x = sl_samples(0.5, 2.0, 1.0)
    problem = periodic_orbit(vf, t, x, p, ntst=30, ncol=4)
    br = continuation(problem, active=("beta", "T"), bounds={"beta": (0.0, 1.5)},
                      settings=Settings(h0=0.05, hmax=0.2))
    beta, T = br.columns["beta"], br.columns["T"]
    assert np.max(np.abs(T - 2 * np.pi / (2.0 - 0.5 * beta))) < 1e-9
    exponents = np.sort(np.log(br.columns["multipliers"].real) / T[:, None], axis=1)
    assert np.max(np.abs(exponents - np.array([-1.0, 0.1]))) < 1e-8
    assert np.all(br.columns["n_unstable"] == 1)


def _corrected(field, samples, ntst, ncol):
    """Stuart-Landau cycle on a uniform mesh by Newton at fixed parameters: (T error, r error)."""
    mu, omega, beta = 0.5, 2.0, 1.0
    t, x = samples(mu, omega, beta, m=400)
    problem = periodic_orbit(field, t, x, [mu, omega, beta, 0.5], ntst=ntst, ncol=ncol)
    n = problem.dim - 4  # states and T; the parameters stay fixed
    u = np.array(problem.u0)
    for _ in range(20):
        du = spla.spsolve(problem.jacobian(u).tocsc()[:, :n], -problem.residual(u))
        u[:n] += du
        if np.linalg.norm(du) < 1e-13:
            break
    xs = u[: n - 1].reshape(-1, 3)[::ncol]  # mesh points only: superconvergence holds there
    period = 2 * np.pi / (omega - beta * mu)
    return abs(u[n - 1] - period), np.max(np.abs(np.hypot(xs[:, 0], xs[:, 1]) - np.sqrt(mu)))


@pytest.mark.parametrize("ncol", [2, 3, 4])
def test_superconvergence_order_2ncol_at_mesh_points(ncol, sl_field, sl_samples):
    coarse = _corrected(sl_field, sl_samples, 8, ncol)
    fine = _corrected(sl_field, sl_samples, 16, ncol)
    orders = np.log2(np.array(coarse) / np.array(fine))
    assert np.all(np.abs(orders - 2 * ncol) < 0.15), orders
