"""A reduced model made in a script resumes from the command line (``recipes.rom`` from its
system's recorded problem and parameters); one that cannot be made again says what to do."""

import shutil
from pathlib import Path

import attrs
import numpy as np
import pytest

from contcore import PluginError, ProblemSpecError, Study
from contcore.cli import main
from contcore_oscillators.two_dof import TwoDOFParameters, two_dof
from contcore_recipes import frc_po
from contcore_recipes.frc import PO_SETTINGS
from contcore_ssm import linear_spectrum, reduce

WINDOW = (0.95, 1.0)  # SN 0.9579 and HB 0.98785 of the two-dof FRC-PO at eps = 0.01, O(3)


def _reduced(system, **options):
    return reduce(system, master=(0, 1), order=3, resonance=(1, 2), **options)


def _resumes_from_the_command_line(folder, run, label):
    """``contcore resume FOLDER/RUN --label LABEL``: the run's columns and rebuild specs, and the
    next special point after the label found again (parameters and amplitudes)."""
    study = Study(folder)
    branch = study.load(run)
    after = next(p for p in branch.special_points if p.index > branch.point(label).index)
    assert main(["resume", str(folder / run), "--label", str(label), "--set", "max_steps=150"]) == 0
    resumed = study.load(f"{run}-from{label}")
    assert set(resumed.columns) == set(branch.columns)
    assert study.manifest(f"{run}-from{label}")["rebuild"] == study.manifest(run)["rebuild"]
    again = next(p for p in resumed.special_points if p.index > 0)  # its start is not labelled again
    assert again.kind == after.kind and again.params["Omega"] == pytest.approx(after.params["Omega"], abs=1e-6)
    assert again.columns["amp.x1"] == pytest.approx(after.columns["amp.x1"], rel=1e-5)


def test_a_script_reduced_model_of_a_registered_problem_resumes_from_the_command_line(tmp_path, capsys):
    study = Study(tmp_path / "s")
    frc_po(study, _reduced(two_dof(eps=0.01), gauge="ssmtool"), (0.7, 1.1))
    source = study.manifest("frc_po")["rebuild"][0]["kwargs"]["field"]
    assert source["name"] == "recipes.rom"
    assert source["kwargs"]["problem"] == "two-dof" and source["kwargs"]["parameters"] == attrs.asdict(
        TwoDOFParameters())
    assert source["kwargs"]["gauge"] == "ssmtool"  # an argument the script gave reduce
    assert [p.kind for p in study.load("frc_po").special_points][:3] == ["EP", "SN", "SN"]
    _resumes_from_the_command_line(tmp_path / "s", "frc_po", 2)  # SN -> the next SN


@pytest.mark.slow  # the shared FRC-QO of the recipe tests and a resume of its collocation cycles
def test_the_cycles_of_a_script_reduced_model_resume_with_their_collapse_test_and_amplitudes(qo_study, tmp_path,
                                                                                            capsys):
    """conftest's study is ``frc_po`` / ``frc_qo`` of ``reduce(two_dof(), ...)`` made in a script."""
    folder = Path(shutil.copytree(qo_study.folder, tmp_path / "copy"))
    names = [s["name"] for s in Study(folder).manifest("frc_qo")["rebuild"]]
    assert names == ["po.orbit", "recipes.collapse", "recipes.torus-amplitudes"]
    _resumes_from_the_command_line(folder, "frc_qo", 2)


def _short_run(tmp_path, rom):
    study = Study(tmp_path / "s")
    frc_po(study, rom, WINDOW, settings=attrs.evolve(PO_SETTINGS, max_steps=3))
    return study


def test_a_system_no_package_registers_is_refused_with_what_to_do(tmp_path):
    study = _short_run(tmp_path, _reduced(attrs.evolve(two_dof(), name="my-rig")))
    with pytest.raises(PluginError, match=r"system named 'my-rig', which no installed package registers.*"
                                          r"study\.resume\(run, label, problem=lambda point: \.\.\.\)"):
        study.resume("frc_po", 1)


def test_a_system_changed_after_it_was_built_is_not_replaced_by_the_registered_one(tmp_path):
    # parameters say eps = 0.01 (what two_dof built), the equations have eps = 0.02
    study = _short_run(tmp_path, _reduced(attrs.evolve(two_dof(eps=0.01), eps=0.02)))
    with pytest.raises(ProblemSpecError, match=r"problem 'two-dof' built with the run's recorded parameters .* is "
                                               r"not the system the run was computed with.*problem=lambda point"):
        study.resume("frc_po", 1)


def test_parameters_the_problem_does_not_take_are_refused_with_what_to_do(tmp_path):
    system = attrs.evolve(two_dof(), parameters={**attrs.asdict(TwoDOFParameters()), "mass_ratio": 0.1})
    study = _short_run(tmp_path, _reduced(system))
    with pytest.raises(ProblemSpecError, match=r"problem 'two-dof' cannot be built from the run's recorded "
                                               r"parameters .*mass_ratio.*problem=lambda point"):
        study.resume("frc_po", 1)


def test_a_model_reduced_on_given_modes_saves_no_spec_and_resume_says_what_to_do(tmp_path, capsys):
    system = two_dof()
    study = _short_run(tmp_path, _reduced(system, spectrum=linear_spectrum(system, n_modes=2)))
    assert study.manifest("frc_po")["rebuild"] is None
    assert main(["resume", str(tmp_path / "s" / "frc_po"), "--label", "1"]) == 2
    assert "saved no rebuild specification" in capsys.readouterr().err
    with pytest.raises(ProblemSpecError, match=r"study\.resume\('frc_po', 1, problem=lambda point: \.\.\.\)"):
        study.resume("frc_po", 1)


def test_the_fingerprint_tells_equations_apart_and_ignores_names():
    base = two_dof(eps=0.01)
    assert base.fingerprint() == two_dof(eps=0.01).fingerprint() == attrs.evolve(base, name="x").fingerprint()
    assert base.fingerprint() != two_dof(eps=0.02).fingerprint()
    assert base.fingerprint() != two_dof(b2=1.0 + 1e-15 * 4).fingerprint()  # one ulp of a coefficient
    assert np.isclose(two_dof(b2=1.0 + 4e-15).nonlinearity[0].values[1], 1.0)
