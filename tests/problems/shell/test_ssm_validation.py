"""The SSM O(5) predictions of the shell against its full 1320-DOF model (paper Appendix C).

* Periodic orbits: at seven frequencies across [144, 153], on both sides of both peaks (upper
  branches at 146.5 and 152, the unstable orbit at 149 between HB1 and HB2), the ROM's orbit
  starts a matrix-free Newton-Krylov shooting of the full model (Newmark, 500 steps per period,
  residual 1e-8); the amplitude pair ``(||z_out1||, ||z_out2||)`` of the two must agree.
  Measured distance over the amplitude (table in docs/problems/shell.md): 1.0e-3, 5.3e-4,
  5.2e-4, 3.4e-3, 1.2e-3, 1.6e-3, 1.7e-3 at 144, 146.5, 148, 149, 150.5, 152, 153.
* Torus A (Omega = 149, eps = 0.03): the ROM's stable limit cycle (slow period 5.4696 s, 130
  forcing periods) predicts a closed curve on the section ``t = 0 mod T``; the full model
  started on it (generalized-alpha, 500 steps per period, 163 periods) returns to the section
  on that curve. Measured in the plane ``(z_out1, z_out2, z_out1'/Omega, z_out2'/Omega)``,
  relative to the curve's diameter (1.086 mm): returns at most 1.33e-2 off the curve (0.36e-2
  over the first 20 periods, then bounded near 1.1e-2 to 1.3e-2: no drift), Hausdorff
  distance 2.76e-2, which is bounded by the spacing of successive returns (3.0e-2).
* The full system started on the ROM's periodic orbit at 149 stays on it for ten periods
  (amplitudes and return within 1 %; measured 0.2 %, 0.12 %, 0.15 %).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore.study import Study
from contcore_dynamics.krylov_shooting import shoot_krylov
from contcore_dynamics.structural_integration import integrate_mechanical
from contcore_dynamics.torus_reference import curve_distance, output_plane, stroboscopic_march
from contcore_recipes import frc_po
from contcore_shell.shell_model import shell
from contcore_ssm import reduce

OMEGA = 149.0
OUTPUTS = ("z_out1", "z_out2")
# (Omega, which fixed point where the FRC-PO has several: the smallest or largest amplitude)
FRC_POINTS = [(144.0, "low"), (146.5, "high"), (148.0, "low"), (149.0, "low"), (150.5, "low"),
              (152.0, "high"), (153.0, "low")]


@pytest.fixture(scope="module")
def paper_rom(paper_system):
    return reduce(paper_system, master=(0, 1), order=5, resonance=(1, 2))


@pytest.fixture(scope="module")
def frc_branch(paper_rom, tmp_path_factory):
    study = Study(tmp_path_factory.mktemp("shell_frc"))
    return frc_po(study, paper_rom, (144.0, 153.0), outputs=OUTPUTS)


def _amplitude_distance(rom, orbit_rom, orbit_full) -> float:
    """``|(a1, a2)_ROM - (a1, a2)_full| / |(a1, a2)_full|`` of the two outputs' amplitudes."""
    predicted = np.array([rom.amplitude(name, orbit_rom) for name in OUTPUTS])
    computed = np.array([orbit_full.amplitude(name) for name in OUTPUTS])
    return float(np.linalg.norm(predicted - computed) / np.linalg.norm(computed))


def _fixed_point_on_branch(rom, branch, Omega, which):
    omega = branch.column("Omega")
    amplitude = branch.column("amp.z_out1")
    near = np.flatnonzero(np.abs(omega - Omega) < 0.05)
    k = near[np.argmax(amplitude[near])] if which == "high" else near[np.argmin(amplitude[near])]
    return rom.initial_fixed_point(Omega, guess=branch.solutions[k][: rom.cartesian.dim])


