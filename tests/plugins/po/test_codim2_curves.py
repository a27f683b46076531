"""Two-parameter curves of folds and period doublings of cycles.

* Closed form: ``r' = r (mu + nu r^2 - r^4), theta' = 1`` (Cartesian) has cycles of period
  ``2 pi`` with ``r^2`` a root of ``mu + nu s - s^2``; they fold on ``mu = -nu^2 / 4`` at
  ``r^2 = nu / 2``.  With ``g = 2 s - s^2 - mu^2 - nu^2`` the folds lie on the unit circle
  ``mu^2 + nu^2 = 1``: a closed curve.
* Consistency: at sampled points of a computed PD curve (Rossler) and fold curve (forced
  Duffing), a one-parameter run with the other parameter frozen finds its PD / SN point at
  the same place, and the multiplier on the curve is -1 / +1.
* Independent: the Duffing folds on the curve solve the shooting fold equations
  ``P(x0) = x0, det(DP - I) = 0`` integrated by DOP853.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore.atlas import continuation
from contcore.settings import Settings
from contcore_model.vector_field import VectorField
from contcore_po import forced_periodic_orbit, orbit_problem, periodic_orbit, segment_of
from contcore_po.codim2 import cycle_fold_curve, pd_curve
from contcore_po.periodic_orbit import OrbitSpec


def _radial_field(g, dg, name):
    """``x' = x g(s) - y, y' = y g(s) + x`` with ``s = x^2 + y^2`` (``theta' = 1``)."""
    def f(x, p):
        s = x[0] ** 2 + x[1] ** 2
        gs = g(s, p)
        return np.array([x[0] * gs - x[1], x[1] * gs + x[0]])

    def dfdx(x, p):
        a, b = x[0], x[1]
        s = a * a + b * b
        gs, d = g(s, p), dg(s, p)
        return np.array([[gs + 2 * a * a * d, -1 + 2 * a * b * d], [1 + 2 * a * b * d, gs + 2 * b * b * d]])

    return VectorField(dim=2, parameters=("mu", "nu"), f=f, dfdx=dfdx, name=name)


QUARTIC = _radial_field(lambda s, p: p[0] + p[1] * s - s * s, lambda s, p: p[1] - 2 * s + 0 * s, "quartic")
CIRCLE = _radial_field(lambda s, p: 2 * s - s * s - p[0] ** 2 - p[1] ** 2, lambda s, p: 2 - 2 * s, "circle")


NTST_RADIAL = 12


def _circle_orbit(field, radius, p, ntst=NTST_RADIAL):
    t = np.linspace(0, 2 * np.pi, 60)
    return periodic_orbit(field, t, radius * np.array([np.cos(t), np.sin(t)]), p, ntst=ntst)


def _radius_squared(branch):
    """Largest deviation-free measure of ``r^2``: its mean over the mesh points (where Gauss
    collocation is superconvergent), one value per point of ``branch``."""
    states = [u[: (NTST_RADIAL * 4 + 1) * 2].reshape(-1, 2)[::4] for u in branch.solutions]
    return np.array([np.mean(np.sum(x ** 2, axis=1)) for x in states])


@pytest.fixture(scope="module")
def quartic_fold():
    cycles = continuation(_circle_orbit(QUARTIC, 1.0, [0.0, 1.0]), ["mu", "T"], bounds={"mu": (-0.5, 0.1)},
                          settings=Settings(h0=0.1, hmax=0.5, directions=(-1,)), name="po")
    sn = cycles.special("SN")[0]
    start = cycle_fold_curve(QUARTIC, sn, ("nu", "mu"), parent=("po", sn.label))
    run = start.continuation(bounds={"nu": (0.5, 1.5)}, settings=Settings(h0=0.1, hmax=1.0), name="lpc")
    for _ in run:
        pass
    return sn, run.branch()


def test_fold_of_cycles_lies_on_mu_equals_minus_nu_squared_over_four(quartic_fold):
    sn, curve = quartic_fold
    assert sn.params["mu"] == pytest.approx(-0.25, abs=1e-9)
    mu, nu = curve.columns["mu"], curve.columns["nu"]
    assert nu.min() == pytest.approx(0.5) and nu.max() == pytest.approx(1.5)
    np.testing.assert_allclose(mu, -nu ** 2 / 4, atol=1e-12, rtol=0)
    # the radius and the period carry the collocation error of ntst = 12, ncol = 4 (~1e-9);
    # the fold condition itself is met to rounding
    np.testing.assert_allclose(_radius_squared(curve), nu / 2, atol=5e-9, rtol=0)
    np.testing.assert_allclose(curve.columns["T"], 2 * np.pi, atol=5e-9, rtol=0)


def test_fold_of_cycles_has_a_multiplier_one(quartic_fold):
    _, curve = quartic_fold
    assert np.max(curve.columns["critical_error"]) < 1e-8


def test_fold_curve_of_cycles_is_a_run_with_a_parent(quartic_fold):
    sn, curve = quartic_fold
    assert curve.parent == ("po", sn.label)
    assert curve.active == ("nu", "mu", "T")
    assert curve.message.count("parameter bound reached") == 2


def test_closed_fold_curve_of_cycles_ends_as_a_closed_loop():
    # mu enters as mu^2: start off mu = 0, where the cycles fold in mu
    radius = np.sqrt(1 + np.sqrt(1 - 0.3 ** 2 - 0.5 ** 2))
    cycles = continuation(_circle_orbit(CIRCLE, radius, [0.3, 0.5]), ["mu", "T"], bounds={"mu": (0.3, 1.0)},
                          settings=Settings(h0=0.05, hmax=0.1, directions=(1,)))
    sn = cycles.special("SN")[0]
    assert np.hypot(sn.params["mu"], sn.params["nu"]) == pytest.approx(1.0, abs=1e-9)
    curve = continuation(cycle_fold_curve(CIRCLE, sn, ("mu", "nu")).problem, ["mu", "nu", "T"],
                         settings=Settings(h0=0.1, hmax=1.0, max_steps=200))
    assert "closed loop" in curve.message
    np.testing.assert_allclose(np.hypot(curve.columns["mu"], curve.columns["nu"]), 1.0, atol=1e-12, rtol=0)
    assert np.ptp(curve.columns["mu"]) == pytest.approx(2.0, abs=0.05)


# -- Rossler: PD curve in (c, a) ---------------------------------------------------------------

B_ROSSLER = 0.2


def _rossler(x, p):
    return np.array([-x[1] - x[2], x[0] + p[0] * x[1], p[1] + x[2] * (x[0] - p[2])])


def _rossler_dfdx(x, p):
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, -one, -one], [one, p[0] * one, zero], [x[2], zero, x[0] - p[2]]])


