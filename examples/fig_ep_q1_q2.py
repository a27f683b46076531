"""Paper Fig. ep_q1_q2: FRC of periodic orbits of the shallow curved beam.

Eq. (system 2), five Galerkin modes, mu = 0.01, kappa = 1, F = 5, a0 = 14.2365, eps = 0.01,
reduced on the 4-D SSM of the first two (1:2 resonant) modes at O(3); the fixed points of the
reduced model are continued over Omega in [39.2, 39.7] (solid stable, dashed unstable,
circles SN, squares HB). The paper finds four SN and two HB points, unstable orbits between
HB1 and HB2.

Run ``python examples/fig_ep_q1_q2.py --out figures``.
"""

from __future__ import annotations

import argparse

from contcore_beam import beam
from contcore_recipes.figures import frc_po_figures
from contcore_ssm import reduce


def main(out_dir, quick: bool = False) -> dict:
    """Compute the FRC-PO and write ``ep_q1_q2_q1.png`` and ``ep_q1_q2_q2.png``.

    ``quick`` takes longer steps (same curve, coarser drawing). Returns the figure paths and
    the frequencies of the SN and HB points.
    """
    rom = reduce(beam(eps=0.01), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    return frc_po_figures(rom, (39.2, 39.7), ("q1", "q2"), out_dir, "ep_q1_q2",
                          "FRC-PO, curved beam, eps = 0.01, O(3)", quick_hmax=0.2 if quick else None)

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print("SN at Omega =", ", ".join(f"{w:.6f}" for w in result["SN"]))
    print("HB at Omega =", ", ".join(f"{w:.6f}" for w in result["HB"]))
