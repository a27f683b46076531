"""The ``contcore`` command as a user runs it."""

import json
import random
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from contcore import ProblemSpecError, Study, __version__
from contcore.cli import main, parse_settings, parse_value, run_arguments


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "contcore.cli", *args], capture_output=True, text=True, timeout=600)


def test_version():
    out = run_cli("--version")
    assert out.returncode == 0 and out.stdout.strip() == f"contcore {__version__}"


def test_list_shows_built_in_plugins_problems_and_recipes(capsys):
    assert main(["list"]) == 0
    text = capsys.readouterr().out
    for name in ("ep", "po", "coll", "two-dof", "beam", "shell", "frc-po", "frc-qo"):
        assert name in text


def test_settings_are_split_into_names_and_texts():
    assert parse_settings(["eps=0.03", "order=5", "Omega=0.7:1.1", "name=x"]) == {
        "eps": "0.03", "order": "5", "Omega": "0.7:1.1", "name": "x"}


def test_untyped_values_parse_as_numbers_and_ranges():
    assert [parse_value(t) for t in ("0.03", "5", "0.7:1.1", "x")] == [0.03, 5, (0.7, 1.1), "x"]


BAD_INPUTS = [
    (["two-dof", "frc-po", "--set", "order=abc"], "`order` = 'abc'"),
    (["two-dof", "frc-po", "--set", "order=inf"], "`order` = 'inf'"),
    (["two-dof", "frc-po", "--set", "order=1.5"], "`order` = '1.5'"),
    (["two-dof", "frc-po", "--set", "order=100"], "an integer in [1, 15]"),
    (["two-dof", "frc-po", "--set", "Omega=0.9"], "a range lo:hi"),
    (["two-dof", "frc-po", "--set", "Omega=a:b"], "`Omega` = 'a:b'"),
    (["two-dof", "frc-po", "--set", "Omega=1.1:0.7"], "lo < hi"),
    (["two-dof", "frc-qo", "--set", "ntst=abc"], "`ntst` = 'abc'"),
    (["two-dof", "frc-po", "--set", "eps=abc"], "`eps` = 'abc'"),
    (["two-dof", "frc-po", "--set", "eps"], "name=value"),
    (["two-dof", "attractors", "--workers", "0"], "`workers` = '0'"),
    (["two-dof", "attractors", "--workers", "-3"], "`workers` = '-3'"),
    (["two-dof", "isolas", "--set", "Omega=0.7:0.8"], "setting `at` is required here: the problem's default"),
    (["beam", "isolas", "--set", "at=0.9884"], "lies outside Omega = 39.2:39.7"),
    (["two-dof", "isolas", "--set", "at=0.98", "--set", "steps=0"], "`steps` = '0'"),
    (["two-dof", "pd-curves", "--set", "labels=4:x"], "`labels` = '4:x'"),
    (["two-dof", "sn-curves", "--set", "labels=0"], "`labels` = '0'"),
    (["two-dof", "cascade", "--set", "label=1.5"], "`label` = '1.5'"),
    (["two-dof", "cascade", "--set", "depth=many"], "`depth` = 'many'"),
    (["two-dof", "tinf", "--set", "period=-5"], "`period` = '-5'"),
    (["two-dof", "validate", "--set", "index=-1"], "`index` = '-1'"),
    (["two-dof", "frc-po", "--set", "epsilon=0.1"], "did you mean 'eps'"),
    (["two-dof", "frc-p"], "did you mean 'frc-po'"),
    (["two-do", "frc-po"], "did you mean 'two-dof'"),
    (["two-dof", "frc-po", "--progress-every", "0"], "positive number of seconds"),
    (["two-dof"], "run needs a RECIPE for two-dof: attractors"),
    ([], "run needs PROBLEM and RECIPE"),
]


