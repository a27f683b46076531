"""The special points of a study as a table: terminal text, ``special_points.csv``, ``summary.md``.

One row per labelled point of every run: run, label, type, the parameter values, the
amplitudes ``amp.<output>``, the normal-form coefficients ``nf.<kind>.<name>`` that a plugin
recorded at the point (blank for the others), and the stability on either side of the point
(the same definition as the line styles of the figures, :mod:`contcore.stability`).  The files carry
a header that says what every column is.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from contcore.stability import point_stability

#: What the named columns mean (others: "parameter of the run").
MEANING = {
    "run": "name of the run in the study",
    "label": "label of the special point in its run (resume with --label)",
    "type": "EP end point, SN fold, HB Hopf, PD period doubling, NS Neimark-Sacker, BP branch point, "
            "Tinf large period, UZ user value, EX extremum of a parameter, MX failure",
    "Omega": "forcing frequency (rad per time unit of the problem)",
    "eps": "forcing amplitude factor",
    "T": "period of the reduced model's limit cycle in the slow phase; for a torus of the full "
         "system the second frequency is 2*pi/T (not the forcing period 2*pi/Omega)",
    "stable": "stability of the curve before -> after the point, in stored order (the line style of "
              "the figures: solid stable, dashed unstable)",
}


def _meaning(column: str) -> str:
    if column.startswith("amp."):
        return f"amplitude max |{column[4:]}| over the orbit or torus (units of the problem)"
    if column.startswith("nf."):
        return "normal-form coefficient of the point (docs/two_parameter.md)"
    return MEANING.get(column, "parameter of the run")


def run_rows(branch, outputs=None) -> list:
    """One dict per special point of ``branch`` (columns in a fixed order).

    ``outputs`` limits the ``amp.<output>`` columns to those outputs (default: all).
    """
    amps = [k for k in branch.columns if k.startswith("amp.") and (outputs is None or k[4:] in outputs)]
    rows = []
    for sp_ in branch.special_points:
        row = {"run": branch.name, "label": sp_.label, "type": sp_.kind}
        row.update({k: float(v) for k, v in sp_.params.items()})
        for key in amps:
            row[key] = float(branch.columns[key][sp_.index])
        row.update({k: float(v) for k, v in sp_.columns.items() if k.startswith("nf.") and np.ndim(v) == 0})
        row["stable"] = point_stability(branch, sp_.index)
        rows.append(row)
    return rows


def columns_of(rows) -> list:
    """Every key of ``rows``, in order of first appearance."""
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    return keys


def _cell(value) -> str:
    return f"{value:.8g}" if isinstance(value, float) else str(value)


def format_rows(rows) -> str:
    """The rows as aligned text for the terminal."""
    if not rows:
        return "(no special points)"
    keys = columns_of(rows)
    cells = [[_cell(r.get(k, "")) for k in keys] for r in rows]
    widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
    head = "  ".join(k.ljust(w) for k, w in zip(keys, widths))
    body = ["  ".join(c[i].ljust(widths[i]) for i in range(len(keys))) for c in cells]
    return "\n".join([head, "-" * len(head), *body])


def write_tables(study, runs=None, outputs=None) -> list:
    """Write ``special_points.csv`` and ``summary.md`` into the study folder; return their paths.

    ``runs`` defaults to every run of the study, ``outputs`` to every ``amp.*`` column.
    """
    folder = Path(study.folder)
    runs = list(study.runs if runs is None else runs)
    branches = [study.load(r) for r in runs]
    rows = [row for b in branches for row in run_rows(b, outputs)]
    keys = columns_of(rows)
    csv_path = folder / "special_points.csv"
    with open(csv_path, "w", newline="") as handle:
        for key in keys:
            handle.write(f"# {key}: {_meaning(key)}\n")
        writer = csv.DictWriter(handle, fieldnames=keys, restval="")
        writer.writeheader()
        writer.writerows({k: _cell(v) for k, v in r.items()} for r in rows)
    md_path = folder / "summary.md"
    lines = [f"# Study {folder.name}", "", "| run | problem | status | points | special points | message |",
             "|---|---|---|---|---|---|"]
    for b in branches:
        kinds = ", ".join(f"{k} {n}" for k, n in _count(b).items()) or "none"
        lines.append(f"| {b.name} | {b.problem} | {b.status} | {b.n_points} | {kinds} | {_md(b.message)} |")
    lines += ["", "## Special points", "", "Columns:", ""]
    lines += [f"- `{k}`: {_meaning(k)}" for k in keys]
    lines += ["", "| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    lines += ["| " + " | ".join(_md(_cell(r.get(k, ""))) for k in keys) + " |" for r in rows]
    md_path.write_text("\n".join(lines) + "\n")
    return [csv_path, md_path]


def _count(branch) -> dict:
    out = {}
    for sp_ in branch.special_points:
        out[sp_.kind] = out.get(sp_.kind, 0) + 1
    return out


def _md(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")
