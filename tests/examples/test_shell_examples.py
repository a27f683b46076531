"""Shell figures of the paper's Sect. 5.3-5.4 and Appendix C: each runs with ``quick=True``.

Every test asserts a number of the example against something the example did not compute
itself: the published mesh of the paper, a Floquet multiplier from the variational equation
integrated along a stored cycle, the period of the parent PD point, the maxima of a continued
cycle integrated over its period, the paper's Lyapunov exponent, the full system's forward run.
The shell's reduced model (O(5), 1320 DOF) costs 10-20 s and its FRC-QO 30 s, so all but the
mesh test are ``slow`` (durations measured on the shared 2-core machine).
"""

from __future__ import annotations


import numpy as np
import pytest
from tests.examples.runner import run


def test_shell_schematic_is_the_papers_mesh(tmp_path):
    """Paper Sect. 5.1: 400 elements, n = 1320 DOF; outputs at (0.25 L, 0.5 H) and (0.5 L, 0.5 H)."""
    result = run("fig_system3", tmp_path)
    assert (result["n_elements"], result["n_dof"]) == (400, 1320)
    # 10 x 20 cells: 11 x 21 nodes, the 2 x 11 on the short ends carry the supports
    assert (result["n_nodes"], result["n_supported_nodes"]) == (231, 22)
    length, width = 2.0, 1.0
    assert result["marked"]["z_out1"][:2] == pytest.approx((0.5 * width, 0.25 * length), abs=1e-12)
    assert result["marked"]["z_out2"][:2] == pytest.approx((0.5 * width, 0.5 * length), abs=1e-12)
    assert result["marked"]["load"] == result["marked"]["z_out1"]  # the load acts at z_out1


@pytest.mark.slow  # 7 minutes at load 11 (about 2 idle): ROM, FRC-QO, one PD and one SN curve (120 steps each way)
def test_pd_curve_of_tori_crosses_the_run_level_at_the_next_pd_label(tmp_path):
    """The PD curve from PD1 (continued in (Omega, eps)) comes back to eps = 0.03 at a PD point
    the FRC-QO run located by its own multiplier event (a different continuation)."""
    result = run("fig_po2SN_PD_z1", tmp_path)
    first = result["curves"]["PD"][0]
    crossings = first["crossings"]
    assert np.min(np.abs(crossings - first["Omega"])) < 1e-6  # the curve starts at its label
    others = [w for label, w in result["qo_PD"].items() if label != first["label"]]
    far = crossings[np.abs(crossings - first["Omega"]) > 1e-3]
    assert far.size >= 1
    # measured: the PD4 curve crosses at 148.950911, PD5 of the FRC-QO is at 148.950909 (1.7e-6)
    assert min(abs(w - far[0]) for w in others) < 1e-4


@pytest.mark.slow  # 4 minutes at load 11: ROM, FRC-QO, period-2 and period-4 branches (40 steps each)
def test_period2_tori_start_at_twice_the_period_of_pd5(tmp_path):
    result = run("fig_PD2po_z1", tmp_path)
    # PD5's period comes from the FRC-QO run's event location; the doubled branch is a new
    # run of cycles of doubled length (measured: 2T to 1.7e-8)
    assert result["period2_T_at_start"] == pytest.approx(2 * result["T_at_PD5"], rel=1e-5)
    assert result["period2_Omega_at_start"] == pytest.approx(result["PD5"], abs=1e-5)
    assert result["period4_T_at_start"] == pytest.approx(2 * result["T_at_period2_PD"], rel=1e-5)
    assert result["PD5"] < min(result["period2_PD"]) < result["PD6"]


def _cycle_maxima(field, x0, p, period, component):
    """Maxima of ``x[component]`` along the cycle through ``x0``, integrated over one period (DOP853)."""
    from scipy.integrate import solve_ivp

    sol = solve_ivp(lambda t, y: field.f(y, p), (0.0, period), x0, method="DOP853", rtol=1e-11, atol=1e-13,
                    dense_output=True)
    q = sol.sol(np.linspace(0.0, period, 40001))[component]
    return q[1:-1][(q[1:-1] > q[:-2]) & (q[1:-1] > q[2:])]


