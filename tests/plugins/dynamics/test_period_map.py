"""Fixed-step marching through the system's own force methods (``contcore_dynamics.period_map``)."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_dynamics.implicit_schemes import generalized_alpha, newmark
from contcore_dynamics.period_map import StepMarcher, march
from contcore_dynamics.structural_integration import NewtonSettings, integrate_mechanical
from contcore_model.mechanical_system import HarmonicForcing, MechanicalSystem, PolynomialTensor

M = np.diag([1.0, 2.0])
K = np.array([[3.0, -1.0], [-1.0, 2.0]])


def _cubic():
    cubic = PolynomialTensor(n=2, rows=[0, 1], cols=[[1, 1, 1], [0, 0, 1]], values=[0.5, -0.3])
    return MechanicalSystem(M=M, C=0.02 * M + 0.01 * K, K=K, nonlinearity=(cubic,),
                            forcing=HarmonicForcing(amplitude_cos=np.array([1.0, 0.5])), eps=0.4)


@pytest.mark.parametrize("scheme", [newmark(), generalized_alpha(0.9)], ids=["newmark", "alpha"])
def test_long_run_matches_contcore_dynamics_integrator(scheme):
    system, Omega, N = _cubic(), 1.2, 50
    z0 = np.array([0.1, -0.2, 0.0, 0.3])
    marcher = StepMarcher(system, Omega, system.eps, N, scheme, tol=1e-13)
    final, saved, _ = march(marcher, z0, 5 * N, save_every=N, restart_each_period=False)
    reference = integrate_mechanical(system, z0[:2], z0[2:], Omega=Omega, n_periods=5, steps_per_period=N,
                                     scheme=scheme, save_every=N, newton=NewtonSettings(tol=1e-13))
    np.testing.assert_allclose(saved, reference.state, rtol=0, atol=1e-11)
    np.testing.assert_allclose(final, reference.state[:, -1], rtol=0, atol=1e-11)


def test_replaying_the_schedule_repeats_the_run_exactly():
    system, N = _cubic(), 40
    marcher = StepMarcher(system, 1.2, system.eps, N, newmark())
    z0 = np.array([0.3, -0.2, 0.1, 0.0])
    final, _, schedule = march(marcher, z0, 2 * N)
    again, _, _ = march(marcher, z0, 2 * N, schedule=schedule)
    assert np.array_equal(final, again)
    assert len(schedule.iterations) == 2 * N and schedule.factors


def test_replayed_map_has_accurate_finite_differences():
    """Differences of replayed runs converge at first order in the step, as for a smooth map."""
    system, N = _cubic(), 40
    marcher = StepMarcher(system, 1.2, system.eps, N, newmark())
    z0, p = np.array([0.3, -0.2, 0.1, 0.0]), np.array([1.0, 0.5, -0.2, 0.3])
    final, _, schedule = march(marcher, z0, N)
    central = (march(marcher, z0 + 1e-5 * p, N)[0] - march(marcher, z0 - 1e-5 * p, N)[0]) / 2e-5
    errors = [np.max(np.abs((march(marcher, z0 + d * p, N, schedule=schedule)[0] - final) / d - central))
              for d in (1e-3, 1e-4)]
    assert errors[1] < 0.2 * errors[0] and errors[1] < 1e-4


def test_bad_scheme_and_state_are_named():
    with pytest.raises(ProblemSpecError, match="`scheme`"):
        StepMarcher(_cubic(), 1.2, 0.4, 40, "newmark")
    with pytest.raises(ProblemSpecError, match="`z0`"):
        march(StepMarcher(_cubic(), 1.2, 0.4, 40, newmark()), np.zeros(3), 10)
