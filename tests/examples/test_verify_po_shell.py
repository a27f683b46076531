"""Fig. verify PO_z1z2: the shell's SSM FRC-PO against the full model's stored HB and shooting runs."""

import logging

import attrs
import numpy as np
import pytest

from contcore import Settings, Study
from contcore.errors import ProblemSpecError, StorageError
from contcore_hb import frc_po_hb
from contcore_oscillators.two_dof import two_dof
from contcore_recipes.frc import PO_SETTINGS, frc_po
from contcore_ssm import reduce
from tests.examples.runner import load, run

#: A window of the two-dof system (eps = 0.01) holding the ROM's two HB points (0.98788, 1.00963),
#: the full system's NS pair: its FRC-PO by the ROM and by HB takes about a second.
WINDOW = (0.97, 1.02)


@pytest.fixture(scope="module")
def system():
    """The two-dof system with the figure's output names."""
    return attrs.evolve(two_dof(), outputs={"z_out1": 0, "z_out2": 1})


@pytest.fixture(scope="module")
def stored(system, tmp_path_factory):
    """``(rom run, hb run)`` folders: the O(3) ROM's FRC-PO and HB (H = 3) in two studies."""
    folder = tmp_path_factory.mktemp("verify_po")
    frc_po(Study(folder / "rom"), reduce(system, master=(0, 1), order=3, resonance=(1, 2)), WINDOW,
           settings=PO_SETTINGS, name="frc_po", outputs=("z_out1", "z_out2"))
    (hb,) = frc_po_hb(Study(folder / "hb"), system, WINDOW, harmonics=3, ends=("lo",),
                      settings=Settings(h0=0.01, hmin=1e-8, hmax=0.1, max_steps=200))
    return folder / "rom" / "frc_po", folder / "hb" / hb


def _markers(ax, gid):
    """``(k, 2)``: ``(x, y)`` of every point drawn with ``gid``, sorted by ``x``."""
    lines = [ln for ln in ax.get_lines() if ln.get_gid() == gid]
    return np.array(sorted((float(x), float(y)) for ln in lines for x, y in zip(ln.get_xdata(), ln.get_ydata())))


def _stored(path, kind, output):
    """``(k, 2)``: ``(Omega, amp.<output>)`` of the stored special points of ``kind``, sorted by ``Omega``."""
    branch = Study(path.parent).load(path.name)
    amp = branch.column(f"amp.{output}")
    return np.array(sorted((p.params["Omega"], float(amp[p.index])) for p in branch.special_points if p.kind == kind))


def test_figure_from_a_stored_hb_run_marks_its_ns_points_and_names_the_missing_shooting(stored, tmp_path, caplog):
    """Only the HB run given: both PNGs are drawn; each NS of the HB run and each HB of the ROM is
    a marker at its stored (Omega, amplitude); H is read off the run's unknowns; the title and
    the log say that the shooting run is missing."""
    rom, hb = stored
    module = load("fig_verify_PO_z1z2")
    with caplog.at_level(logging.INFO, logger="fig_verify_PO_z1z2"):
        result = module.figure(tmp_path, rom, hb=hb, dofs=2)
    assert [p.name for p in result["figures"]] == ["verify_PO_z1z2_z_out1.png", "verify_PO_z1z2_z_out2.png"]
    assert all(p.stat().st_size > 1000 for p in result["figures"])
    assert result["missing"] == ["shooting"]
    assert result["titles"] == ["FRC-PO of the shell: SSM O(3) vs the full system by\nharmonic balance (H = 3)\n"
                                "(no shooting run given)"]
    assert "no shooting run given" in caplog.text and f"figure source hb: {hb}" in caplog.text
    for output in ("z_out1", "z_out2"):
        ax = module.axes(result["rom"], result["full"], result["missing"], output)
        assert len(_stored(hb, "NS", output)) == 2
        np.testing.assert_array_equal(_markers(ax, "hb:NS"), _stored(hb, "NS", output))
        np.testing.assert_array_equal(_markers(ax, "rom:HB"), _stored(rom, "HB", output))
        # every stored HB orbit is a marker, stable or unstable by its own n_unstable
        branch = result["full"][0].branch
        unstable = branch.column("n_unstable") > 0
        assert len(_markers(ax, "hb:unstable")) == unstable.sum() > 0
        assert len(_markers(ax, "hb:stable")) == (~unstable).sum() > 0


def test_figure_needs_a_full_system_run(stored, tmp_path):
    rom, _ = stored
    with pytest.raises(ProblemSpecError, match="at least one full-system run"):
        load("fig_verify_PO_z1z2").figure(tmp_path, rom)


