"""Paper Fig. ep_z1_z2: FRC of periodic orbits of the shallow shell.

The finite-element shallow shell of Sect. 5 (``contcore_shell.shell`` with the paper's
values), reduced on the 4-D SSM of its first two (1:2 resonant) modes at O(5); the fixed
points of the reduced model are continued over Omega in [144, 153] and drawn for the
vertical displacements ``z_out1`` and ``z_out2`` (solid stable, dashed unstable, circles SN,
squares HB). The paper finds four SN and two HB points, unstable orbits between HB1 and
HB2, around the first natural frequency omega_1.

Run ``python examples/fig_ep_z1_z2.py --out figures``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs

from contcore.plotting import plot_branch, save_figure
from contcore_recipes.figures import fresh_study
from contcore_recipes.frc import PO_SETTINGS, frc_po
from contcore_shell import shell
from contcore_ssm import reduce

OUTPUTS = ("z_out1", "z_out2")
# the axis labels are written here: contcore_recipes.figures builds its LaTeX label from the
# output's first letter and index digit, which mathtext rejects for "z_out1"
LABELS = {"z_out1": r"$\Vert z_{out,1} \Vert_\infty$", "z_out2": r"$\Vert z_{out,2} \Vert_\infty$"}


def main(out_dir, quick: bool = False) -> dict:
    """Compute the FRC-PO and write ``ep_z1_z2_z_out1.png`` and ``ep_z1_z2_z_out2.png``.

    ``quick`` takes longer steps (same curve, coarser drawing). Returns the figure paths,
    the frequencies of the SN and HB points and the first linear natural frequency
    ``omega_1`` [rad/s] of the finite-element model.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    system = shell()
    rom = reduce(system, master=(0, 1), order=5, resonance=(1, 2), gauge="ssmtool")
    settings = attrs.evolve(PO_SETTINGS, hmax=1.0) if quick else PO_SETTINGS
    po = frc_po(fresh_study(out / "study_ep_z1_z2"), rom, (144.0, 153.0), settings=settings,
                name="frc_po", outputs=OUTPUTS)
    figures = []
    for output in OUTPUTS:
        ax = plot_branch(po, "Omega", f"amp.{output}", color="b")
        ax.set_xlabel(r"$\Omega$ [rad/s]")
        ax.set_ylabel(LABELS[output])
        ax.set_title("FRC-PO, shallow shell, O(5)")
        path = out / f"ep_z1_z2_{output}.png"
        save_figure(ax, path)
        figures.append(path)
    return {"figures": figures,
            "SN": sorted(p.params["Omega"] for p in po.special("SN")),
            "HB": sorted(p.params["Omega"] for p in po.special("HB")),
            "omega_1": system.parameters["omega_1"]}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print("SN at Omega =", ", ".join(f"{w:.6f}" for w in result["SN"]))
    print("HB at Omega =", ", ".join(f"{w:.6f}" for w in result["HB"]))
    print(f"omega_1 = {result['omega_1']:.4f}")
