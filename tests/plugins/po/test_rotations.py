"""Rotations: periodic orbits whose angles gain 2 pi k per period (AUTO demo pen, two coupled
pendula driven by a torque I; AUTO-07p: T = 1.5738797205 at I = 0.4, PD of the in-phase
rotations at I = 0.179163, T = 3.70528, NTST 15)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore import ProblemSpecError, Settings, continuation
from contcore_po import doubled_cycles, pd_curve, periodic_orbit
from tests.plugins.po.auto_demos import pendula

FIELD = pendula()
SETTINGS = Settings(h0=0.05, hmax=0.8, directions=(-1,), max_steps=60)


def _rotation_samples(eps, torque=0.4, gamma=0.175):
    """One period of the in-phase rotation, from a simulation: the time ``phi_1`` gains 2 pi."""
    p = np.array([gamma, eps, torque])
    sol = solve_ivp(lambda t, x: FIELD.rhs(x, p), (0, 150), [0.0, 0.1, 4.0, 4.0], rtol=1e-10,
                    atol=1e-10, dense_output=True)
    ts = np.linspace(150.0 - 10.0, 150.0, 20001)
    phi = sol.sol(ts)[0]
    end = ts[np.flatnonzero(phi >= phi[0] + 2 * np.pi)[0]]
    t = np.linspace(ts[0], end, 200)
    return t, sol.sol(t), p


def _rotations(eps):
    t, x, p = _rotation_samples(eps)
    problem = periodic_orbit(FIELD, t, x, p, ntst=15, ncol=4, rotations={"x0": 1, "x1": 1})
    return continuation(problem, ("I", "T"), bounds={"I": (0.12, 0.5)}, settings=SETTINGS,
                        stop={"T": 20.0}, name=f"rotations eps={eps}")


@pytest.fixture(scope="module")
def rotations():
    return _rotations(0.1)


def test_rotation_period_matches_auto(rotations):
    assert rotations.columns["I"][0] == 0.4
    assert rotations.columns["T"][0] == pytest.approx(1.5738797205, abs=1e-7)  # 2.5e-8 measured (NTST 15)
    x = rotations.solutions[0][:-4].reshape(-1, 4)
    np.testing.assert_allclose(x[-1] - x[0], [2 * np.pi, 2 * np.pi, 0.0, 0.0], atol=1e-12)


def test_period_doubling_of_rotations_matches_auto(rotations):
    pd = rotations.special("PD")
    assert len(pd) == 1
    # AUTO prints six digits (its mesh is adapted, ours uniform at the same NTST)
    assert pd[0].params["I"] == pytest.approx(0.179163, abs=1e-6)
    assert pd[0].params["T"] == pytest.approx(3.70528, abs=1e-5)


def test_doubled_rotation_gains_two_turns(rotations):
    pd = rotations.special("PD")[0]
    start = doubled_cycles(FIELD, pd, amplitude=1e-2)
    run = start.continuation(("I", "T"), bounds={"I": (0.12, 0.5)},
                             settings=Settings(h0=0.02, hmax=0.5, directions=(1,), max_steps=5))
    for _ in run:
        pass
    doubled = run.branch()
    assert doubled.status == "stopped" and doubled.ends == ("max-steps",)
    assert doubled.columns["T"][0] == pytest.approx(2 * pd.params["T"], abs=1e-3)
    x = doubled.solutions[-1][:-4].reshape(-1, 4)
    np.testing.assert_allclose(x[-1, :2] - x[0, :2], [4 * np.pi, 4 * np.pi], atol=1e-10)


def test_pd_curve_of_rotations_meets_a_one_parameter_crossing(rotations):
    pd = rotations.special("PD")[0]
    run = pd_curve(FIELD, pd, ("eps", "I")).continuation(
        bounds={"eps": (0.05, 0.2), "I": (0.0, 1.0)}, uz={"eps": [0.15]},
        settings=Settings(h0=0.02, hmax=0.5, max_steps=60), name="pd curve")
    for _ in run:
        pass
    curve = run.branch()
    assert curve.status == "ok" and np.max(curve.columns["critical_error"]) < 1e-10
    on_curve = curve.special("UZ")[0]
    crossing = _rotations(0.15).special("PD")
    assert len(crossing) == 1
    assert crossing[0].params["I"] == pytest.approx(on_curve.params["I"], abs=1e-8)
    assert crossing[0].params["T"] == pytest.approx(on_curve.params["T"], abs=1e-7)


def test_rotation_data_without_rotations_is_refused():
    t, x, p = _rotation_samples(0.1)
    with pytest.raises(ProblemSpecError, match="rotations="):
        periodic_orbit(FIELD, t, x, p, ntst=15)
