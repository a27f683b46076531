"""Period doubling of a forced orbit: the double-well Duffing oscillator vs shooting.

``x'' + 0.3 x' - x + x^3 = F cos(1.2 t)`` (Holmes' oscillator), continued in ``F``: the orbit in
one well doubles its period near F = 0.266, the doubled orbit (two forcing periods) again
near F = 0.287.  Reference: Newton on ``(P^k(x0) - x0, det(DP^k + I))`` over ``(x0, F)`` with the
k-fold period map ``P^k`` integrated by DOP853 with its variational equations.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore.settings import Settings
from contcore.study import Study
from contcore_model.vector_field import VectorField
from contcore_po import forced_periodic_orbit

OMEGA = 1.2


def _rhs(t, x, p):
    return np.array([x[1], -0.3 * x[1] + x[0] - x[0] ** 3 + p[1] * np.cos(p[0] * t)])


def _dfdx(t, x, p):
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, one], [one - 3 * x[0] ** 2, -0.3 * one]])


def _iterated_map(x0, force, k):
    p = np.array([OMEGA, force])

    def full(t, y):
        return np.concatenate([_rhs(t, y[:2], p), (_dfdx(t, y[:2], p) @ y[2:].reshape(2, 2)).ravel()])

    sol = solve_ivp(full, (0, k * 2 * np.pi / OMEGA), np.concatenate([x0, np.eye(2).ravel()]),
                    method="DOP853", rtol=1e-12, atol=1e-13)
    return sol.y[:2, -1], sol.y[2:, -1].reshape(2, 2)


def _shooting_pd(x0, force, k):
    def g(z):
        px, dp = _iterated_map(z[:2], z[2], k)
        return np.concatenate([px - z[:2], [np.linalg.det(dp + np.eye(2))]])

    z = np.array([x0[0], x0[1], force])
    for _ in range(8):
        jac = np.stack([(g(z + e) - g(z - e)) / 2e-7 for e in 1e-7 * np.eye(3)], axis=1)
        step = np.linalg.solve(jac, -g(z))
        z = z + step
        if np.linalg.norm(step) < 1e-11:
            break
    return z


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """period1 (continued in F from a simulated orbit) and period2, its doubled family started by
    Study.continue_from at the first PD label (hook contcore_branch_switch)."""
    field = VectorField(dim=2, parameters=("Omega", "F"), f=_rhs, dfdx=_dfdx, autonomous=False,
                        period_parameter="Omega")
    p = np.array([OMEGA, 0.2])
    period = 2 * np.pi / OMEGA
    sol = solve_ivp(lambda t, x: _rhs(t, x, p), (0, 100 * period), [1.0, 0.0], rtol=1e-10, atol=1e-12,
                    dense_output=True)
    samples = sol.sol(99 * period + np.arange(64) * period / 64)
    settings = Settings(h0=0.01, hmax=0.5, directions=(1,))
    study = Study(tmp_path_factory.mktemp("pd") / "s")
    first = study.run("period1", forced_periodic_orbit(field, samples, p, ntst=30), active=("F",),
                      bounds={"F": (0.2, 0.3)}, settings=settings)
    pd = first.special("PD")[0]
    study.continue_from("period1", pd.label, name="period2", options={"field": field, "amplitude": 1e-2})
    return study, field


@pytest.fixture(scope="module")
def branches(study):
    return study[0].load("period1"), study[0].load("period2")


def test_doubled_orbit_spans_two_forcing_periods(branches):
    first, second = branches
    assert np.allclose(second.columns["period"], 2 * first.columns["period"][0])
    assert len(second.special("PD")) == 1
    assert second.parent == ("period1", first.special("PD")[0].label) and second.active == ("F",)


def test_pd_with_two_parameters_continues_the_pd_curve(study):
    """continue_from at the PD label with (F, Omega) free: the curve of PDs, on which the orbit's
    own Floquet multiplier (computed from its monodromy, not from the curve's equations) is -1."""
    study, field = study
    pd = study.load("period1").special("PD")[0]
    curve = study.continue_from("period1", pd.label, name="pd_curve", active=("F", "Omega"),
                                options={"field": field}, bounds={"Omega": (1.15, 1.25)}, max_steps=4,
                                directions=(1, -1))
    assert curve.active[:2] == ("F", "Omega") and np.ptp(curve.columns["Omega"]) > 1e-3
    assert np.max(np.abs(curve.columns["critical_multiplier"] + 1)) < 1e-6


@pytest.mark.parametrize("which, k", [(0, 1), (1, 2)])
def test_pd_points_match_shooting(branches, which, k):
    pd = branches[which].special("PD")[0]
    z = _shooting_pd(np.asarray(pd.u[:2]), pd.params["F"], k)
    assert abs(z[2] - pd.params["F"]) < 1e-9  # 2e-12 measured
    assert np.linalg.norm(z[:2] - pd.u[:2]) < 1e-8


def test_doubled_orbit_is_not_a_fixed_point_of_the_single_period_map(branches):
    second = branches[1]
    u = second.solutions[-1]
    px, _ = _iterated_map(u[:2], second.columns["F"][-1], 1)
    p2x, _ = _iterated_map(u[:2], second.columns["F"][-1], 2)
    assert np.linalg.norm(px - u[:2]) > 1e-2 and np.linalg.norm(p2x - u[:2]) < 1e-8
