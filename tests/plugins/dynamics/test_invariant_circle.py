r"""Invariant circles of the stroboscopic map against a closed form.

The test system (``d = 4``) is a self-excited Stuart-Landau oscillator ``z = a + i b``,

    z' = s (mu - |z|^2) z + i omega z,     limit cycle |z| = sqrt(mu), attracting for s > 0,
                                            repelling for s < 0,

driving a forced, damped linear oscillator through a nonlinear coupling,

    x'' + 2 zeta x' + x = eps cos(Omega t) + gamma (exp(a) - 1).

On the cycle ``a = r cos(psi)``, ``psi = omega t + psi_0`` and ``exp(r cos psi) = I_0(r) +
2 sum_k I_k(r) cos(k psi)`` (modified Bessel functions), so the steady response is

    x = eps Re(H(Omega) e^{i Omega t}) + gamma (I_0(r) - 1) H(0) + 2 gamma sum_k I_k(r) Re(H(k omega) e^{i k psi}),
    H(w) = 1 / (1 - w^2 + 2 i zeta w).

The section ``t = 0 mod 2 pi / Omega`` of this torus is a circle on which the period map rotates
``psi`` by ``rho = omega 2 pi / Omega``; its Fourier coefficients decay like ``I_k(r)`` (all
harmonics present), so the truncation error falls with ``m``.
"""

import numpy as np
import pytest
from scipy.special import iv

from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_dynamics import OdeShooting
from contcore_dynamics.invariant_circle import (
    ShootingMap,
    StroboscopicMap,
    fit_fourier,
    invariance_error,
    invariant_circle,
)
from contcore_model.vector_field import VectorField

ZETA, GAMMA, MU, OMEGA_SL, OMEGA, EPS = 0.05, 0.1, 4.0, 0.6, 1.3, 0.2
R = np.sqrt(MU)
UNSTABLE = 0.05  # s of the repelling case: a mild rate, the perturbed guess does not blow up
RHO = np.mod(OMEGA_SL * 2 * np.pi / OMEGA, 2 * np.pi)


def make_field(s: float) -> VectorField:
    def f(t, x, p):
        omega, eps = p[0], p[1]
        xx, v, a, b = x
        g = s * (MU - a**2 - b**2)
        return np.stack([v, -xx - 2 * ZETA * v + eps * np.cos(omega * t) + GAMMA * (np.exp(a) - 1),
                         g * a - OMEGA_SL * b, g * b + OMEGA_SL * a])

    def dfdx(t, x, p):
        _, _, a, b = x
        one, zero = np.ones_like(a), np.zeros_like(a)
        g = s * (MU - a**2 - b**2)
        return np.array([[zero, one, zero, zero],
                         [-one, -2 * ZETA * one, GAMMA * np.exp(a), zero],
                         [zero, zero, g - 2 * s * a * a, -2 * s * a * b - OMEGA_SL],
                         [zero, zero, -2 * s * a * b + OMEGA_SL, g - 2 * s * b * b]])

    return VectorField(dim=4, parameters=("Omega", "eps"), f=f, dfdx=dfdx, autonomous=False,
                       period_parameter="Omega", name=f"Stuart-Landau driving an oscillator (s = {s:+g})")


def H(w):
    return 1.0 / (1.0 - w**2 + 2j * ZETA * w)


def exact_section(psi, n_terms=40):
    """``(x, v, a, b)`` of the torus' section at cycle phase ``psi`` (closed form, Bessel series)."""
    psi = np.atleast_1d(psi)
    k = np.arange(1, n_terms + 1)[:, None]
    wave = 2 * GAMMA * iv(k, R) * H(k * OMEGA_SL) * np.exp(1j * k * psi)
    x = EPS * H(OMEGA).real + GAMMA * (iv(0, R) - 1) + wave.real.sum(axis=0)
    v = (EPS * 1j * OMEGA * H(OMEGA)).real + (1j * k * OMEGA_SL * wave).real.sum(axis=0)
    return np.stack([x, v, R * np.cos(psi), R * np.sin(psi)])


def perturbed_guess(n=64):
    psi = 2 * np.pi * np.arange(n) / n
    z = exact_section(psi)
    return z * np.array([1.1, 0.9, 1.05, 1.05])[:, None] + np.array([0.02, -0.01, 0.03, 0.0])[:, None]


def strobe(s):
    return StroboscopicMap(field=make_field(s), p=[OMEGA, EPS])


