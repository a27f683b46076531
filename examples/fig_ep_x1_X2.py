"""Paper Fig. ep_x1_X2: FRC of periodic orbits of the two coupled oscillators.

Eq. (system1) with c1 = 0.005, c2 = 0.01, b1 = b2 = 1, f1 = 1, f2 = 0, eps = 0.01, reduced on
the 4-D SSM of the 1:2 resonant modes at O(3); the fixed points of the reduced model are
continued over Omega in [0.7, 1.1] (solid stable, dashed unstable, circles SN, squares HB).
The paper finds four SN points and two HB points, unstable orbits between HB1 and HB2.

Run ``python examples/fig_ep_x1_X2.py --out figures``.
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

import attrs

from contcore import Study
from contcore.plotting import plot_branch, save_figure
from contcore_oscillators.two_dof import two_dof
from contcore_recipes import frc_po
from contcore_recipes.frc import PO_SETTINGS
from contcore_ssm import reduce

OMEGA_RANGE = (0.7, 1.1)


def fresh_study(folder: Path) -> Study:
    """An empty study in ``folder`` (a previous run of this script is replaced)."""
    shutil.rmtree(folder, ignore_errors=True)
    return Study(folder)


def main(out_dir, quick: bool = False) -> dict:
    """Compute the FRC-PO and write ``ep_x1_X2_x1.png`` and ``ep_x1_X2_x2.png``.

    ``quick`` takes longer steps (same curve, coarser drawing). Returns the figure paths and
    the frequencies of the SN and HB points.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(two_dof(eps=0.01), master=(0, 1), order=3, resonance=(1, 2))
    study = fresh_study(out / "study_ep_x1_X2")
    settings = attrs.evolve(PO_SETTINGS, hmax=0.1) if quick else PO_SETTINGS
    po = frc_po(study, rom, OMEGA_RANGE, settings=settings, name="frc_po")
    figures = []
    for output in ("x1", "x2"):
        ax = plot_branch(po, "Omega", f"amp.{output}", color="b")
        ax.set_xlabel(r"$\Omega$")
        ax.set_ylabel(rf"$\Vert {output[0]}_{output[1]} \Vert_\infty$")
        ax.set_title("FRC-PO, two-dof, eps = 0.01, O(3)")
        path = out / f"ep_x1_X2_{output}.png"
        save_figure(ax, path)
        figures.append(path)
    return {
        "figures": figures,
        "SN": sorted(p.params["Omega"] for p in po.special("SN")),
        "HB": sorted(p.params["Omega"] for p in po.special("HB")),
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print("SN at Omega =", ", ".join(f"{w:.6f}" for w in result["SN"]))
    print("HB at Omega =", ", ".join(f"{w:.6f}" for w in result["HB"]))