ROSSLER = VectorField(dim=3, parameters=("a", "b", "c"), f=_rossler, dfdx=_rossler_dfdx, name="Rossler")


def _upward(t, x):
    return x[1]


_upward.direction = 1.0


@pytest.fixture(scope="module")
def rossler_pd():
    p = np.array([0.2, B_ROSSLER, 2.5])
    sol = solve_ivp(lambda t, x: _rossler(x, p), (0, 300), [1.0, 1.0, 0.0], rtol=1e-10, atol=1e-12,
                    dense_output=True, events=_upward)
    t0, t1 = sol.t_events[0][-3], sol.t_events[0][-2]
    t = np.linspace(t0, t1, 200)
    cycles = continuation(periodic_orbit(ROSSLER, t, sol.sol(t), p, ntst=25), ["c", "T"],
                          bounds={"c": (2.5, 3.2)}, settings=Settings(h0=0.05, hmax=0.5, directions=(1,)),
                          name="p1")
    pd = cycles.special("PD")[0]
    start = pd_curve(ROSSLER, pd, ("a", "c"), parent=("p1", pd.label))
    run = start.continuation(bounds={"a": (0.17, 0.23)}, settings=Settings(h0=0.1, hmax=1.0), name="pd")
    for _ in run:
        pass
    return pd, run.branch()


def test_pd_curve_spans_the_region_and_has_multiplier_minus_one(rossler_pd):
    pd, curve = rossler_pd
    assert curve.status == "ok" and curve.message.count("parameter bound reached") == 2
    a = curve.columns["a"]
    assert a.min() == pytest.approx(0.17) and a.max() == pytest.approx(0.23)
    assert np.max(curve.columns["critical_error"]) < 1e-8
    assert np.all(np.abs(curve.columns["critical_multiplier"] + 1) < 1e-8)
    assert np.ptp(curve.columns["c"]) > 0.05


def test_one_parameter_runs_find_the_pd_points_of_the_curve(rossler_pd):
    _, curve = rossler_pd
    spec = OrbitSpec(field=ROSSLER, ncol=4)
    for i in np.linspace(1, curve.n_points - 2, 3).astype(int):
        u = curve.solutions[i]
        segment = segment_of(ROSSLER, curve.special_points[0].metadata)
        x, period, p = segment.split(u[: segment.n_unknowns])
        c_star = p[2]
        shifted = p.copy()
        shifted[2] = c_star - 0.01
        problem = orbit_problem(spec, segment.mesh, x, period, shifted)
        br = continuation(problem, ["c", "T"], bounds={"c": (c_star - 0.01, c_star + 0.01)},
                          settings=Settings(h0=0.005, hmax=0.005, directions=(1,)))
        found = br.special("PD")
        assert len(found) == 1
        assert abs(found[0].params["c"] - c_star) < 1e-6
        assert found[0].params["a"] == p[0]


# -- forced Duffing: fold curve in (F, Omega) --------------------------------------------------

C_DUFFING, K_DUFFING = 0.1, 1.0


