"""``contcore resume STUDY/RUN --label N`` from the start label of a run that went backward only
(the full system's FRC-PO from the upper end of its window, ``directions = (-1,)``): the start is
saved with the forward tangent, and the resumed run goes the way the run went."""

import numpy as np
import pytest

from contcore.cli import main
from contcore.study import Study


def test_the_start_label_of_a_backward_run_resumes_backward(tmp_path, capsys):
    folder = tmp_path / "study"
    assert main(["run", "two-dof", "frc-po-full", "--set", "Omega=1.05:1.06", "--set", "ntst=20",
                 "--out", str(folder)]) == 0
    study = Study(folder)
    original = study.load("frc_po_full.down")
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
