"""The ``contcore`` command as a user runs it."""

import json
import subprocess
import sys

import pytest

from contcore import __version__
from contcore.cli import main, parse_settings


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


def test_settings_parse_numbers_and_ranges():
    assert parse_settings(["eps=0.03", "order=5", "Omega=0.7:1.1", "name=x"]) == {
        "eps": 0.03, "order": 5, "Omega": (0.7, 1.1), "name": "x"}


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


def test_unknown_recipe_is_a_clear_error(capsys, tmp_path):
    assert main(["run", "two-dof", "nope", "--out", str(tmp_path / "s")]) == 2
    assert "no recipe 'nope' for problem 'two-dof'" in capsys.readouterr().err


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
