"""``contcore resume STUDY/RUN --label N`` from the start label of a run that went backward only
(the full system's FRC-PO from the upper end of its window, ``directions = (-1,)``): the start is
saved with the forward tangent, and the resumed run goes the way the run went."""

import numpy as np
import pytest

from contcore.cli import main
from contcore.study import Study


def _backward_run(folder):
    """``(study, branch)``: the two-dof full system's FRC-PO from the upper end of [1.05, 1.06]."""
    assert main(["run", "two-dof", "frc-po-full", "--set", "Omega=1.05:1.06", "--set", "ntst=20",
                 "--out", str(folder)]) == 0
    study = Study(folder)
    return study, study.load("frc_po_full.down")


def test_the_start_label_of_a_backward_run_resumes_backward(tmp_path, capsys):
    folder = tmp_path / "study"
    study, original = _backward_run(folder)
    start, end = original.special_points
    assert study.manifest("frc_po_full.down")["settings"]["directions"] == [-1]
    # the start is the window's end as given; the end is located on the bound to the event
    # tolerance (contcore.run_spec.on_bound), here to rounding
    assert start.params["Omega"] == 1.06 and original.n_points > 3
    assert end.params["Omega"] == pytest.approx(1.05, rel=0, abs=1e-12)
    assert main(["resume", f"{folder}/frc_po_full.down", "--label", str(start.label), "--name", "resumed"]) == 0
    resumed = Study(folder).load("resumed")
    assert set(resumed.columns) == set(original.columns)
    assert study.manifest("resumed")["rebuild"] == study.manifest("frc_po_full.down")["rebuild"]
    assert [p.kind for p in resumed.special_points] == ["EP", "EP"]
    # the same step sequence from the same point and tangent: the original run's points again
    assert resumed.n_points == original.n_points
    np.testing.assert_allclose(resumed.columns["Omega"], original.columns["Omega"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(resumed.columns["amp.x1"], original.columns["amp.x1"], rtol=1e-9, atol=1e-12)


def test_resume_takes_parameter_weights_from_the_command_line(tmp_path, capsys):
    # --set parameter_weights=NAME:w reaches the resumed run's RunSpec: the step norm with
    # Omega weighted 4 (contcore.step_norm) is kept in its manifest, and its first step, of
    # arclength h in that norm, moves Omega less than the run's own first step did
    folder = tmp_path / "study"
    _, original = _backward_run(folder)
    start = original.special_points[0]
    assert main(["resume", f"{folder}/frc_po_full.down", "--label", str(start.label), "--name", "weighted",
                 "--set", "parameter_weights=Omega:4", "--set", "max_steps=3"]) == 0
    assert Study(folder).manifest("weighted")["settings"]["parameter_weights"] == {"Omega": 4.0}
    weighted = Study(folder).load("weighted")
    first = abs(weighted.columns["Omega"][1] - weighted.columns["Omega"][0])
    assert 0 < first < abs(original.columns["Omega"][1] - original.columns["Omega"][0])


@pytest.mark.parametrize("text", ["Omega", "Omega:x", "Omega:1,Omega:2", ":1"])
def test_malformed_parameter_weights_on_the_command_line_are_refused_by_name(text, capsys):
    from contcore.cli import run_arguments

    from contcore.errors import ProblemSpecError

    with pytest.raises(ProblemSpecError, match=r"parameter_weights=.*expected NAME:w\[,NAME:w\.\.\.\]"):
        run_arguments({"parameter_weights": text})
    assert run_arguments({"parameter_weights": "T:0, Omega:2.5"})[0] == {"parameter_weights": {"T": 0.0, "Omega": 2.5}}
