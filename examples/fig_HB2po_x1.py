"""Paper Fig. HB2po_x1: FRCs of quasi-periodic and periodic orbits of the two oscillators.

The FRC-PO of Fig. ep_x1_X2 (blue) and the FRC-QO (magenta): limit cycles of the O(3)
reduced model born at HB1, continued in Omega with their period T free until they collapse
at HB2; each cycle is an invariant 2-torus of the full system and its amplitude is
``max |x_i|`` over the torus. The paper counts 20 PD (diamonds) and 20 SN (circles) on the
FRC-QO at eps = 0.01.

Run ``python examples/fig_HB2po_x1.py --out figures`` (about 3 minutes on 2 cores);
``--quick`` stops the FRC-QO after 60 steps (past its first fold).
"""

from __future__ import annotations

import argparse

from contcore_oscillators.two_dof import two_dof
from contcore_recipes.figures import frc_qo_figures
from contcore_ssm import reduce


def main(out_dir, quick: bool = False) -> dict:
    """Compute FRC-PO and FRC-QO; write ``HB2po_x1_x1.png`` and ``HB2po_x1_x2.png``.

    Returns the figure paths, the HB frequencies of the FRC-PO, the first Omega of the
    FRC-QO and the PD and SN frequencies found on it.
    """
    rom = reduce(two_dof(eps=0.01), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    return frc_qo_figures(rom, (0.7, 1.1), (0.975, 1.022), ("x1", "x2"), out_dir, "HB2po_x1",
                          "FRC-PO and FRC-QO, two-dof, eps = 0.01, O(3)", quick=quick)

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"FRC-QO: {len(result['PD'])} PD and {len(result['SN'])} SN points")
