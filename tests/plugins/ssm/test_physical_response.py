"""Maps back to the full system: trajectories, tori, Poincare curves, amplitudes."""

import logging

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore.errors import ProblemSpecError

logger = logging.getLogger(__name__)
OMEGA, EPS = 1.03, 0.01


@pytest.fixture(scope="module")
def rom_and_fixed_point(two_dof_roms):
    rom = two_dof_roms[5]
    x = None
    for Omega in (1.0, 1.01, 1.02, OMEGA):
        x = rom.initial_fixed_point(Omega, guess=x)
    return rom, x


def test_reduced_trajectory_predicts_full_simulation(two_dof, rom_and_fixed_point):
    rom, x_star = rom_and_fixed_point
    x0 = x_star + np.array([0.03, -0.02, 0.01, 0.02])
    t = np.linspace(0.0, 40.0, 401)
    p = np.array([OMEGA, EPS])
    reduced = solve_ivp(lambda s, y: rom.cartesian.rhs(y, p), (0, t[-1]), x0, t_eval=t, rtol=1e-9, atol=1e-12)
    predicted = rom.trajectory(t, reduced.y, OMEGA)
    field = two_dof.first_order_field()
    full = solve_ivp(lambda s, z: field.rhs(z, p, s), (0, t[-1]), predicted[:, 0], t_eval=t, rtol=1e-9,
                     atol=1e-12)
    scale = np.abs(full.y[:2]).max()
    error = np.abs(full.y[:2] - predicted[:2]).max() / scale
    logger.info("ROM trajectory vs full simulation: max rel. error %.3e", error)
    assert error < 0.03


def test_torus_of_a_constant_cycle_is_the_periodic_orbit(rom_and_fixed_point):
    rom, x_star = rom_and_fixed_point
    times = np.linspace(0, 40.0, 9)
    torus = rom.torus(times, np.repeat(x_star[:, None], 9, axis=1), OMEGA)
    po = rom.periodic_orbit(x_star, OMEGA)
    assert torus.z.shape == (4, 8, 128)
    for k in range(8):
        np.testing.assert_allclose(torus.z[:, k], po.z, atol=1e-14)
    assert rom.amplitude("x1", torus) == pytest.approx(rom.amplitude("x1", po), rel=1e-14)


def test_torus_grid_follows_the_cycle_shifted_by_the_forcing_phase(rom_and_fixed_point):
    rom, x_star = rom_and_fixed_point
    Ts = 150.0

    def cycle(s):
        phase = 2 * np.pi * s / Ts
        return x_star[:, None] + 0.02 * np.array([np.cos(phase), np.sin(phase), np.sin(2 * phase), np.cos(phase)])

    s = np.linspace(0, Ts, 400, endpoint=False)
    torus = rom.torus(s, cycle(s), OMEGA, period=Ts)
    k = 37
    exact = rom.trajectory(torus.t, cycle(s[k] + torus.t), OMEGA)
    np.testing.assert_allclose(torus.z[:, k], exact, atol=1e-7)
    np.testing.assert_allclose(torus.poincare_curve, rom.poincare_points(cycle(s), OMEGA), atol=1e-12)
    start = rom.trajectory(np.zeros(1), cycle(np.zeros(1)), OMEGA)[:, 0]
    np.testing.assert_allclose(torus.initial_state, start, atol=1e-7)


def test_torus_rejects_an_open_sample_without_period(rom_and_fixed_point):
    rom, x_star = rom_and_fixed_point
    states = x_star[:, None] + 0.01 * np.random.default_rng(0).normal(size=(4, 6))
    with pytest.raises(ProblemSpecError, match="period"):
        rom.torus(np.arange(6.0), states, OMEGA)


def test_polar_and_cartesian_states_map_to_the_same_orbit(rom_and_fixed_point):
    rom, x_star = rom_and_fixed_point
    z = x_star[0::2] + 1j * x_star[1::2]
    polar = np.empty(4)
    polar[0::2], polar[1::2] = np.abs(z), np.angle(z)
    a = rom.periodic_orbit(x_star, OMEGA)
    b = rom.periodic_orbit(polar, OMEGA, coordinates="polar")
    np.testing.assert_allclose(a.z, b.z, atol=1e-14)


def test_output_amplitudes_equal_those_of_the_full_responses(rom_and_fixed_point):
    rom, x_star = rom_and_fixed_point
    po = rom.periodic_orbit(x_star, OMEGA)
    amps = rom.fixed_point_amplitudes(("x1", "x2"), x_star, OMEGA)
    for out in ("x1", "x2"):
        assert amps[out] == pytest.approx(rom.amplitude(out, po), rel=1e-13)
    s = np.linspace(0, 90.0, 50, endpoint=False)
    states = x_star[:, None] + 0.02 * np.array([np.cos(s / 15), np.sin(s / 15), np.sin(s / 15), np.cos(s / 15)])
    torus = rom.torus(s, states, OMEGA, period=30 * np.pi)
    amps = rom.torus_amplitudes(("x1", "x2"), s, states, OMEGA, period=30 * np.pi)
    for out in ("x1", "x2"):
        assert amps[out] == pytest.approx(rom.amplitude(out, torus), rel=1e-13)