def _duffing(t, x, p):
    omega, c, k, f = p
    return np.array([x[1], -c * x[1] - x[0] - k * x[0] ** 3 + f * np.cos(omega * t)])


def _duffing_dfdx(t, x, p):
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, one], [-1 - 3 * p[2] * x[0] ** 2, -p[1] * one]])


DUFFING = VectorField(dim=2, parameters=("Omega", "c", "k", "F"), f=_duffing, dfdx=_duffing_dfdx,
                      autonomous=False, period_parameter="Omega", state_names=("x", "v"))


def _shooting_fold(x0, omega, force):
    """Newton on ``(P(x0) - x0, det(DP - I))`` over ``(x0, Omega)`` (DOP853, variational eqs)."""
    def g(z):
        p = np.array([z[2], C_DUFFING, K_DUFFING, force])

        def full(t, y):
            phi = _duffing_dfdx(t, y[:2], p) @ y[2:].reshape(2, 2)
            return np.concatenate([_duffing(t, y[:2], p), phi.ravel()])

        sol = solve_ivp(full, (0, 2 * np.pi / z[2]), np.concatenate([z[:2], np.eye(2).ravel()]),
                        method="DOP853", rtol=1e-12, atol=1e-13)
        end = sol.y[:, -1]
        return np.concatenate([end[:2] - z[:2], [np.linalg.det(end[2:].reshape(2, 2) - np.eye(2))]])

    z = np.array([x0[0], x0[1], omega])
    for _ in range(10):
        jac = np.stack([(g(z + e) - g(z - e)) / 2e-7 for e in 1e-7 * np.eye(3)], axis=1)
        step = np.linalg.solve(jac, -g(z))
        z = z + step
        if np.linalg.norm(step) < 1e-11:
            break
    return z


@pytest.fixture(scope="module")
def duffing_fold():
    p = np.array([1.8, C_DUFFING, K_DUFFING, 0.5])
    period = 2 * np.pi / p[0]
    # from rest at Omega = 1.8 the orbit settles on the upper (resonant) branch
    sol = solve_ivp(lambda t, x: _duffing(t, x, p), (0, 40 * period), [2.0, 0.0], rtol=1e-10, atol=1e-12,
                    dense_output=True)
    samples = sol.sol(39 * period + np.arange(64) * period / 64)
    frc = continuation(forced_periodic_orbit(DUFFING, samples, p, ntst=30), ["Omega"],
                       bounds={"Omega": (1.8, 2.5)}, settings=Settings(h0=0.05, hmax=0.5, directions=(1,)),
                       name="frc")
    sn = frc.special("SN")[0]
    start = cycle_fold_curve(DUFFING, sn, ("F", "Omega"), parent=("frc", sn.label))
    run = start.continuation(bounds={"F": (0.35, 0.6)}, settings=Settings(h0=0.1, hmax=1.0), name="lpc")
    for _ in run:
        pass
    return sn, run.branch()


def test_duffing_fold_curve_has_multiplier_one_and_spans_the_region(duffing_fold):
    sn, curve = duffing_fold
    assert curve.active == ("F", "Omega")
    assert curve.columns["F"].min() == pytest.approx(0.35) and curve.columns["F"].max() == pytest.approx(0.6)
    assert np.max(curve.columns["critical_error"]) < 1e-8
    omega = curve.columns["Omega"]
    assert np.all(np.diff(omega[np.argsort(curve.columns["F"])]) > 0)  # the upper fold moves up with F


def test_one_parameter_runs_find_the_folds_of_the_curve(duffing_fold):
    _, curve = duffing_fold
    spec = OrbitSpec(field=DUFFING, ncol=4)
    segment = segment_of(DUFFING, curve.special_points[0].metadata)
    for i in np.linspace(1, curve.n_points - 2, 2).astype(int):
        u = curve.solutions[i]
        x, _, p = segment.split(u[: segment.n_unknowns])
        w = u[segment.n_unknowns :]
        # start beside the fold along the null vector (the branch tangent there)
        problem = orbit_problem(spec, segment.mesh, x + 1e-3 * w.reshape(x.shape), 0.0, p)
        tangent = np.concatenate([w, np.zeros(p.size), [0.0]])
        br = continuation(problem, ["Omega"], bounds={"Omega": (p[0] - 0.05, p[0] + 0.05)},
                          start_tangent=tangent, settings=Settings(h0=1e-3, hmax=0.01, max_steps=60))
        found = br.special("SN")
        assert len(found) == 1
        assert abs(found[0].params["Omega"] - p[0]) < 1e-6


def test_duffing_folds_of_the_curve_solve_the_shooting_fold_equations(duffing_fold):
    _, curve = duffing_fold
    for i in (0, curve.n_points - 1):
        u = curve.solutions[i]
        omega, force = curve.columns["Omega"][i], curve.columns["F"][i]
        z = _shooting_fold(u[:2], omega, force)
        assert abs(z[2] - omega) < 1e-7
