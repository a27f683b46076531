"""Every example script runs with ``quick=True``, writes its PNGs, and gets one number right.

The reference values are independent of the example's own computation: full-system forced
collocation (state of the project, two-dof at eps = 0.01: NS at Omega = 0.987743 and
1.009667), the paper's published Lyapunov exponent (0.001 at Omega = 1.0027), and the full
system integrated from the SSM prediction.
"""

from __future__ import annotations


import numpy as np
import pytest
from tests.examples.runner import EXAMPLES, run

FULL_NS_TWO_DOF = (0.987743, 1.009667)  # full-system collocation, Neimark-Sacker points


#: every \label{fig:...} of the paper and its script (`&`, `-`, spaces -> `_`)
PAPER_FIGURES = {
    "FulltoROM": "fig_FulltoROM", "ep_x1_X2": "fig_ep_x1_X2", "HB2po_x1": "fig_HB2po_x1",
    "po2PD_x1": "fig_po2PD_x1", "homo_x1": "fig_homo_x1", "homo_saddle": "fig_homo_saddle",
    "saddle&period": "fig_saddle_period", "poTinf_x2": "fig_poTinf_x2", "L3_x2": "fig_L3_x2",
    "bif-chaos-ex1": "fig_bif_chaos_ex1", "chaos_x2": "fig_chaos_x2", "beam": "fig_beam",
    "ep_q1_q2": "fig_ep_q1_q2", "HB2po_q1_q2": "fig_HB2po_q1_q2", "isola_q2&L3": "fig_isola_q2_L3",
    "chaos&isola": "fig_chaos_isola", "bif-chaos-ex2": "fig_bif_chaos_ex2", "isolapo2SN": "fig_isolapo2SN",
    "isolapo2SN_3D": "fig_isolapo2SN_3D", "system3": "fig_system3", "ep_z1_z2": "fig_ep_z1_z2",
    "HB2po_z1_z2": "fig_HB2po_z1_z2", "po2SN&PD_z1": "fig_po2SN_PD_z1", "PD2po_z1": "fig_PD2po_z1",
    "bif-chaos-ex3": "fig_bif_chaos_ex3", "chaos_z1": "fig_chaos_z1", "verify_L2_stable": "fig_verify_L2_stable",
    "PSD-qusia": "fig_PSD_qusia", "verify PO_q1q2": "fig_verify_PO_q1q2", "verify QO_q1q2": "fig_verify_QO_q1q2",
    "verify Tor_q1q2": "fig_verify_Tor_q1q2", "verify stability_q1q2": "fig_verify_stability_q1q2",
    "verify L2&3 of system2": "fig_verify_L2_3_system2", "lyapuv-ex2-chaos": "fig_lyapuv_ex2_chaos",
    "verify PO_z1z2": "fig_verify_PO_z1z2", "verify QO-z1z2": "fig_verify_QO_z1z2",
}


def test_every_paper_figure_has_an_example():
    assert len(PAPER_FIGURES) == 36
    missing = [label for label, script in PAPER_FIGURES.items() if not (EXAMPLES / f"{script}.py").is_file()]
    assert not missing
    assert len(list(EXAMPLES.glob("fig_*.py"))) == len(PAPER_FIGURES)


def test_every_example_has_main_and_a_command_line():
    for script in sorted(EXAMPLES.glob("fig_*.py")):
        text = script.read_text()
        assert "def main(out_dir, quick: bool = False)" in text, script.name
        assert "--quick" in text and "--out" in text, script.name


def test_frc_po_two_dof_hopf_points_are_the_full_systems_neimark_sacker_points(tmp_path):
    result = run("fig_ep_x1_X2", tmp_path)
    assert len(result["SN"]) == 4
    # O(3) SSM truncation error of the HB frequencies measured at 1.4e-4 and 4e-5
    np.testing.assert_allclose(result["HB"], FULL_NS_TWO_DOF, atol=2e-4)


def test_frc_qo_two_dof_starts_at_the_full_systems_first_neimark_sacker_point(tmp_path):
    result = run("fig_HB2po_x1", tmp_path)
    assert result["qo_start"] == pytest.approx(FULL_NS_TWO_DOF[0], abs=2e-4)
    # the first fold of the tori comes ~40 steps after HB1, before the quick run stops
    assert len(result["SN"]) >= 1


