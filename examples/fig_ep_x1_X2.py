"""Paper Fig. ep_x1_X2: FRC of periodic orbits of the two coupled oscillators.

Eq. (system1) with c1 = 0.005, c2 = 0.01, b1 = b2 = 1, f1 = 1, f2 = 0, eps = 0.01, reduced on
the 4-D SSM of the 1:2 resonant modes at O(3); the fixed points of the reduced model are
continued over Omega in [0.7, 1.1] (solid stable, dashed unstable, circles SN, squares HB).
The paper finds four SN points and two HB points, unstable orbits between HB1 and HB2.

Run ``python examples/fig_ep_x1_X2.py --out figures``.
"""

from __future__ import annotations

import argparse

from contcore_oscillators.two_dof import two_dof
from contcore_recipes.figures import frc_po_figures
from contcore_ssm import reduce


def main(out_dir, quick: bool = False) -> dict:
    """Compute the FRC-PO and write ``ep_x1_X2_x1.png`` and ``ep_x1_X2_x2.png``.

    ``quick`` takes longer steps (same curve, coarser drawing). Returns the figure paths and
    the frequencies of the SN and HB points.
    """
    rom = reduce(two_dof(eps=0.01), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    return frc_po_figures(rom, (0.7, 1.1), ("x1", "x2"), out_dir, "ep_x1_X2",
                          "FRC-PO, two-dof, eps = 0.01, O(3)", quick_hmax=0.1 if quick else None)

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print("SN at Omega =", ", ".join(f"{w:.6f}" for w in result["SN"]))
    print("HB at Omega =", ", ".join(f"{w:.6f}" for w in result["HB"]))