@pytest.mark.slow  # 6 minutes at load 11: the diagram (6 values, 500 s of ROM time each) and the Period2 branch
def test_period2_window_of_the_attractor_diagram_has_the_continued_cycles_maxima(tmp_path):
    """Simulated attractor (transient from the previous value's attractor) against continuation:
    the Period2 branch from PD5, with a UZ point at the diagram's Omega, integrated over its period."""
    import attrs

    from contcore.study import Study
    from contcore_po import doubled_cycles
    from contcore_recipes import frc_po, frc_qo
    from contcore_recipes.cascade import CASCADE_SETTINGS
    from contcore_shell import shell
    from contcore_ssm import reduce

    result = run("fig_bif_chaos_ex3", tmp_path)
    omega = result["period2_omega"]
    (simulated,) = result["points"][round(omega, 8)]
    rom = reduce(shell(), master=(0, 1), order=5, resonance=(1, 2))
    study = Study(tmp_path / "period2_study")
    frc_po(study, rom, (144.0, 153.0), outputs=("z_out1",))
    pd5 = frc_qo(study, rom, "frc_po", outputs=("z_out1",)).special("PD")[4]
    start = doubled_cycles(rom.cartesian, pd5, amplitude=1e-3, parent=("frc_qo", pd5.label))
    branch = study.run("period2", start.problem, bounds={"Omega": (144.0, 153.0)},
                       settings=attrs.evolve(CASCADE_SETTINGS, max_steps=40), uz={"Omega": [omega]},
                       **start.study_arguments(("Omega", "T")))
    uz = [p for p in branch.special_points if p.kind == "UZ"][0]
    assert uz.params["Omega"] == pytest.approx(omega, abs=1e-9)
    assert branch.column("n_unstable")[uz.index] == 0  # a stable Period2 torus
    field = rom.cartesian
    expected = _cycle_maxima(field, np.asarray(uz.u[: field.dim]), np.array([omega, uz.params["eps"]]),
                             uz.params["T"], component=1)
    distance = np.abs(simulated[:, None] - expected[None, :])
    # every recorded maximum is one of the cycle's, and every one of the cycle's is recorded;
    # measured: 4 maxima, both ways within 1.1e-8
    assert np.max(np.min(distance, axis=1)) < 1e-5
    assert np.max(np.min(distance, axis=0)) < 1e-5


@pytest.fixture(scope="module")
def chaos_z1(tmp_path_factory):
    return run("fig_chaos_z1", tmp_path_factory.mktemp("chaos_z1"))


@pytest.mark.slow  # 4.5 minutes at load 11: ROM, 1000 s of variational equations, 3 periods of the full model
def test_full_shell_returns_land_on_the_predicted_chaotic_attractor(chaos_z1):
    """The full model, started on the ROM's section, returns onto the ROM's section cloud."""
    gaps = chaos_z1["full_gap_to_rom_cloud"]
    assert gaps[0] < 1e-12  # the start is a point of the cloud
    # measured: 5.2e-4 of the cloud's diameter (0.90 mm) after 3 periods
    assert gaps.max() < 0.02
    assert chaos_z1["lyapunov"] > 0.0


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=(
    "this O(5) ROM's attractor at Omega = 149.41 has a maximum exponent of 0.019-0.021 1/s (the "
    "example's full run, 4000 s: 0.0192, spread 0.004 over its last half; quick 1000 s: 0.0146), "
    "2.6-2.8x below the paper's 0.0534; "
    "its cascade sits about 1e-3 rad/s above the paper's (period-4 branch from 149.4042, paper "
    "D = 149.403 already period-4), so 149.41 is nearer the onset of chaos here"))
def test_lyapunov_of_the_chaotic_attractor_is_the_papers(chaos_z1):
    # tolerance 30 %: the spread of the running estimate over a 1000 s quick average
    assert chaos_z1["lyapunov"] == pytest.approx(0.0534, rel=0.3)


@pytest.mark.slow  # 6 minutes at load 11: ROM, FRC-QO, cascade (40 steps), 4 tori x 3 periods of the full model
def test_full_shell_returns_stay_on_the_predicted_torus_sections(tmp_path):
    """The full 1320-DOF model, marched from each predicted torus A-D, returns onto its predicted
    section curve (distance relative to the curve's diameter in the output plane)."""
    result = run("fig_verify_QO_z1z2", tmp_path)
    tori = result["tori"]
    assert all(t["n_unstable"] == 0 for t in tori.values())
    assert tori["C"]["T"] == pytest.approx(2 * result["T_at_PD5"], rel=0.2)  # a Period2 torus
    # measured after 3 periods: A 1.6e-4, B 1.2e-3, C 8.8e-4, D 8.8e-4 (after 40 periods:
    # 6.9e-3, 9.9e-3, 7.1e-3, 5.2e-3; torus A stays within 1.3e-2 over 163, docs/problems/shell.md)
    for name, torus in tori.items():
        assert torus["off_curve"] < 5e-3, name
