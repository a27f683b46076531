"""The paper's FRC figures, shared by the example scripts of every problem.

They use the one figure style of :mod:`contcore.plotting` (also that of the command line):
blue periodic orbits, magenta quasi-periodic orbits, solid stable, dashed unstable, circles
SN, squares HB, diamonds PD, mathtext labels, markers that never pile up, a legend that
explains line styles and markers; the curves are drawn from the solution between the
computed points (:mod:`contcore.dense_output`).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import attrs

from contcore import Study
from contcore.plotting import PERIODIC, QUASI_PERIODIC, plot_branch, save_figure
from contcore_recipes.frc import PO_SETTINGS, QO_SETTINGS, frc_po, frc_qo


def fresh_study(folder: Path) -> Study:
    """An empty study in ``folder`` (a previous run of the same script is replaced)."""
    shutil.rmtree(folder, ignore_errors=True)
    return Study(folder)


def frc_po_figures(rom, omega_range, outputs, out_dir, prefix: str, title: str, quick_hmax=None) -> dict:
    """FRC-PO of ``rom`` over ``omega_range``; one PNG per output, ``<prefix>_<output>.png``.

    ``quick_hmax`` (if given) caps the step size at a larger value: same curve, coarser drawing.
    Returns the figure paths and the Omega values of the SN and HB points.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    study = fresh_study(out / f"study_{prefix}")
    settings = attrs.evolve(PO_SETTINGS, hmax=quick_hmax) if quick_hmax else PO_SETTINGS
    po = frc_po(study, rom, omega_range, settings=settings, name="frc_po", outputs=outputs)
    figures = []
    for output in outputs:
        ax = plot_branch(po, "Omega", f"amp.{output}", color=PERIODIC, label="periodic")
        ax.set_title(title)
        path = out / f"{prefix}_{output}.png"
        save_figure(ax, path)
        figures.append(path)
    return {"figures": figures,
            "SN": sorted(p.params["Omega"] for p in po.special("SN")),
            "HB": sorted(p.params["Omega"] for p in po.special("HB"))}


def window_maximum(branches, column: str, window) -> float:
    """Largest ``column`` value of ``branches`` at Omega inside ``window``."""
    values = [b.columns[column][(b.columns["Omega"] >= window[0]) & (b.columns["Omega"] <= window[1])]
              for b in branches]
    return float(max(v.max() for v in values if v.size))


def frc_qo_figures(rom, omega_range, window, outputs, out_dir, prefix: str, title: str,
                   quick: bool = False) -> dict:
    """FRC-PO (blue) and the FRC-QO from HB1 (magenta) zoomed on ``window``; one PNG per output.

    ``quick`` stops the FRC-QO after 60 steps on a 40-interval mesh. Returns the figure
    paths, the HB frequencies, the first Omega of the FRC-QO and its PD and SN frequencies.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    study = fresh_study(out / f"study_{prefix}")
    po = frc_po(study, rom, omega_range, outputs=outputs)
    settings = attrs.evolve(QO_SETTINGS, max_steps=60) if quick else QO_SETTINGS
    qo = frc_qo(study, rom, "frc_po", hb=0, settings=settings, ntst=40 if quick else 60, outputs=outputs)
    figures = []
    for output in outputs:
        ax = plot_branch(po, "Omega", f"amp.{output}", color=PERIODIC, label="periodic")
        plot_branch(qo, "Omega", f"amp.{output}", ax=ax, color=QUASI_PERIODIC, label="quasi-periodic")
        ax.set_xlim(*window)
        ax.set_ylim(0.0, 1.1 * window_maximum((po, qo), f"amp.{output}", window))
        ax.set_title(title)
        path = out / f"{prefix}_{output}.png"
        save_figure(ax, path)
        figures.append(path)
    return {"figures": figures,
            "HB": sorted(p.params["Omega"] for p in po.special("HB")),
            "qo_start": float(qo.columns["Omega"][0]),
            "PD": [p.params["Omega"] for p in qo.special("PD")],
            "SN": [p.params["Omega"] for p in qo.special("SN")]}