def test_coarse_shell_orbit_agrees_with_shooting():
    """240-DOF mesh (modes 149.3, 302.5 rad/s), below resonance; measured 3.8e-3."""
    system = shell(n_width=4, n_length=8)
    rom = reduce(system, master=(0, 1), order=5, resonance=(1, 2))
    predicted = rom.periodic_orbit(rom.initial_fixed_point(146.0), 146.0, n_samples=801)
    orbit = shoot_krylov(system, predicted.initial_state, 146.0, steps_per_period=200)
    assert _amplitude_distance(rom, predicted, orbit) < 1e-2


@pytest.mark.slow
@pytest.mark.parametrize("Omega, which", FRC_POINTS)
def test_frc_po_agrees_with_full_system_shooting(paper_system, paper_rom, frc_branch, Omega, which):
    x = _fixed_point_on_branch(paper_rom, frc_branch, Omega, which)
    predicted = paper_rom.periodic_orbit(x, Omega, n_samples=1001)
    orbit = shoot_krylov(paper_system, predicted.initial_state, Omega, steps_per_period=500)
    assert _amplitude_distance(paper_rom, predicted, orbit) < 1e-2


def _stable_rom_cycle(rom, Omega):
    """One period of the ROM's attracting cycle near the unstable fixed point at ``Omega``.

    The trajectory from the perturbed fixed point settles on the cycle (torus A); its period
    comes from successive upward crossings of the cycle's mean in the first coordinate.
    """
    p = np.array([Omega, rom.eps])
    x = rom.initial_fixed_point(Omega)
    sol = solve_ivp(lambda t, y: rom.cartesian.rhs(y, p), (0.0, 300.0), x * (1 + 1e-3), method="DOP853",
                    rtol=1e-10, atol=1e-12, dense_output=True)
    t = np.linspace(200.0, 300.0, 100_001)
    c = sol.sol(t)[0]
    c = c - c.mean()
    up = np.flatnonzero((c[:-1] < 0) & (c[1:] >= 0))
    crossings = t[up] - c[up] * (t[up + 1] - t[up]) / (c[up + 1] - c[up])
    periods = np.diff(crossings)
    assert np.ptp(periods) < 1e-6 * periods.mean()  # settled on a cycle, not a transient
    start, period = crossings[-2], periods[-1]
    return sol.sol(np.linspace(start, start + period, 2000, endpoint=False)), period


@pytest.mark.slow
def test_torus_a_agrees_with_full_system_stroboscopic_points(paper_system, paper_rom):
    cycle, slow_period = _stable_rom_cycle(paper_rom, OMEGA)
    curve = paper_rom.poincare_points(cycle, OMEGA)
    n_periods = int(np.ceil(1.25 * slow_period * OMEGA / (2 * np.pi)))
    returns = stroboscopic_march(paper_system, curve[:, 0], OMEGA, n_periods, steps_per_period=500)
    distance = curve_distance(output_plane(paper_system, curve, OUTPUTS, OMEGA),
                              output_plane(paper_system, returns, OUTPUTS, OMEGA))
    assert distance.off_curve < 2.5e-2 * distance.diameter
    assert distance.relative < 4e-2


@pytest.mark.slow
def test_full_system_stays_on_the_ssm_periodic_orbit(paper_system, paper_rom):
    orbit = paper_rom.periodic_orbit(paper_rom.initial_fixed_point(OMEGA), OMEGA, n_samples=500)
    u0 = orbit.initial_state
    n = paper_system.n
    trajectory = integrate_mechanical(paper_system, u0[:n], u0[n:], Omega=OMEGA, n_periods=10,
                                      steps_per_period=500)
    assert trajectory.success
    last_period = trajectory.state[:n, -501:]
    for name in OUTPUTS:
        full = np.abs(last_period[paper_system.outputs[name]]).max()
        assert full == pytest.approx(paper_rom.amplitude(name, orbit), rel=1e-2)
    returned = np.linalg.norm(trajectory.state[:, -1] - u0) / np.linalg.norm(u0)
    assert returned < 1e-2
