"""Two-dof figures of Sect. 3.3 (homoclinic tori) and the framework chart (fig. FulltoROM).

Each example runs with ``quick=True``, writes its PNGs and gets one number right against a
reference that does not come from the example's own computation: the full system's own
periodic orbit (shooting), the saddle fixed point by Newton's method, a separate FRC-QO, or
the import system (the chart's function names).
"""

from __future__ import annotations


import numpy as np
import pytest
from tests.examples.runner import run, load


def test_framework_chart_names_only_functions_that_exist(tmp_path):
    module = load("fig_FulltoROM")
    result = run("fig_FulltoROM", tmp_path)
    assert len(result["functions"]) >= 20
    for dotted in result["functions"]:
        assert callable(module.resolve(dotted)), dotted
    with pytest.raises(ImportError):  # neither an attribute nor a submodule
        module.resolve("contcore_ssm.no_such_function")


@pytest.mark.slow  # about 65 s on 2 busy cores: FRC-PO, ROM cycles from HB1 to T_s = 1000, one full-system circle
def test_section_curves_close_in_on_the_saddle_and_the_first_is_the_full_systems_circle(tmp_path):
    result = run("fig_homo_saddle", tmp_path)
    # the saddle is an independent Newton solve of the ROM at Omega_homo (not a point of the
    # cycle run); the curves approach it monotonically as T_s grows: measured 4.3e-2, 3.5e-2,
    # 2.8e-2, 1.6e-2 and 6.0e-3 at T_s = 350 ... 1000 (curve size 1.3)
    d = result["distance_to_saddle"]
    assert np.all(np.diff(d) < 0)
    assert d[-1] < 1e-2 * result["curve_size"]
    # the full system's own invariant circle (Fourier collocation + Newton on its period map)
    # at the first sample: rotation number 0.113239 vs the ROM's 2 pi T / T_s = 0.113372
    # (1.2e-3), circle within 0.047 of the ROM curve of size 1.12 (O(3) at eps = 0.03, the
    # paper's gauge with the forced terms to eps q^2: at leading order this gauge's ROM is
    # 14 % off in rotation number, docs/fidelity.md)
    assert result["rho_full"] == pytest.approx(result["rho_rom"], rel=2e-3)
    assert result["full_circle_distance"] < 0.06 * result["first_curve_size"]
    # Omega rises towards Omega_homo, which the paper places at 0.9963 (here 0.99731)
    assert np.all(np.diff(result["Omega"]) > 0)
    assert result["Omega_homo"] == pytest.approx(0.9963, abs=2e-3)


@pytest.mark.slow  # about 45 s on 2 cores: as above, plus one full-system shooting solve
def test_saddle_orbit_b_matches_full_system_shooting(tmp_path):
    result = run("fig_saddle_period", tmp_path)
    # measured: SSM orbit B within 2.8e-3 (relative, max over t and states) of the full
    # system's periodic orbit at the same Omega, eps = 0.03, O(3), forced terms to eps q^2
    assert result["distance"] < 2e-2
    full = np.abs(result["full_multipliers"])
    rom = np.abs(result["rom_multipliers"])
    # a saddle in both models: two multipliers outside the unit circle, two inside
    assert np.sum(full > 1) == 2 and np.sum(rom > 1) == 2
    assert rom == pytest.approx(full, rel=5e-3)  # measured: within 1.4e-3


@pytest.mark.slow  # about 5 minutes on 2 busy cores: FRC-QOs from HB1 and HB2 to T_s = 1000, 2 x 160 Tinf steps
def test_tinf_curve_returns_to_eps_003_where_the_hb2_frc_qo_ends(tmp_path):
    result = run("fig_poTinf_x2", tmp_path)
    # point C two ways: the end (T_s = 1000) of the FRC-QO from HB2 at eps = 0.03, and the
    # crossing of eps = 0.03 by the fixed-period curve continued from A (HB1's end)
    crossings = result["Tinf_crossings_at_eps"]
    assert crossings.size >= 1
    omega_c = crossings[np.argmin(np.abs(crossings - result["Omega_C_from_HB2"]))]
    assert omega_c == pytest.approx(result["Omega_C_from_HB2"], abs=1e-6)  # measured 3e-8 (C at 0.995847)
    assert omega_c < result["Omega_A"] - 5e-4  # measured 5.5e-4 (A at 0.996399)
    # the arc A -> C dips below eps = 0.03 (paper: eps_crit = 0.0232; here, in the paper's gauge,
    # 0.023226 at Omega = 0.997837; 0.023246 at T_s = 5000)
    assert 0.02 < result["eps_crit"] < 0.03
