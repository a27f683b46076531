"""SSM reduced model against independent computations on the full system.

* linear system: the SSM map of the reduced fixed point is the exact steady-state forced response;
* two-DOF 1:2 system (paper eq. system1): periodic-orbit amplitudes from ROM fixed points vs periodic
  orbits of the full equations found by shooting (solve_ivp + Newton on x(T) - x(0)).
"""

import logging

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore_ssm import reduce

logger = logging.getLogger(__name__)


def test_leading_order_forced_part_reproduces_linear_response(two_dof_factory):
    system = two_dof_factory(b1=0.0, b2=0.0, f2=0.4)
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2))
    assert rom.modal_force[0] == pytest.approx(-0.3535545j, abs=1e-7)  # spec §3 (gauge of §1.2)
    for Omega in (0.9, 1.0, 1.07):
        po = rom.periodic_orbit(rom.initial_fixed_point(Omega), Omega)
        # exact: x(t) = Re(X e^{i Omega t}) with (K - Omega^2 M + i Omega C) X = eps f
        H = np.diag([1.0, 4.0]) - Omega**2 * np.eye(2) + 1j * Omega * np.diag([0.005, 0.01])
        X = np.linalg.solve(H, 0.01 * np.array([1.0, 0.4]))
        exact = (X[:, None] * np.exp(1j * Omega * po.t)).real
        np.testing.assert_allclose(po.z[:2], exact, atol=1e-14 * 0 + 1e-12 * np.abs(X).max())


def test_forced_response_coefficient_at_resonance(two_dof_roms):
    x0 = two_dof_roms[3].forced_response_coefficient(1.0)
    np.testing.assert_allclose(x0, [0.12500039 + 0.00015625j, 0, -0.00015625 - 0.12500039j, 0], atol=1e-8)


def _shoot(field, z0, Omega, eps, tol=1e-11):
    """Periodic orbit of the forced full system: Newton on z(T) - z(0) with variational equations."""
    T, p, d = 2 * np.pi / Omega, np.array([Omega, eps]), z0.size

    def rhs(t, y):
        z, Phi = y[:d], y[d:].reshape(d, d)
        return np.concatenate([field.rhs(z, p, t), (field.jacobian_x(z, p, t) @ Phi).ravel()])

    for _ in range(15):
        sol = solve_ivp(rhs, (0, T), np.concatenate([z0, np.eye(d).ravel()]), method="DOP853",
                        rtol=1e-12, atol=1e-14)
        residual = sol.y[:d, -1] - z0
        if np.linalg.norm(residual) < tol:
            break
        z0 = z0 - np.linalg.solve(sol.y[d:, -1].reshape(d, d) - np.eye(d), residual)
    else:
        raise AssertionError(f"shooting did not converge at Omega = {Omega}")
    t = np.linspace(0, T, 513)
    orbit = solve_ivp(lambda s, z: field.rhs(z, p, s), (0, T), z0, method="DOP853", rtol=1e-12,
                      atol=1e-14, t_eval=t)
    return np.max(np.abs(orbit.y[:2]), axis=1)


# stable periodic orbits of the eps = 0.01 FRC on the large-amplitude branch right of HB2, reached by
# Newton steps of 0.01 from the (unstable) fixed point at Omega = 1
PATH = (1.0, 1.01, 1.02, 1.03)
OMEGAS = (1.01, 1.02, 1.03)


def test_rom_amplitudes_converge_to_full_system_periodic_orbits(two_dof, two_dof_roms):
    field = two_dof.first_order_field()
    errors = {}
    guesses = {q: None for q in two_dof_roms}
    for Omega in PATH:
        reference = None
        for q, rom in two_dof_roms.items():
            x = rom.initial_fixed_point(Omega, guess=guesses[q])
            guesses[q] = x
            if Omega not in OMEGAS:
                continue
            assert np.all(np.linalg.eigvals(rom.cartesian.jacobian_x(x, [Omega, 0.01])).real < 0)
            po = rom.periodic_orbit(x, Omega, n_samples=513)
            if reference is None:
                reference = _shoot(field, po.initial_state, Omega, 0.01)
            amp = np.array([rom.amplitude("x1", po), rom.amplitude("x2", po)])
            errors[Omega, q] = np.abs(amp - reference) / reference
            logger.info("Omega %.3f O(%d): rel. errors x1 %.3e x2 %.3e", Omega, q, *errors[Omega, q])
    for Omega in OMEGAS:
        assert np.all(errors[Omega, 7] <= errors[Omega, 5]) and np.all(errors[Omega, 5] < errors[Omega, 3])
    # the floor left at O(5)-O(7) is the leading-order non-autonomous truncation (spec §8.7)
    assert max(np.max(errors[Omega, 7]) for Omega in OMEGAS) < 0.02


@pytest.fixture(scope="module")
def amplitudes_at_1_02(two_dof):
    """O(5) amplitudes (max|x1|, max|x2|) at Omega = 1.02 (branch above) per (gauge, forcing order),
    and the full system's by shooting."""
    amplitudes = {}
    for gauge in ("ssmtool", "normal-form"):
        for k in (0, 2):
            rom = reduce(two_dof, master=(0, 1), order=5, resonance=(1, 2), gauge=gauge, forcing_order=k)
            x = None
            for Omega in (1.0, 1.01, 1.02):
                x = rom.initial_fixed_point(Omega, guess=x)
            po = rom.periodic_orbit(x, 1.02, n_samples=513)
            amplitudes[gauge, k] = np.array([rom.amplitude("x1", po), rom.amplitude("x2", po)])
    amplitudes["full"] = _shoot(two_dof.first_order_field(), po.initial_state, 1.02, 0.01)
    return amplitudes


@pytest.mark.parametrize("gauge", ["ssmtool", "normal-form"])
def test_forced_terms_remove_the_leading_order_amplitude_floor(amplitudes_at_1_02, gauge):
    # ~1 % error at leading order (the paper's truncation), far less with the eps q^2 terms (measured
    # at Omega = 1.02: 9.0e-3 / 3.0e-5 ssmtool, 1.19e-2 / 2.9e-5 normal-form; docs/fidelity.md)
    full = amplitudes_at_1_02["full"]
    errors = {k: np.max(np.abs(amplitudes_at_1_02[gauge, k] - full) / full) for k in (0, 2)}
    logger.info("O(5), %s: largest relative amplitude error %.3e (k = 0), %.3e (k = 2)", gauge, errors[0], errors[2])
    assert errors[0] > 5e-3
    assert errors[2] < 2e-4


def test_gauges_agree_once_the_forced_terms_are_raised(amplitudes_at_1_02):
    """Issue 14: the gauges' reduced models differ by O(eps |q|) terms that the leading-order forcing
    leaves out of both; with the eps q^2 terms their predictions agree to the new truncation."""
    def gap(k):
        a, b = amplitudes_at_1_02["ssmtool", k], amplitudes_at_1_02["normal-form", k]
        return np.max(np.abs(a - b) / np.abs(b))

    # measured: 2.8e-3 at k = 0, 2.2e-5 at k = 2 (x1; x2 1.5e-4 and 4e-7)
    assert gap(0) > 1e-3
    assert gap(2) < 1e-2 * gap(0)
    # and the gap left is below the models' distance to the full system (measured 3.0e-5)
    full = amplitudes_at_1_02["full"]
    assert gap(2) < np.max(np.abs(amplitudes_at_1_02["ssmtool", 2] - full) / full)