def test_frc_po_beam_has_four_folds_and_two_hopf_points_in_the_paper_window(tmp_path):
    result = run("fig_ep_q1_q2", tmp_path)
    assert len(result["SN"]) == 4 and len(result["HB"]) == 2
    # paper Fig. HB2po_q1_q2 shows both HB points inside [39.44, 39.52]
    assert all(39.44 < w < 39.52 for w in result["HB"])


def test_frc_qo_beam_starts_at_hb1(tmp_path):
    result = run("fig_HB2po_q1_q2", tmp_path)
    assert result["qo_start"] == pytest.approx(result["HB"][0], abs=1e-5)
    assert len(result["PD"]) >= 1


def test_chaos_two_dof_has_the_published_lyapunov_exponent_and_the_full_systems_section(tmp_path):
    result = run("fig_chaos_x2", tmp_path)
    # paper: 0.001; the quick average is short (spread of its running estimate ~7e-4)
    assert 5e-4 < result["lyapunov"] < 2e-3
    rom, full = result["rom_points"], result["full_points"]
    for row in (1, 3):  # x2 and x2' on the section: the attractors cover the same box
        np.testing.assert_allclose([full[row].min(), full[row].max()],
                                   [rom[row].min(), rom[row].max()], atol=0.05)


@pytest.mark.slow
def test_attractor_diagram_two_dof_has_a_cycle_past_pd10_and_chaos_inside(tmp_path):
    counts = run("fig_bif_chaos_ex1", tmp_path)["n_distinct"]
    omegas = sorted(counts)
    # Omega = 1.0032 lies past PD10 (1.00303) where the main FRC-QO is stable (period 1):
    # its cycle has two local maxima of Re z1
    assert max(counts[omegas[-1]]) <= 2
    # Omega = 1.00266 is in the chaotic window of the paper (1.0027)
    assert min(counts[omegas[2]]) >= 8


@pytest.mark.slow
def test_attractor_diagram_beam_is_chaotic_where_the_paper_finds_a_strange_attractor(tmp_path):
    first, second = run("fig_bif_chaos_ex2", tmp_path)["n_distinct"]
    omegas = sorted(second)
    # paper: a chaotic attractor at Omega = 39.4834 (sample 39.48325 here)
    assert min(second[omegas[2]]) >= 8
    # 39.482 is below the second cascade: a period-1 cycle of the ROM
    assert max(second[omegas[0]]) <= 3
    assert len(first) == 5


def test_homoclinic_example_first_cycles_have_the_hopf_period(tmp_path):
    from contcore_oscillators.two_dof import two_dof
    from contcore_ssm import reduce

    result = run("fig_homo_x1", tmp_path)
    assert len(result["HB"]) == 2
    rom = reduce(two_dof(eps=0.03), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    for omega, x, period in zip(result["HB"], result["hb_states"], result["start_T"]):
        eigenvalues = np.linalg.eigvals(rom.cartesian.jacobian_x(x, np.array([omega, 0.03])))
        hopf = eigenvalues[np.argmin(np.abs(eigenvalues.real))]
        # a cycle of amplitude 1e-3 has the period 2 pi / Im(lambda) of the linearisation up to O(1e-6)
        assert period == pytest.approx(2 * np.pi / abs(hopf.imag), rel=1e-4)


@pytest.mark.slow
def test_cascade_example_finds_the_papers_period2_doublings(tmp_path):
    result = run("fig_L3_x2", tmp_path)
    # paper Sect. 3.3: two PD points on the Period2 branch near Omega = 1.0025 and 1.003
    pds = sorted(set(np.round(result["period2_PD"], 6)))  # the branch passes each PD twice
    assert len(pds) >= 2
    np.testing.assert_allclose(pds[:2], [1.0025, 1.003], atol=3e-4)
    # the doubled cycle starts at twice the period of the PD9 cycle
    assert result["period2_T_at_start"] == pytest.approx(2 * result["T_at_PD9"], rel=1e-3)


@pytest.mark.slow
def test_bifurcation_curves_example_keeps_the_critical_multiplier_along_the_curves(tmp_path):
    result = run("fig_po2PD_x1", tmp_path)
    for kind in ("PD", "SN"):
        assert result["start_omega"][kind] == pytest.approx(result["qo_omega"][kind], abs=1e-6)
        # the multiplier -1 (PD) or the second +1 (SN), recomputed by Floquet analysis of
        # each point of the curve, stays where the curve's defining equations put it
        assert len(result["critical_error"][kind]) == 2 and max(result["critical_error"][kind]) < 1e-6
        assert all(e < 0.01 for e in result["min_eps"][kind])
