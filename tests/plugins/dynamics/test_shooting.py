"""Shooting for forced periodic orbits: closed forms, harmonic balance, long simulations."""

import numpy as np
import pytest
from scipy.optimize import fsolve

from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_dynamics.first_order import first_order_field
from contcore_dynamics.implicit_schemes import generalized_alpha, newmark
from contcore_dynamics.ode_integration import integrate
from contcore_dynamics.reference_systems import van_der_pol
from contcore_dynamics.shooting import OdeShooting, StructuralShooting, shoot
from contcore_model import HarmonicForcing, MechanicalSystem, PolynomialTensor

C, K, ALPHA = 0.1, 1.0, 1.0
OMEGA, F = 1.2, 0.02


def oscillator(alpha=ALPHA):
    """``x'' + c x' + k x + alpha x^3 = F cos(Omega t)``."""
    terms = (PolynomialTensor(n=1, rows=[0], cols=[[0, 0, 0]], values=[alpha]),) if alpha else ()
    return MechanicalSystem(M=[[1.0]], C=[[C]], K=[[K]], nonlinearity=terms,
                            forcing=HarmonicForcing(amplitude_cos=[1.0]), eps=F)


def ode_shooting(alpha=ALPHA):
    return OdeShooting(field=first_order_field(oscillator(alpha)), p=[OMEGA, F])


def test_linear_oscillator_orbit_and_multipliers_match_closed_form():
    orbit = shoot(ode_shooting(alpha=0.0), [0.0, 0.0], OMEGA, F)
    amp = F / (K - OMEGA**2 + 1j * C * OMEGA)
    np.testing.assert_allclose(orbit.u, [amp.real, (1j * OMEGA * amp).real], atol=1e-11)
    lam = np.roots([1.0, C, K])
    np.testing.assert_allclose(np.sort_complex(orbit.multipliers),
                               np.sort_complex(np.exp(lam * orbit.period)), atol=1e-9)
    assert orbit.stable


def test_residual_derivatives_match_finite_differences():
    sh = ode_shooting()
    u = np.array([-0.04, 0.015])
    r, drdu, drdw = sh(u, OMEGA, F)
    d = 1e-6
    fd_u = np.stack([(sh(u + d * e, OMEGA, F)[0] - sh(u - d * e, OMEGA, F)[0]) / (2 * d)
                     for e in np.eye(2)], axis=1)
    fd_w = (sh(u, OMEGA + d, F)[0] - sh(u, OMEGA - d, F)[0]) / (2 * d)
    np.testing.assert_allclose(drdu, fd_u, atol=1e-8)
    np.testing.assert_allclose(drdw, fd_w, atol=1e-8)


def _harmonic_balance():
    """One-harmonic balance ``x = A cos + B sin`` of the Duffing oscillator."""
    def equations(ab):
        a, b = ab
        stiff = K - OMEGA**2 + 0.75 * ALPHA * (a * a + b * b)
        return [stiff * a + C * OMEGA * b - F, stiff * b - C * OMEGA * a]
    return fsolve(equations, [F / (K - OMEGA**2), 0.0], xtol=1e-14)


def _harmonics(u, orders=(1, 3)):
    period = 2 * np.pi / OMEGA
    t = np.linspace(0.0, period, 257)[:-1]
    x = integrate(first_order_field(oscillator()), u, [OMEGA, F], (0.0, period), t_eval=t).state[0]
    return [2 * np.mean(x * np.exp(-1j * m * OMEGA * t)) for m in orders]


def test_duffing_orbit_agrees_with_harmonic_balance_at_small_amplitude():
    orbit = shoot(ode_shooting(), [0.0, 0.0], OMEGA, F)
    first, third = _harmonics(orbit.u)
    a, b = _harmonic_balance()
    # the neglected third harmonic (1.8e-6 here) bounds the error of the one-term balance
    assert abs(first - (a - 1j * b)) < abs(third)
    # and its size is the one-term estimate alpha |X|^3 / (4 |k - 9 Omega^2|)
    assert abs(third) == pytest.approx(ALPHA * np.hypot(a, b) ** 3 / (4 * abs(K - 9 * OMEGA**2)),
                                       rel=0.01)


def test_long_simulation_converges_to_the_shooting_orbit():
    orbit = shoot(ode_shooting(), [0.0, 0.0], OMEGA, F)
    end = 120 * orbit.period  # transients decay like exp(-c t / 2) ~ 1e-14
    traj = integrate(first_order_field(oscillator()), [0.0, 0.0], [OMEGA, F], (0.0, end),
                     t_eval=[end])
    np.testing.assert_allclose(traj.final_state, orbit.u, atol=1e-9)


def test_structural_shooting_of_linear_chain_converges_to_steady_state_with_order_two(chains):
    x, v = chains.steady(1.3)
    errors = []
    for steps in (50, 100, 200):
        orbit = shoot(StructuralShooting(system=chains.linear(), steps_per_period=steps),
                      np.zeros(6), 1.3, 0.1)
        errors.append(np.max(np.abs(orbit.u - np.concatenate([x, v]))))
    np.testing.assert_allclose(np.log2(np.array(errors[:-1]) / errors[1:]), 2.0, atol=0.1)


def test_structural_monodromy_approaches_the_exact_multipliers(chains):
    system = chains.linear()
    orbit = shoot(StructuralShooting(system=system, steps_per_period=400), np.zeros(6), 1.3, 0.1)
    a = np.block([[np.zeros((3, 3)), np.eye(3)],
                  [-np.linalg.solve(system.M, system.K), -np.linalg.solve(system.M, system.C)]])
    exact = np.exp(np.linalg.eigvals(a) * orbit.period)
    np.testing.assert_allclose(np.sort(np.abs(orbit.multipliers)), np.sort(np.abs(exact)), atol=3e-5)


@pytest.fixture(scope="module")
def chain_orbit(chains):
    """The periodic orbit of the nonlinear chain at (1.3, 0.5) by variational shooting."""
    system = chains.nonlinear()
    return shoot(OdeShooting(field=first_order_field(system), p=[1.3, 0.5]), np.zeros(6), 1.3, 0.5)


@pytest.mark.parametrize("scheme", [generalized_alpha(0.8), newmark()], ids=lambda s: s.name)
def test_structural_shooting_of_nonlinear_chain_approaches_the_ode_orbit(chains, chain_orbit, scheme):
    system, reference = chains.nonlinear(), chain_orbit
    errors = [np.max(np.abs(shoot(StructuralShooting(system=system, steps_per_period=n, scheme=scheme),
                                  reference.u, 1.3, 0.5).u - reference.u)) for n in (50, 100)]
    assert np.log2(errors[0] / errors[1]) == pytest.approx(2.0, abs=0.1)


def test_failed_newton_raises_with_its_history():
    with pytest.raises(ConvergenceError) as info:
        shoot(ode_shooting(), [1.0, 1.0], OMEGA, F, max_iter=1)
    assert len(info.value.history) == 1


def test_autonomous_field_is_rejected():
    with pytest.raises(ProblemSpecError, match="forced"):
        OdeShooting(field=van_der_pol(), p=[1.0])
