"""Generalized-alpha and Newmark against the exact modal solution, and their sensitivities."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_dynamics.implicit_schemes import generalized_alpha, newmark
from contcore_dynamics.structural_integration import (
    NewtonSettings,
    integrate_mechanical,
    integrate_with_sensitivities,
)

TIGHT = NewtonSettings(tol=1e-13)  # finite differences need a converged map
X0 = np.array([0.1, -0.2, 0.05])
V0 = np.array([0.0, 0.3, 0.1])
OMEGA = 1.3


def _error(chains, scheme, steps):
    traj = integrate_mechanical(chains.linear(), X0, V0, Omega=OMEGA, n_periods=5,
                                steps_per_period=steps, scheme=scheme)
    return np.max(np.abs(traj.x[:, -1] - chains.exact(traj.t[-1], X0, V0, OMEGA)[:, 0]))


@pytest.mark.parametrize("scheme", [generalized_alpha(0.8), generalized_alpha(0.0), newmark()],
                         ids=lambda s: s.name)
def test_linear_chain_converges_with_order_two(chains, scheme):
    errors = np.array([_error(chains, scheme, n) for n in (100, 200, 400)])
    orders = np.log2(errors[:-1] / errors[1:])
    np.testing.assert_allclose(orders, 2.0, atol=0.05)
    assert errors[-1] < 5e-4


def test_trajectory_samples_match_the_exact_solution_at_every_saved_step(chains):
    traj = integrate_mechanical(chains.linear(), X0, V0, Omega=OMEGA, n_periods=2,
                                steps_per_period=800, save_every=40, scheme=generalized_alpha(0.9))
    exact = chains.exact(traj.t, X0, V0, OMEGA)
    assert traj.x.shape == (3, 41)
    # the O(h^2) error at h = T/800 is about 2e-5; a sample saved at the wrong time is off by ~0.1
    assert np.max(np.abs(traj.x - exact)) < 5e-5


def test_linear_system_is_factored_once_and_solved_once_per_step(chains):
    traj = integrate_mechanical(chains.linear(), X0, V0, Omega=OMEGA, n_periods=3,
                                steps_per_period=50)
    assert traj.stats["n_factorizations"] == 1
    assert traj.stats["n_newton_iterations"] == 150


def test_generalized_alpha_with_rho_one_is_the_trapezoidal_rule(chains):
    a = integrate_mechanical(chains.nonlinear(), X0, V0, Omega=OMEGA, n_periods=1,
                             steps_per_period=60, scheme=generalized_alpha(1.0), newton=TIGHT)
    b = integrate_mechanical(chains.nonlinear(), X0, V0, Omega=OMEGA, n_periods=1,
                             steps_per_period=60, scheme=newmark(), newton=TIGHT)
    # alpha_m = alpha_f = 1/2 with interpolated forces is the trapezoidal (average acceleration) rule
    np.testing.assert_allclose(a.state[:, -1], b.state[:, -1], atol=1e-9)


@pytest.mark.parametrize("scheme", [generalized_alpha(0.7), newmark()], ids=lambda s: s.name)
def test_sensitivities_match_finite_differences_of_the_discrete_map(chains, scheme):
    system = chains.nonlinear()
    flow = integrate_with_sensitivities(system, X0, V0, Omega=OMEGA, steps_per_period=80,
                                        scheme=scheme, newton=TIGHT)
    u0 = np.concatenate([X0, V0])
    delta = 1e-6
    columns = []
    for j in range(6):
        step = np.zeros(6)
        step[j] = delta
        ends = [integrate_mechanical(system, (u0 + s)[:3], (u0 + s)[3:], Omega=OMEGA, n_periods=1,
                                     steps_per_period=80, scheme=scheme, newton=TIGHT).state[:, -1]
                for s in (step, -step)]
        columns.append((ends[0] - ends[1]) / (2 * delta))
    np.testing.assert_allclose(flow.jacobian, np.stack(columns, axis=1), atol=5e-9)


def test_step_derivative_gives_the_frequency_derivative_at_fixed_steps_per_period(chains):
    system = chains.nonlinear()
    flow = integrate_with_sensitivities(system, X0, V0, Omega=OMEGA, steps_per_period=80, newton=TIGHT)
    d = 1e-6
    ends = [integrate_with_sensitivities(system, X0, V0, Omega=OMEGA + s, steps_per_period=80,
                                         newton=TIGHT).final
            for s in (d, -d)]
    # h = 2 pi / (Omega N), so d/dOmega = d/dh * (-h / Omega)
    np.testing.assert_allclose(flow.step_derivative * (-flow.h / OMEGA), (ends[0] - ends[1]) / (2 * d),
                               atol=5e-9)


def test_failed_newton_ends_the_run_with_a_status_not_an_exception(chains):
    traj = integrate_mechanical(chains.nonlinear(eps=50.0), X0, V0, Omega=OMEGA, n_periods=5,
                                steps_per_period=4, newton=NewtonSettings(max_iter=2))
    assert not traj.success
    assert "Newton did not converge" in traj.message


def test_bad_initial_state_is_rejected(chains):
    with pytest.raises(ProblemSpecError, match="x0"):
        integrate_mechanical(chains.linear(), np.zeros(2), V0, Omega=OMEGA, n_periods=1)
