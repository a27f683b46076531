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

from contcore_beam import beam
from contcore_recipes.figures import frc_qo_figures
from contcore_ssm import reduce


def main(out_dir, quick: bool = False) -> dict:
    """Compute FRC-PO and FRC-QO; write ``HB2po_q1_q2_q1.png`` and ``HB2po_q1_q2_q2.png``.

    Returns the figure paths, the HB frequencies of the FRC-PO, the first Omega of the
    FRC-QO and the PD and SN frequencies found on it.
    """
    rom = reduce(beam(eps=0.01), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    return frc_qo_figures(rom, (39.2, 39.7), (39.44, 39.52), ("q1", "q2"), out_dir, "HB2po_q1_q2",
                          "FRC-PO and FRC-QO, curved beam, eps = 0.01, O(3)", quick=quick)

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"FRC-QO: {len(result['PD'])} PD and {len(result['SN'])} SN points")
