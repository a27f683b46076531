"""SSM predictions of the two-dof FRC-PO against the full system continued by forced collocation.

The reduced model's SN and HB points (fixed points of the ROM; paper Fig. ep_x1_X2) must match
the folds and Neimark-Sacker points of the full system's periodic orbits, computed
independently of the SSM by ``contcore_po`` on ``two_dof().first_order_field()``.
"""

import numpy as np
import pytest

from contcore import Settings, Study, continuation
from contcore_oscillators.two_dof import two_dof
from contcore_po import forced_periodic_orbit
from contcore_recipes import frc_po
from contcore_ssm import reduce


def full_system_frc(eps, start, omega_range, direction, ntst=40):
    """Periodic orbits of the full first-order system from the linear response at ``start``."""
    field = two_dof(eps=eps).first_order_field()
    t = np.arange(64) * 2 * np.pi / start / 64
    amplitude = eps / (1 - start**2)
    samples = np.array([amplitude * np.cos(start * t), 0 * t, -amplitude * start * np.sin(start * t), 0 * t])
    problem = forced_periodic_orbit(field, samples, [start, eps], ntst=ntst, ncol=4)
    return continuation(problem, active=("Omega",), bounds={"Omega": omega_range},
                        settings=Settings(h0=0.01, hmax=0.5, directions=(direction,), max_steps=3000))


def rom_frc(tmp_path, eps, order, omega_range=(0.7, 1.1)):
    rom = reduce(two_dof(eps=eps), master=(0, 1), order=order, resonance=(1, 2))
    return frc_po(Study(tmp_path / f"o{order}"), rom, omega_range)


def _near(points, omega, width=0.01):
    return [p.params["Omega"] for p in points if abs(p.params["Omega"] - omega) < width]


@pytest.fixture(scope="module")
def full():
    """From Omega = 1.1 down over the right peak (SN, SN, NS, NS), and from 0.7 up to the left fold."""
    down = full_system_frc(0.01, 1.1, (0.9, 1.1), -1)
    up = full_system_frc(0.01, 0.7, (0.7, 0.97), +1)
    return {kind: down.special(kind) + up.special(kind) for kind in ("SN", "NS")}


@pytest.fixture(scope="module")
def rom3(tmp_path_factory):
    return rom_frc(tmp_path_factory.mktemp("rom"), 0.01, 3)


def test_hopf_points_of_the_rom_are_neimark_sacker_points_of_the_full_system(rom3, full):
    hb = sorted(p.params["Omega"] for p in rom3.special("HB"))
    ns = sorted(p.params["Omega"] for p in full["NS"])
    assert len(hb) == 2 and len(ns) == 2
    np.testing.assert_allclose(hb, ns, rtol=1e-3)  # measured 1.4e-4 and 4e-5


@pytest.mark.parametrize("omega", [0.958, 1.038])
def test_folds_near_the_resonance_agree(rom3, full, omega):
    (sn_rom,) = _near(rom3.special("SN"), omega)
    (sn_full,) = _near(full["SN"], omega)
    assert sn_rom == pytest.approx(sn_full, rel=1e-3)


def test_full_system_has_symmetry_breaking_branch_points():
    """x1 -> -x1 with a half-period shift maps orbits to orbits: the full FRC has BPs the ROM lacks."""
    up = full_system_frc(0.01, 0.7, (0.6, 0.97), +1)
    assert len(up.special("BP")) >= 1


@pytest.mark.slow
def test_large_amplitude_left_fold_converges_with_the_order(tmp_path):
    """Far from the resonance the 4-D SSM needs higher orders: O(3) 0.7526, O(5) 0.6758,
    O(7) 0.6382 against the full system's 0.6084 (measured)."""
    up = full_system_frc(0.01, 0.7, (0.6, 0.97), +1)
    far = min(p.params["Omega"] for p in up.special("SN"))
    errors = []
    for order in (3, 5, 7):
        rom = rom_frc(tmp_path, 0.01, order, (0.6, 1.1))
        errors.append(abs(min(p.params["Omega"] for p in rom.special("SN")) - far))
    assert errors[0] > errors[1] > errors[2]
