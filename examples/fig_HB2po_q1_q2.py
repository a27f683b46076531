"""Paper Fig. HB2po_q1_q2: FRCs of quasi-periodic and periodic orbits of the curved beam.

The FRC-PO of Fig. ep_q1_q2 (blue) and the FRC-QO (magenta): limit cycles of the O(3)
reduced model born at HB1, continued in Omega with their period T free until they collapse
at HB2; each cycle is an invariant 2-torus of the full system and its amplitude is
``max |q_i|`` over the torus. The paper counts 20 PD (diamonds) and 20 SN (circles) on the
FRC-QO at eps = 0.01 for Omega in [39.44, 39.52].

Run ``python examples/fig_HB2po_q1_q2.py --out figures`` ;
``--quick`` stops the FRC-QO after 60 steps (past its first fold).
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

import attrs

from contcore import Study
from contcore.plotting import plot_branch, save_figure
from contcore_beam import beam
from contcore_recipes import frc_po, frc_qo
from contcore_recipes.frc import QO_SETTINGS
from contcore_ssm import reduce

OMEGA_RANGE = (39.2, 39.7)
WINDOW = (39.44, 39.52)


def fresh_study(folder: Path) -> Study:
    """An empty study in ``folder`` (a previous run of this script is replaced)."""
    shutil.rmtree(folder, ignore_errors=True)
    return Study(folder)


def window_maximum(branches, column: str) -> float:
    """Largest ``column`` value of ``branches`` at Omega inside :data:`WINDOW`."""
    values = [b.columns[column][(b.columns["Omega"] >= WINDOW[0]) & (b.columns["Omega"] <= WINDOW[1])]
              for b in branches]
    return float(max(v.max() for v in values if v.size))


def main(out_dir, quick: bool = False) -> dict:
    """Compute FRC-PO and FRC-QO; write ``HB2po_q1_q2_q1.png`` and ``HB2po_q1_q2_q2.png``.

    Returns the figure paths, the HB frequencies of the FRC-PO, the first Omega of the
    FRC-QO and the PD and SN frequencies found on it.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(beam(eps=0.01), master=(0, 1), order=3, resonance=(1, 2))
    study = fresh_study(out / "study_HB2po_q1_q2")
    po = frc_po(study, rom, OMEGA_RANGE)
    settings = attrs.evolve(QO_SETTINGS, max_steps=60) if quick else QO_SETTINGS
    qo = frc_qo(study, rom, "frc_po", hb=0, settings=settings, ntst=40 if quick else 60)
    figures = []
    for output in ("q1", "q2"):
        ax = plot_branch(po, "Omega", f"amp.{output}", color="b", label="periodic")
        plot_branch(qo, "Omega", f"amp.{output}", ax=ax, color="m", label="quasi-periodic")
        ax.set_xlim(*WINDOW)
        ax.set_ylim(0.0, 1.1 * window_maximum((po, qo), f"amp.{output}"))
        ax.set_xlabel(r"$\Omega$")
        ax.set_ylabel(rf"$\Vert {output[0]}_{output[1]} \Vert_\infty$")
        ax.legend(loc="best", fontsize=8)
        ax.set_title("FRC-PO and FRC-QO, curved beam, eps = 0.01, O(3)")
        path = out / f"HB2po_q1_q2_{output}.png"
        save_figure(ax, path)
        figures.append(path)
    return {
        "figures": figures,
        "HB": sorted(p.params["Omega"] for p in po.special("HB")),
        "qo_start": float(qo.columns["Omega"][0]),
        "PD": [p.params["Omega"] for p in qo.special("PD")],
        "SN": [p.params["Omega"] for p in qo.special("SN")],
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"FRC-QO: {len(result['PD'])} PD and {len(result['SN'])} SN points")
