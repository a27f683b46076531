"""Mesh adaptation during a run: van der Pol relaxation oscillations vs DOP853 periods.

``x'' - mu (1 - x^2) x' + x = 0`` develops steep fronts as ``mu`` grows; on a fixed mesh of
20 intervals the period is off by 0.16 at mu = 5 (and spurious folds appear), while the
adapted mesh keeps the error estimate near its tolerance and the period matches a
DOP853 reference (rtol 1e-13, period from successive section crossings).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore.atlas import continuation
from contcore.errors import ProblemSpecError
from contcore.problem import ProblemBuilder
from contcore.problem import TestResult as Result
from contcore.settings import Settings
from contcore_po.collocation import MeshAdaptation
from contcore_model.vector_field import VectorField
from contcore_po import periodic_orbit


def _rhs(x, p):
    return np.array([x[1], p[0] * (1 - x[0] ** 2) * x[1] - x[0]])


def _dfdx(x, p):
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, one], [-2 * p[0] * x[0] * x[1] - one, p[0] * (1 - x[0] ** 2)]])


def _upward(t, x):
    return x[1]


_upward.direction = 1.0


def _reference_period(mu):
    sol = solve_ivp(lambda t, x: _rhs(x, [mu]), (0, 90), [2.0, 0.0], method="DOP853", rtol=1e-13,
                    atol=1e-13, events=_upward)
    return float(np.diff(sol.t_events[0][-2:])[0])


@pytest.fixture(scope="module")
def adapted_branch():
    field = VectorField(dim=2, parameters=("mu",), f=_rhs, dfdx=_dfdx, name="van der Pol")
    sol = solve_ivp(lambda t, x: _rhs(x, [1.0]), (0, 100), [2.0, 0.0], rtol=1e-11, atol=1e-12,
                    dense_output=True, events=_upward)
    t = np.linspace(*sol.t_events[0][-2:], 200)
    problem = periodic_orbit(field, t, sol.sol(t), [1.0], ntst=20, ncol=4,
                             adaptation=MeshAdaptation(tol=1e-6, ntst_min=10, ntst_max=300))
    return continuation(problem, active=("mu", "T"), bounds={"mu": (1.0, 6.0)}, uz={"mu": (5.0,)},
                        settings=Settings(h0=0.1, hmax=1.0, directions=(1,)))


def test_adapted_run_reaches_the_end_without_spurious_folds(adapted_branch):
    assert adapted_branch.status == "ok"
    assert adapted_branch.columns["mu"][-1] == pytest.approx(6.0)
    assert not adapted_branch.special("SN")


def test_mesh_grows_and_error_estimate_stays_near_tolerance(adapted_branch):
    uz = adapted_branch.special("UZ")[0]
    assert len(uz.metadata["coll.mesh"]) - 1 > 40
    err = adapted_branch.columns["coll.err"]  # point 0 is on the initial 20-interval mesh
    assert err[0] > 1e-5 and err[1] < 1e-5 and np.max(err[2:]) < 2e-6


def test_period_matches_integration(adapted_branch):
    end = [p for p in adapted_branch.special("EP") if p.params["mu"] > 5.5]
    for point in adapted_branch.special("UZ") + end:  # on adapted meshes (80 and 85 intervals)
        mu = point.params["mu"]
        assert abs(point.params["T"] - _reference_period(mu)) < 1e-9 * point.params["T"]  # 7e-10 abs measured


def _forced_linear():
    """``x'' + 0.1 x' + x = cos(Omega t)``: exact orbit ``Re(e^{i Omega t} / (1 - Omega^2 + 0.1 i Omega))``."""
    def f(t, x, p):
        return np.array([x[1], -0.1 * x[1] - x[0] + np.cos(p[0] * t)])

    return VectorField(dim=2, parameters=("Omega",), f=f, autonomous=False, period_parameter="Omega")


@pytest.mark.parametrize("forced", [False, True], ids=["autonomous", "forced"])
def test_adapter_transfers_solution_and_tangent(forced, sl_field, sl_samples):
    if forced:
        omega = 0.8
        t = np.linspace(0, 2 * np.pi / omega, 50)
        z = np.exp(1j * omega * t) / (1 - omega**2 + 0.1j * omega)
        field, x, p, n_tail = _forced_linear(), np.array([z.real, (1j * omega * z).real]), [omega], 1
    else:
        field, p, n_tail = sl_field, [0.5, 2.0, 1.0, 0.5], 5
        t, x = sl_samples(0.5, 2.0, 1.0, m=400)
    problem = periodic_orbit(field, t, x, p, ntst=6, ncol=3,
                             adaptation=MeshAdaptation(tol=1e-9, ntst_min=4, ntst_max=200))
    u = np.array(problem.u0)
    tangent = np.sin(np.arange(u.size))
    new_problem, new_u, new_tangent = problem.adapters[0].fn(problem, u, tangent)
    ntst = len(new_problem.metadata["coll.mesh"]) - 1
    assert ntst > 6 and new_u.size == new_tangent.size == new_problem.dim == (3 * ntst + 1) * field.dim + n_tail
    assert np.array_equal(new_u[-n_tail:], u[-n_tail:]) and np.array_equal(new_tangent[-n_tail:], tangent[-n_tail:])
    # the transferred orbit stays a near-solution on the new mesh (no jumps at the breaks)
    assert np.max(np.abs(new_problem.residual(new_u))) < 2.0 * np.max(np.abs(problem.residual(u)))


def _van_der_pol_start(adaptation):
    field = VectorField(dim=2, parameters=("mu",), f=_rhs, dfdx=_dfdx, name="van der Pol")
    sol = solve_ivp(lambda t, x: _rhs(x, [1.0]), (0, 100), [2.0, 0.0], rtol=1e-11, atol=1e-12,
                    dense_output=True, events=_upward)
    t = np.linspace(*sol.t_events[0][-2:], 200)
    return periodic_orbit(field, t, sol.sol(t), [1.0], ntst=20, ncol=4, adaptation=adaptation)


def _with_period_test(problem, level, remesh):
    b = ProblemBuilder.extend(problem)
    b.add_test("user.period", lambda v, d: Result(values=[v[0] - level]), problem.slices["po.T"],
               events=("UZ",), remesh=remesh)
    return b.build()


def test_user_test_added_to_an_adapting_orbit_survives_remeshing_and_fires():
    """A user's test on the period, added after the toolbox built the problem, is re-created at
    every remesh (its index of T moves as ntst changes) and locates T = 8 where DOP853 says."""
    problem = _with_period_test(_van_der_pol_start(MeshAdaptation(tol=1e-6, ntst_min=10, ntst_max=300)), 8.0,
                                remesh=lambda new, data: (new.slices["po.T"], data))
    branch = continuation(problem, active=("mu", "T"), bounds={"mu": (1.0, 3.5)},
                          settings=Settings(h0=0.1, hmax=1.0, directions=(1,)))
    (uz,) = branch.special("UZ")
    assert uz.metadata["coll.mesh"].size - 1 != 20  # the mesh was adapted before the event
    assert uz.params["T"] == pytest.approx(8.0, abs=1e-8)
    assert _reference_period(uz.params["mu"]) == pytest.approx(8.0, rel=1e-5)


def test_function_without_remesh_on_an_adapting_problem_is_refused_up_front():
    problem = _with_period_test(_van_der_pol_start(MeshAdaptation(tol=1e-6)), 8.0, remesh=None)
    with pytest.raises(ProblemSpecError, match=r"\['user.period'\] added to it have no `remesh`"):
        continuation(problem, active=("mu", "T"), bounds={"mu": (1.0, 3.5)})
