"""Beam verification figures of the paper's Appendix B: each runs with ``quick=True``, writes its
PNGs, and one number is checked against the full Galerkin model, computed without the SSM:
forced collocation (folds and Neimark-Sacker points), invariant circles of the full
period-2 pi / Omega map (:mod:`contcore_dynamics.invariant_circle`), full-system simulation.
"""

from __future__ import annotations


import pytest
from tests.examples.runner import run


def test_rom_sn_and_hb_points_are_full_system_folds_and_ns_points(tmp_path):
    result = run("fig_verify_PO_q1q2", tmp_path)
    assert len(result["SN"]) == 4 and len(result["HB"]) == 2
    # measured 1.1e-5, 1.2e-6, 1.3e-6, 1.4e-5 (SN) and 1.0e-7, 8.3e-8 (HB)
    assert max(result["SN_distance"] + result["HB_distance"]) < 1e-4


def test_frc_qo_amplitudes_are_those_of_the_full_systems_invariant_tori(tmp_path):
    result = run("fig_verify_QO_q1q2", tmp_path)
    assert len(result["Omega"]) == 3
    difference = max(d.max() for d in result["relative_difference"].values())
    assert difference < 5e-3  # measured 1.95e-3 (q2 at Omega = 39.45651)


@pytest.mark.slow  # 50 s alone, 150 s on a loaded 2-core machine: FRC-QO up to H, two circles (m = 16)
def test_sections_of_tori_g_and_h_lie_on_the_full_invariant_circles(tmp_path):
    result = run("fig_verify_Tor_q1q2", tmp_path)
    for name, measured in (("G", 8.8e-4), ("H", 1.2e-3)):
        assert result[name]["max_distance"] < 5e-3, (name, measured)
    assert result["G"]["rho_full"] == pytest.approx(result["G"]["rho_rom"], rel=1e-3)  # measured 7.6e-5


@pytest.mark.slow  # 1.5 min alone, 3.6 min loaded: FRC-QO up to H, 1000 full-system periods per torus
def test_full_trajectories_leave_torus_g_and_stay_on_torus_h(tmp_path):
    result = run("fig_verify_stability_q1q2", tmp_path)
    g, h = result["G"]["distance"], result["H"]["distance"]
    # distance to the full invariant circle / diameter: G 2.3e-4 (first 10 periods) -> 8.8e-3
    # (last 100; ROM multiplier 27 per T_s = 135, i.e. per 850 periods); H stays below 1.3e-3
    assert g[-100:].max() > 10 * g[:10].max()
    assert h.max() < 5e-3


@pytest.mark.slow  # 4 min alone, 6.4 min loaded: FRC-QO past PD11, two PD cascades, 4 x 300 periods
def test_period2_and_period4_sections_match_full_simulations(tmp_path):
    result = run("fig_verify_L2_3_system2", tmp_path)
    assert all(name in result for name in "ABCD")
    # largest distance of the full stroboscopic points to the ROM curve / its diameter: measured
    # 2.6e-3 (A), 6.1e-3 (B), 3.2e-3 (C), 6.3e-3 (D); full mode (one slow period each) 4.7e-3 to 8.8e-3
    assert max(result[name]["distance"].max() for name in "ABCD") < 2e-2
