"""Special-point tables: stability words shared with the line styles, files with column headers."""

import csv

import numpy as np

from contcore import Settings, Study
from contcore.stability import point_stability, segment_stable
from contcore.tables import run_rows, write_tables


class Columns:
    def __init__(self, n_unstable):
        self.columns = {"n_unstable": np.asarray(n_unstable, float)}


def test_a_point_where_stability_changes_is_described_by_both_sides():
    branch = Columns([0, 0, 0, 1, 1, 0])  # the SN at index 2 has its critical multiplier at 1
    assert segment_stable(branch).tolist() == [True, True, False, False, False]
    assert [point_stability(branch, i) for i in range(6)] == [
        "stable", "stable", "stable->unstable", "unstable", "unstable", "unstable"]


def test_tables_are_written_with_a_header_per_column(tmp_path, fold):
    study = Study(tmp_path / "s")
    study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=Settings(h0=0.1, hmax=0.2, directions=(1, -1)))
    csv_path, md_path = write_tables(study)
    text = csv_path.read_text().splitlines()
    header = [line for line in text if line.startswith("# ")]
    rows = list(csv.DictReader(line for line in text if not line.startswith("# ")))
    assert len(rows) == len(study.load("a").special_points) == len(run_rows(study.load("a")))
    assert [h.split(":")[0][2:] for h in header] == list(rows[0])
    assert {"SN", "EP"} <= {r["type"] for r in rows}
    summary = md_path.read_text()
    assert "| a |" in summary and "`stable`:" in summary and "- `p`: parameter of the run" in summary