@pytest.mark.parametrize("args, expected", BAD_INPUTS, ids=[" ".join(a) for a, _ in BAD_INPUTS])
def test_bad_input_is_refused_in_one_line_before_any_work(args, expected, capsys, tmp_path):
    out = tmp_path / "study"
    assert main(["run", *args, "--out", str(out)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("contcore: error: ") and expected in lines[0], captured.err
    assert "Traceback" not in captured.err and captured.out == ""
    assert list(tmp_path.iterdir()) == []


def test_bad_input_from_the_shell_prints_no_traceback(tmp_path):
    out = run_cli("run", "two-dof", "frc-po", "--set", "order=inf", "--out", str(tmp_path / "s"))
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and "Traceback" not in out.stderr
    assert list(tmp_path.iterdir()) == []


def test_an_existing_study_is_kept_unless_overwrite(study, capsys):
    assert main(["run", "two-dof", "frc-po", "--out", str(study)]) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert (study / "frc_po" / "run.json").exists()


def test_run_help_lists_problem_parameters_and_recipe_options(capsys):
    assert main(["run", "beam", "isolas", "--help"]) == 0
    text = capsys.readouterr().out
    assert "kappa = 1" in text and "eps = 0.01" in text
    assert "at: " in text and "default: the problem's" in text and "order: " in text and "default 3" in text


@pytest.mark.parametrize("recipe", ["frc-qo", "pd-curves", "validate"])
def test_run_help_states_defaults_as_values_not_source_constants(recipe, capsys):
    import re

    assert main(["run", "two-dof", recipe, "--help"]) == 0
    text = capsys.readouterr().out
    assert "qo_steps" not in text or "default 4000" in text
    assert not re.findall(r"\b[A-Z][A-Z0-9]*_[A-Z0-9_]+\b", text), "a help line points to a constant in the source"


def test_resume_and_continue_settings_are_split_from_switch_options():
    texts = {"max_steps": "5", "stop": "Omega:1.05", "uz": "amp.x1:0.2:0.3", "bounds": "Omega:0.9:1.1",
             "amplitude": "2e-3", "curve": "1"}
    assert run_arguments(texts) == (
        {"max_steps": 5, "stop": {"Omega": (1.05,)}, "uz": {"amp.x1": (0.2, 0.3)}, "bounds": {"Omega": (0.9, 1.1)}},
        {"amplitude": 2e-3, "curve": 1})
    with pytest.raises(ProblemSpecError, match=r"--set bounds='Omega:0.9': expected NAME:lo:hi"):
        run_arguments({"bounds": "Omega:0.9"})


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cli") / "study"
    assert main(["run", "two-dof", "frc-po", "--set", "Omega=0.7:1.1", "--out", str(folder)]) == 0
    return folder


def test_run_writes_a_study_with_figures_and_prints_the_table(study, capsys):
    assert (study / "frc_po" / "run.json").exists()
    assert (study / "figures" / "Omega_x1.png").stat().st_size > 10_000
    assert main(["show", str(study)]) == 0
    text = capsys.readouterr().out
    assert text.count(" SN ") == 4 and text.count(" HB ") == 2


def test_show_json_lists_special_points_with_parameters(study, capsys):
    assert main(["show", f"{study}/frc_po", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    points = data["frc_po"]["special_points"]
    assert {p["type"] for p in points} >= {"EP", "SN", "HB"}
    assert all({"Omega", "eps"} <= set(p["params"]) for p in points)


def test_plot_writes_the_requested_columns(study, tmp_path):
    target = tmp_path / "x2.png"
    assert main(["plot", str(study), "--x", "Omega", "--y", "amp.x2", "--out", str(target)]) == 0
    assert target.stat().st_size > 10_000


def test_plot_defaults_are_the_axes_the_problem_declares(study, capsys):
    """two-dof declares figure=("Omega", "amp.x1") in its ProblemEntry; the CLI hard-codes neither."""
    assert main(["plot", str(study)]) == 0
    written = capsys.readouterr().out.strip().removeprefix("figure: ")
    assert written == str(study / "figures" / "Omega_x1.png")


def test_continue_from_an_sn_label_with_two_parameters_runs_its_fold_curve(study, capsys, tmp_path):
    """``contcore continue`` is Study.continue_from: SN of the FRC-PO + (Omega, eps) -> the fold curve,
    which starts at the SN and on which eps moves (a curve in the parameter plane)."""
    study = Path(shutil.copytree(study, tmp_path / "copy"))  # the module's study keeps its one run
    manifest = json.loads((study / "frc_po" / "run.json").read_text())
    sn = next(p for p in manifest["special_points"] if p["type"] == "SN")
    assert main(["continue", str(study / "frc_po"), "--label", str(sn["label"]), "--active", "Omega,eps",
                 "--name", "sn_curve", "--set", "max_steps=4"]) == 0
    assert "as sn_curve (Omega, eps free)" in capsys.readouterr().out
    curve = Study(study).load("sn_curve")
    assert curve.parent == ("frc_po", sn["label"]) and curve.active == ("Omega", "eps")
    assert curve.columns["Omega"][0] == pytest.approx(sn["params"]["Omega"], abs=1e-9)
    assert np.ptp(curve.columns["eps"]) > 0


def _first_cycle_radius(study, run, hb):
    """``max_tau |x(tau) - x_H|`` of the first cycle of ``run`` (what ``amplitude`` sets) and its mesh."""
    branch = Study(study).load(run)
    dim = len(hb["u"]) - 2  # the ROM's state; the HB point's u is (x, Omega, eps)
    meta = branch.point(1).metadata
    ntst, ncol = len(meta["coll.mesh"]) - 1, int(meta["coll.ncol"])
    x = np.asarray(branch.solutions[0][: (ntst * ncol + 1) * dim]).reshape(-1, dim)
    return float(np.max(np.linalg.norm(x - np.asarray(hb["u"][:dim]), axis=1))), ntst, ncol


def test_continue_passes_switch_options_to_the_cycles_born_at_a_hopf_point(study, capsys, tmp_path):
    """``--set amplitude=... ntst=... ncol=...`` reach cycles_from_hopf: the first cycle has the
    requested size and mesh (the defaults: amplitude 1e-2, 20 x 4)."""
    study = Path(shutil.copytree(study, tmp_path / "copy"))
    manifest = json.loads((study / "frc_po" / "run.json").read_text())
    hb = next(p for p in manifest["special_points"] if p["type"] == "HB")
    hb["u"] = Study(study).load("frc_po").point(hb["label"]).u.tolist()
    for name, extra in (("small", ["--set", "amplitude=2e-3", "--set", "ntst=8", "--set", "ncol=3"]), ("plain", [])):
        assert main(["continue", str(study / "frc_po"), "--label", str(hb["label"]), "--name", name,
                     "--set", "max_steps=1", *extra]) == 0
    small, plain = _first_cycle_radius(study, "small", hb), _first_cycle_radius(study, "plain", hb)
    assert small[1:] == (8, 3) and plain[1:] == (20, 4)
    # near the Hopf point the cycles' size is linear in the amplitude of the start (the corrector
    # moves both starts off their predicted size by the same ~20 %)
    assert small[0] / plain[0] == pytest.approx(2e-3 / 1e-2, rel=0.02)
    assert small[0] == pytest.approx(2e-3, rel=0.25) and plain[0] == pytest.approx(1e-2, rel=0.25)


def test_a_misspelt_switch_option_is_refused_with_the_closest_name(study, capsys):
    manifest = json.loads((study / "frc_po" / "run.json").read_text())
    hb = next(p for p in manifest["special_points"] if p["type"] == "HB")
    args = ["continue", str(study / "frc_po"), "--label", str(hb["label"]), "--set", "amplitdue=2e-3"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("contcore: error: cycles from a Hopf point: unknown switch option(s) ['amplitdue']; "
                          "did you mean 'amplitude'?")
    assert "ntst" in err and "ncol" in err  # every option the switch takes is named
    with pytest.raises(ProblemSpecError, match=r"\['amplitdue'\]; did you mean 'amplitude'"):
        Study(study).continue_from("frc_po", hb["label"], options={"amplitdue": 2e-3})
    assert Study(study).runs == ["frc_po"]  # nothing was written


def test_a_misspelt_setting_of_a_plain_continuation_names_the_setting(study, capsys):
    assert main(["continue", str(study / "frc_po"), "--label", "2", "--no-switch", "--set", "max_step=3"]) == 2
    assert "would be ignored; did you mean 'max_steps'" in capsys.readouterr().err
    assert main(["resume", str(study / "frc_po"), "--label", "2", "--set", "max_step=3"]) == 2
    assert "resume: unknown setting(s) ['max_step']; did you mean 'max_steps'" in capsys.readouterr().err
    assert main(["continue", str(study / "frc_po"), "--label", "2", "--set", "stop=Omega"]) == 2
    assert "--set stop='Omega': expected NAME:v1[:v2...]" in capsys.readouterr().err


def test_demo_is_the_recipe_a_problem_declares():
    from contcore.cli import demo_recipe
    from contcore.plugin_manager import get_plugin_manager

    assert demo_recipe(get_plugin_manager()) == ("two-dof", "frc-qo")
    with pytest.raises(ProblemSpecError, match="no installed problem declares a demo"):
        demo_recipe(get_plugin_manager(load_entry_points=False))
    with pytest.raises(ProblemSpecError, match="problem 'beam' declares no demo"):
        demo_recipe(get_plugin_manager(), "beam")


def test_unknown_recipe_is_a_clear_error(capsys, tmp_path):
    assert main(["run", "two-dof", "nope", "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err
    assert "no recipe 'nope' for problem 'two-dof'" in err and "did you mean" not in err


def test_unknown_setting_names_the_valid_ones(capsys, tmp_path):
    assert main(["run", "two-dof", "frc-po", "--set", "epsilon=0.1", "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err
    assert "epsilon" in err and "eps" in err


def test_missing_study_is_reported(capsys, tmp_path):
    assert main(["show", str(tmp_path / "none")]) == 2
    assert "study.json" in capsys.readouterr().err


@pytest.mark.slow
def test_demo_writes_frc_po_and_frc_qo(tmp_path):
    out = run_cli("demo", "--out", str(tmp_path / "demo"))
    assert out.returncode == 0, out.stderr
    assert out.stdout.count(" PD ") == 20 and "frc_qo" in out.stdout
    assert (tmp_path / "demo" / "figures" / "Omega_x2.png").exists()


def test_a_run_that_fails_before_writing_leaves_no_folder(capsys, tmp_path):
    out = tmp_path / "s"
    assert main(["run", "two-dof", "frc-po", "--set", "c1=-1", "--out", str(out)]) == 2
    assert "c1" in capsys.readouterr().err and not out.exists()


def test_run_writes_the_tables_with_column_headers(study):
    text = (study / "special_points.csv").read_text()
    assert "# stable: " in text and "# amp.x1: " in text
    assert text.count("\nfrc_po,") == 8
    assert "| frc_po | " in (study / "summary.md").read_text()


def test_the_figures_of_a_real_run_are_labelled_and_uncluttered(study):
    import itertools

    import numpy as np

    from contcore import Study
    from contcore.plotting import finish_figure, study_figures

    s = Study(study)
    figures = dict(study_figures([s.load("frc_po")], ("x1", "x2"), "two-dof", "frc-po"))
    assert sorted(figures) == ["Omega_x1.png", "Omega_x2.png"]
    for name, fig in figures.items():
        finish_figure(fig)
        ax, = fig.axes
        assert ax.get_title() == r"two-dof, frc-po: $\epsilon$ = 0.01" and ax.get_xlabel() == r"$\Omega$"
        assert [t.get_text() for t in ax.get_legend().get_texts()] == [
            "frc_po (periodic)", "stable", "unstable", "HB (Hopf): 2", "SN (fold): 4"]
        centres = [ax.transData.transform(np.ravel(ln.get_data())) for ln in ax.get_lines()
                   if (ln.get_gid() or "").startswith("special:")]
        size = 6.0 * fig.dpi / 72
        assert len(centres) == 6
        assert all(np.hypot(*(a - b)) >= size / 2 for a, b in itertools.combinations(centres, 2))


def _capture_figures(monkeypatch) -> dict:
    """File name -> what a saved figure shows (title, axis labels, legend, markers, notes),
    recorded by the CLI's own save_figure before it writes the PNG."""
    import contcore.plotting as plotting

    shown, real = {}, plotting.save_figure

    def capture(fig, path):
        fig = getattr(fig, "figure", fig)
        plotting.finish_figure(fig)
        ax = fig.axes[0]
        legend = ax.get_legend()
        shown[Path(path).name] = {
            "title": ax.get_title(), "x": ax.get_xlabel(), "y": ax.get_ylabel(),
            "legend": [t.get_text() for t in legend.get_texts()] if legend else [],
            "markers": [(ax.transData.transform(np.ravel(ln.get_data())), ln.get_markersize() * fig.dpi / 72)
                        for ln in ax.get_lines() if (ln.get_gid() or "").startswith("special:")],
            "notes": plotting.dense_notes(fig)}
        real(fig, path)

    monkeypatch.setattr(plotting, "save_figure", capture)
    return shown


def _no_marker_overlaps_by_half(markers) -> bool:
    import itertools

    return all(np.hypot(*(a - b)) >= 0.5 * max(sa, sb) for (a, sa), (b, sb) in itertools.combinations(markers, 2))


def test_plot_draws_a_labelled_uncluttered_figure_from_the_solution(study, tmp_path, monkeypatch):
    shown = _capture_figures(monkeypatch)
    assert main(["plot", str(study), "--out", str(tmp_path / "frc.png")]) == 0
    fig = shown["frc.png"]
    assert fig["title"] == r"two-dof, frc-po: $\epsilon$ = 0.01"  # the recipe recorded with the runs
    assert fig["x"] == r"$\Omega$" and fig["y"] == r"$\Vert x_{\mathrm{1}} \Vert_\infty$"
    assert fig["legend"] == ["frc_po (periodic)", "stable", "unstable", "HB (Hopf): 2", "SN (fold): 4"]
    assert len(fig["markers"]) == 6 and _no_marker_overlaps_by_half(fig["markers"])
    assert fig["notes"] == []  # drawn from the solution, not through the stored points


@pytest.mark.slow  # the demo: 3 to 8 min on 2 busy cores (473 s measured at load 7)
def test_the_demo_figures_are_labelled_uncluttered_and_drawn_from_the_solution(tmp_path, monkeypatch, capsys):
    shown = _capture_figures(monkeypatch)
    assert main(["demo", "--out", str(tmp_path / "demo")]) == 0
    assert sorted(shown) == ["Omega_x1.png", "Omega_x1_zoom.png", "Omega_x2.png", "Omega_x2_zoom.png"]
    for name, fig in shown.items():
        output = name.split("_")[1].removesuffix(".png")
        assert fig["title"] == r"two-dof, frc-qo: $\epsilon$ = 0.01", name
        assert fig["x"] == r"$\Omega$" and fig["y"] == rf"$\Vert x_{{\mathrm{{{output[1:]}}}}} \Vert_\infty$", name
        assert fig["legend"][:4] == ["frc_po (periodic)", "frc_qo (quasi-periodic)", "stable", "unstable"], name
        kinds = {t.split(":")[0] for t in fig["legend"][4:]}
        assert {"HB (Hopf)", "PD (period doubling)", "SN (fold)"} <= kinds, name
        assert _no_marker_overlaps_by_half(fig["markers"]), name
        assert fig["notes"] == [], (name, fig["notes"])  # both runs drawn from the solution


def test_a_run_into_a_log_writes_progress_lines(capsys, tmp_path):
    # stderr is captured here, not a terminal: one line per period, as in a log file; a period of
    # 1 ns writes a line at every step, however fast the machine (at 0.02 s a quick machine
    # finished the run within one period)
    assert main(["run", "two-dof", "frc-po", "--set", "Omega=0.7:0.8", "--progress-every", "1e-9",
                 "--out", str(tmp_path / "s")]) == 0
    lines = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("frc_po: step ")]
    assert len(lines) >= 2 and "\r" not in "".join(lines)
    assert all(" Omega=" in ln and " ds=" in ln and " special points [EP 1" in ln for ln in lines)
    assert any("ETA " in ln and ln.endswith(" to Omega=0.8") for ln in lines)  # the window's far end


def test_report_command_writes_one_html_file(study, capsys):
    assert main(["report", str(study)]) == 0
    assert capsys.readouterr().out.strip() == f"report: {study / 'report.html'}"
    assert (study / "report.html").read_text().count('<section id="run-') == 1


def test_the_command_line_imports_no_plotting_library_until_it_draws():
    code = "import sys, contcore.cli as c; c.build_parser(); print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.stdout.strip() == "False", out.stderr


HOLD_LOCK = """
import sys, time
from contcore.study import Study
study = Study(sys.argv[1])
study.lock.acquire()
print("held", flush=True)
time.sleep(60)
"""


@pytest.mark.parametrize("extra", [[], ["--overwrite"]])
def test_a_study_being_written_is_neither_joined_nor_replaced(tmp_path, extra):
    """A second ``contcore run`` into a study another process writes is refused, files untouched."""
    out = tmp_path / "s"
    holder = subprocess.Popen([sys.executable, "-c", HOLD_LOCK, str(out)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        before = sorted(p.name for p in out.iterdir())
        second = run_cli("run", "two-dof", "frc-po", "--out", str(out), *extra)
        assert second.returncode == 2
        lines = second.stderr.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in second.stderr
        assert ("being written by" in lines[0]) if extra else ("--overwrite" in lines[0])
        assert sorted(p.name for p in out.iterdir()) == before
    finally:
        holder.kill()
        holder.wait(timeout=30)


def _points_on_disk(run_folder) -> int:
    """Points the last save of a run committed (0 before its first save)."""
    try:
        return json.loads((run_folder / "run.json").read_text())["n_points"]
    except (OSError, ValueError, KeyError):
        return 0


def test_a_cli_run_killed_at_random_instants_is_never_reported_complete(tmp_path):
    """``kill -9`` of ``contcore run`` at random instants: every run left loads, and neither its
    status nor ``contcore show`` says it completed unless it holds the complete run's points."""
    started = time.monotonic()
    assert run_cli("run", "two-dof", "frc-po", "--out", str(tmp_path / "complete")).returncode == 0
    duration = time.monotonic() - started
    complete = Study(tmp_path / "complete").load("frc_po")
    assert complete.status == "ok"
    rng = random.Random(20261218)
    cut = 0
    for k in range(3):
        out = tmp_path / f"killed{k}"
        proc = subprocess.Popen([sys.executable, "-m", "contcore.cli", "run", "two-dof", "frc-po", "--out", str(out)],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        # a seeded instant inside the run: when a random share of the complete run's points is
        # on disk (the command's wall time also holds start-up and the figures drawn after it)
        target = int(rng.uniform(0.2, 0.9) * complete.n_points)
        deadline = time.monotonic() + 3 * duration
        while _points_on_disk(out / "frc_po") < target and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        proc.kill()
        proc.wait(timeout=30)
        if not (out / "study.json").exists():
            continue  # killed before the study was created: nothing to mislead anyone
        shown = run_cli("show", str(out))
        assert shown.returncode == 0, shown.stderr
        study = Study(out)
        assert study.runs == [] or study.runs == ["frc_po"]
        for name in study.runs:
            branch = study.load(name)
            if branch.status == "ok":
                assert branch.n_points == complete.n_points
            else:
                cut += 1
                assert branch.status == "running" and "cut short" in shown.stdout
    assert cut >= 1  # at least one kill landed inside the run (the instants are seeded)