def error_to_closed_form(circle):
    """Largest distance of the circle's samples to the closed form at their own cycle phase."""
    z = circle.sample(200)
    return float(np.max(np.abs(z - exact_section(np.arctan2(z[3], z[2])))))


@pytest.fixture(scope="module")
def stable_circle():
    return invariant_circle(strobe(1.0), perturbed_guess(), RHO + 0.02, n_modes=10)


def test_stable_circle_has_the_closed_form_radius_rotation_and_shape(stable_circle):
    c = stable_circle
    assert c.rho == pytest.approx(RHO, abs=1e-9)  # measured 7e-14
    assert np.hypot(*c.sample(100)[2:]) == pytest.approx(np.full(100, R), abs=1e-9)
    assert error_to_closed_form(c) < 1e-7  # measured 1.1e-9 (truncation at m = 10)
    assert c.residual_history[-1] < c.residual_history[0] * 1e-6
    assert c.Omega == OMEGA and c.eps == EPS and c.points.shape == (4, 21)


def test_unstable_circle_is_found_where_a_simulation_leaves_it():
    circle = invariant_circle(strobe(-UNSTABLE), perturbed_guess(), RHO - 0.02, n_modes=10)
    assert circle.rho == pytest.approx(RHO, abs=1e-9)
    assert error_to_closed_form(circle) < 1e-7
    # repelling (radial multiplier exp(2 s mu T) = 6.9 per period): six forcing periods from a
    # point 1e-6 off the circle leave it by orders of magnitude
    z = circle.points[:, :1] * (1 + 1e-6)
    for _ in range(6):
        z, _ = strobe(-UNSTABLE)(z)
    assert abs(np.hypot(z[2, 0], z[3, 0]) - R) > 1e-3


def test_truncation_error_falls_with_the_number_of_modes():
    errors, invariance = [], []
    for m in (2, 4, 6, 8):
        circle = invariant_circle(strobe(1.0), perturbed_guess(), RHO, n_modes=m)
        errors.append(error_to_closed_form(circle))
        invariance.append(invariance_error(strobe(1.0), circle))
    # spectral: the Bessel coefficients fall like 1/k!, each two extra modes gain > 10x;
    # measured errors 5.8e-2, 1.3e-3, 2.5e-5, 2.0e-7 and invariance 9.6e-2, 2.0e-3, 2.9e-5, 2.7e-7
    assert all(b < a / 10 for a, b in zip(errors, errors[1:])), errors
    assert all(b < a / 10 for a, b in zip(invariance, invariance[1:])), invariance


def test_ode_shooting_map_gives_the_same_circle(stable_circle):
    shooting = OdeShooting(field=make_field(1.0), p=[OMEGA, EPS])
    circle = invariant_circle(ShootingMap(shooting=shooting, Omega=OMEGA, eps=EPS), stable_circle, RHO)
    np.testing.assert_allclose(circle.coefficients, stable_circle.coefficients, atol=1e-9)
    assert circle.rho == pytest.approx(stable_circle.rho, abs=1e-10)


def test_circle_guess_is_resampled_to_other_mode_counts(stable_circle):
    coarse = invariant_circle(strobe(1.0), stable_circle, stable_circle.rho, n_modes=6)
    assert coarse.n_modes == 6 and len(coarse.residual_history) <= 4
    assert stable_circle.harmonic_amplitudes().shape == (11,)


def test_bad_inputs_raise_problem_spec_errors():
    with pytest.raises(ProblemSpecError, match="n_modes"):
        invariant_circle(strobe(1.0), perturbed_guess(), RHO)
    with pytest.raises(ProblemSpecError, match="K >= 2m"):
        invariant_circle(strobe(1.0), perturbed_guess(8), RHO, n_modes=8)
    with pytest.raises(ProblemSpecError, match="shape"):
        invariant_circle(strobe(1.0), np.zeros(4), RHO, n_modes=2)
    with pytest.raises(ProblemSpecError, match="components"):
        strobe(1.0)(np.zeros((3, 5)))
    with pytest.raises(ProblemSpecError):
        StroboscopicMap(field=make_field(1.0), p=[OMEGA])
    with pytest.raises(ProblemSpecError, match="K >= 2m"):
        fit_fourier(np.zeros((2, 3)), 2)


def test_non_convergence_raises_with_the_residual_history():
    with pytest.raises(ConvergenceError) as info:
        invariant_circle(strobe(1.0), perturbed_guess(), RHO + 0.3, n_modes=4, max_iter=1)
    assert len(info.value.history) == 2 and info.value.history[0] > 0