def test_a_folder_that_is_no_run_is_named(stored, tmp_path):
    rom, _ = stored
    with pytest.raises(StorageError, match="not a stored run"):
        load("fig_verify_PO_z1z2").figure(tmp_path, rom, shooting=tmp_path / "nothing")


@pytest.mark.slow  # about 80 s of CPU: shooting at 100 steps per period over the window, 97 points
def test_figure_from_stored_hb_and_shooting_runs(system, stored, tmp_path):
    """Both runs given: each method's NS points are markers at its stored positions, and the
    two NS pairs agree to Newmark's error: lower in shooting by about the period elongation of
    the second mode at 2 Omega, 4 (2 pi / N)^2 / 12 = 1.3e-3 relative at N = 100 (measured
    1.3e-3 and 1.2e-3), against a Newmark error of at least 0.25 x that."""
    from contcore_dynamics.krylov_shooting_continuation import FloquetSettings
    from contcore_shell.full_frc import SHOOTING_SETTINGS, frc_po_shooting

    rom, hb = stored
    study = Study(tmp_path / "shooting")
    (shooting,) = frc_po_shooting(study, system, WINDOW, steps_per_period=100, length=0.1,
                                  floquet=FloquetSettings(k=2, ncv=4),
                                  settings=attrs.evolve(SHOOTING_SETTINGS, max_steps=200, hmax=0.1))
    module = load("fig_verify_PO_z1z2")
    result = module.figure(tmp_path / "figures", rom, hb=hb, shooting=study.folder / shooting, dofs=2)
    assert result["missing"] == []
    assert [r.name for r in result["full"]] == ["harmonic balance (H = 3)",
                                                "shooting (steps per period not recorded)"]
    ax = module.axes(result["rom"], result["full"], [], "z_out1")
    shot, balanced = _stored(study.folder / shooting, "NS", "z_out1"), _stored(hb, "NS", "z_out1")
    assert len(shot) == len(balanced) == 2
    np.testing.assert_array_equal(_markers(ax, "shooting:NS"), shot)
    np.testing.assert_array_equal(_markers(ax, "hb:NS"), balanced)
    shift = shot[:, 0] / balanced[:, 0] - 1
    elongation = 4 * (2 * np.pi / 100) ** 2 / 12
    assert np.all((-1.5 * elongation < shift) & (shift < -0.5 * elongation))


@pytest.mark.slow  # several minutes: O(5) reduction, FRC-PO and two shooting steps of 1320 DOF
def test_full_system_shooting_lies_on_the_ssm_curve(tmp_path):
    result = run("fig_verify_PO_z1z2", tmp_path)
    # Newmark's O(h^2) error at 200 steps per period is about 2.5e-3 here (1e-2 at 100 steps),
    # the SSM's own 1e-3 (test_ssm_validation, 500 steps)
    assert result["full"].n_points == 3
    assert np.max(result["gaps"]) < 5e-3
    assert np.all(result["full_stable"])  # below the first fold the orbits are stable


def test_a_run_stored_in_pieces_is_drawn_as_one_method(system, stored, tmp_path):
    """A harmonic-balance FRC-PO stored in two pieces (the window cut at 0.995, between its NS
    points, each half in its own study and run from its outer end): the two runs given together are one method (one legend
    entry, their NS counted together, the title saying so), and each piece's orbits and NS
    points are markers at their stored places."""
    rom, _ = stored
    paths = []
    for k, (window, end) in enumerate((((WINDOW[0], 0.995), "lo"), ((0.995, WINDOW[1]), "hi"))):
        study = Study(tmp_path / f"piece{k}")
        (run,) = frc_po_hb(study, system, window, harmonics=3, ends=(end,),
                           settings=Settings(h0=0.01, hmin=1e-8, hmax=0.1, max_steps=200))
        paths.append(study.folder / run)
    module = load("fig_verify_PO_z1z2")
    result = module.figure(tmp_path / "figures", rom, hb=paths, dofs=2)
    assert len(result["full"]) == 2 and result["missing"] == ["shooting"]
    assert "harmonic balance (H = 3), in 2 runs" in result["titles"][0]
    ax = module.axes(result["rom"], result["full"], result["missing"], "z_out1")
    ns = np.concatenate([_stored(p, "NS", "z_out1") for p in paths])
    assert len(ns) == 2  # one NS in each half
    np.testing.assert_array_equal(_markers(ax, "hb:NS"), ns[np.argsort(ns[:, 0])])
    orbits = sum(Study(p.parent).load(p.name).n_points for p in paths)
    assert len(_markers(ax, "hb:stable")) + len(_markers(ax, "hb:unstable")) == orbits
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert sum(label.startswith("harmonic balance (H = 3)") for label in labels) == 2  # stable, unstable
    assert "harmonic balance: NS (2)" in labels
