"""Matrix-free Newton-Krylov shooting (``contcore_dynamics.krylov_shooting``).

Independent references: the closed-form periodic response of a linear system (second-order
convergence of the Newmark orbit to it), the dense monodromy of the discrete period map
assembled column by column (for the modal preconditioner), and contcore_dynamics' dense
shooting with exact discrete sensitivities (same Newmark map, different implementation).
"""

import numpy as np
import pytest

from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_dynamics.implicit_schemes import generalized_alpha, newmark
from contcore_dynamics.krylov_shooting import ModalPeriodPreconditioner, shoot_krylov
from contcore_dynamics.period_map import StepMarcher, march
from contcore_dynamics.shooting import StructuralShooting, shoot
from contcore_dynamics.structural_integration import NewtonSettings
from contcore_model.mechanical_system import HarmonicForcing, MechanicalSystem, PolynomialTensor
from contcore_shell.shell_model import shell

M = np.diag([1.0, 2.0])
K = np.array([[3.0, -1.0], [-1.0, 2.0]])
C = 0.02 * M + 0.01 * K
TIGHT = NewtonSettings(tol=1e-13)  # the reference's per-step balance, converged to round-off
LOAD = HarmonicForcing(amplitude_cos=np.array([1.0, 0.5]), amplitude_sin=np.array([0.0, 0.3]))


def _linear():
    return MechanicalSystem(M=M, C=C, K=K, forcing=LOAD, eps=0.1, outputs={"x1": 0}, name="linear-2dof")


def _cubic():
    """Two DOF with ``0.5 x1^3`` on DOF 0 and ``0.8 x0 x1`` on DOF 1."""
    cubic = PolynomialTensor(n=2, rows=[0], cols=[[1, 1, 1]], values=[0.5])
    quadratic = PolynomialTensor(n=2, rows=[1], cols=[[0, 1]], values=[0.8])
    return MechanicalSystem(M=M, C=C, K=K, nonlinearity=(quadratic, cubic), forcing=LOAD, eps=0.3,
                            outputs={"x1": 0}, name="cubic-2dof")


def _closed_form_state(system, Omega):
    """``(x(0), x'(0))`` of ``x = Re(X e^{i Omega t})``, ``X = (K - Omega^2 M + i Omega C)^{-1} eps F``."""
    X = np.linalg.solve(K - Omega**2 * M + 1j * Omega * C, system.eps * LOAD.complex_amplitude())
    return np.concatenate([X.real, (1j * Omega * X).real])


@pytest.mark.parametrize("scheme", [newmark(), generalized_alpha(0.8)], ids=["newmark", "alpha"])
def test_preconditioner_is_the_inverse_of_the_linear_monodromy_minus_identity(scheme):
    system, Omega, N = _linear(), 1.3, 40
    unforced = MechanicalSystem(M=M, C=C, K=K, forcing=LOAD, eps=0.0)
    marcher = StepMarcher(unforced, Omega, 0.0, N, scheme)
    monodromy = np.column_stack([march(marcher, e, N)[0] for e in np.eye(4)])
    r = np.array([0.3, -1.0, 0.7, 0.2])
    expected = np.linalg.solve(monodromy - np.eye(4), r)
    got = ModalPeriodPreconditioner.build(system, Omega, N, scheme).solve(r)
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=0)


def test_linear_orbit_needs_one_krylov_iteration():
    orbit = shoot_krylov(_linear(), np.zeros(4), 1.3, steps_per_period=100)
    assert orbit.krylov_iterations == (1,)
    assert orbit.residual_history[-1] <= 1e-8


def test_linear_orbit_converges_at_second_order_to_the_closed_form():
    system, Omega = _linear(), 1.3
    exact = _closed_form_state(system, Omega)
    errors = [np.max(np.abs(shoot_krylov(system, np.zeros(4), Omega, steps_per_period=N).initial_state - exact))
              for N in (50, 100, 200)]
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 1e-3 * np.max(np.abs(exact))
    np.testing.assert_allclose(rates, 2.0, atol=0.05)


def test_nonlinear_orbit_matches_dense_shooting_of_contcore_dynamics():
    system, Omega, N = _cubic(), 1.1, 80
    dense = shoot(StructuralShooting(system=system, steps_per_period=N, scheme=newmark(), newton=TIGHT),
                  np.zeros(4), Omega, system.eps)
    orbit = shoot_krylov(system, np.zeros(4), Omega, steps_per_period=N, tol=1e-12)
    np.testing.assert_allclose(orbit.initial_state, dense.u, rtol=0, atol=1e-10 * np.max(np.abs(dense.u)))


def test_coarse_shell_orbit_matches_dense_shooting_of_contcore_dynamics():
    system, Omega, N = shell(n_width=2, n_length=4), 145.0, 40
    dense = shoot(StructuralShooting(system=system, steps_per_period=N, scheme=newmark(), newton=TIGHT),
                  np.zeros(2 * system.n), Omega, system.eps, tol=1e-10)
    orbit = shoot_krylov(system, np.zeros(2 * system.n), Omega, steps_per_period=N, tol=1e-10)
    n = system.n
    # measured: 1.8e-13 (x) and 1.5e-11 (x') of the largest entries
    for part in (slice(0, n), slice(n, 2 * n)):
        scale = np.max(np.abs(dense.u[part]))
        np.testing.assert_allclose(orbit.initial_state[part], dense.u[part], rtol=0, atol=1e-9 * scale)


def test_orbit_amplitude_is_the_output_maximum_over_the_period():
    system, Omega = _linear(), 1.3
    orbit = shoot_krylov(system, np.zeros(4), Omega, steps_per_period=2000)
    X = np.linalg.solve(K - Omega**2 * M + 1j * Omega * C, system.eps * LOAD.complex_amplitude())
    # Newmark's O(h^2) amplitude error is 1.2e-4 relative at 400 steps, 5e-6 at 2000
    assert orbit.amplitude("x1") == pytest.approx(abs(X[0]), rel=2e-5)
    with pytest.raises(ProblemSpecError, match="unknown output"):
        orbit.amplitude("x9")


def test_too_few_newton_steps_raise_with_the_history():
    with pytest.raises(ConvergenceError, match="did not converge") as info:
        shoot_krylov(_cubic(), np.zeros(4), 1.1, steps_per_period=80, max_newton=1, tol=1e-14)
    assert len(info.value.history) == 2


@pytest.mark.parametrize("kwargs, match", [
    ({"z0": np.zeros(3)}, "`z0`"),
    ({"Omega": -1.0}, "`Omega`"),
    ({"steps_per_period": 1}, "`steps_per_period`"),
])
def test_bad_arguments_are_named(kwargs, match):
    arguments = {"z0": np.zeros(4), "Omega": 1.3, "steps_per_period": 50, **kwargs}
    with pytest.raises(ProblemSpecError, match=match):
        shoot_krylov(_linear(), arguments.pop("z0"), arguments.pop("Omega"), **arguments)
