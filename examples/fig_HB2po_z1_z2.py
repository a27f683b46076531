"""Paper Fig. HB2po_z1_z2: FRCs of quasi-periodic and periodic orbits of the shallow shell.

The FRC-PO of Fig. ep_z1_z2 (blue, O(5), Omega in [144, 153]) and the FRC-QO (magenta):
limit cycles of the reduced model born at HB1, continued in Omega with their period T free
until they collapse at HB2; each cycle is an invariant 2-torus of the full shell and its
amplitude is ``max |z_out_i|`` over the torus. The drawing is zoomed on the window
[148.5, 150.2] that holds both HB points and the whole FRC-QO.

Run ``python examples/fig_HB2po_z1_z2.py --out figures``; ``--quick`` stops the FRC-QO
after 60 steps on a 40-interval mesh.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import numpy as np

from contcore.plotting import plot_branch, save_figure
from contcore_recipes.figures import fresh_study, window_maximum
from contcore_recipes.frc import QO_SETTINGS, frc_po, frc_qo
from contcore_shell import shell
from contcore_ssm import reduce

OUTPUTS = ("z_out1", "z_out2")
OMEGA_RANGE = (144.0, 153.0)
WINDOW = (148.5, 150.2)  # the FRC-QO folds back at 150.02, past HB2
# written here: contcore_recipes.figures builds its LaTeX label from the output's first
# letter and index digit, which mathtext rejects for "z_out1"
LABELS = {"z_out1": r"$\Vert z_{out,1} \Vert_\infty$", "z_out2": r"$\Vert z_{out,2} \Vert_\infty$"}


def _figure(po, qo, output: str, path: Path) -> Path:
    ax = plot_branch(po, "Omega", f"amp.{output}", color="b", label="periodic")
    plot_branch(qo, "Omega", f"amp.{output}", ax=ax, color="m", label="quasi-periodic")
    ax.set_xlim(*WINDOW)
    ax.set_ylim(0.0, 1.1 * window_maximum((po, qo), f"amp.{output}", WINDOW))
    ax.set_xlabel(r"$\Omega$ [rad/s]")
    ax.set_ylabel(LABELS[output])
    ax.legend(loc="best", fontsize=8)
    ax.set_title("FRC-PO and FRC-QO, shallow shell, O(5)")
    save_figure(ax, path)
    return path


def main(out_dir, quick: bool = False) -> dict:
    """Compute FRC-PO and FRC-QO; write ``HB2po_z1_z2_z_out1.png`` and ``..._z_out2.png``.

    Returns the figure paths, the HB frequencies of the FRC-PO, the reduced state at HB1,
    the first Omega and period T of the FRC-QO and the PD and SN frequencies found on it.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(shell(), master=(0, 1), order=5, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_HB2po_z1_z2")
    po = frc_po(study, rom, OMEGA_RANGE, outputs=OUTPUTS)
    settings = attrs.evolve(QO_SETTINGS, max_steps=60) if quick else QO_SETTINGS
    qo = frc_qo(study, rom, "frc_po", hb=0, settings=settings, ntst=40 if quick else 60, outputs=OUTPUTS)
    hb1 = po.special("HB")[0]
    return {"figures": [_figure(po, qo, o, out / f"HB2po_z1_z2_{o}.png") for o in OUTPUTS],
            "HB": sorted(p.params["Omega"] for p in po.special("HB")),
            "hb1_state": np.array(hb1.u[: rom.cartesian.dim]),
            "hb1_omega": hb1.params["Omega"],
            "eps": hb1.params["eps"],
            "qo_start": float(qo.columns["Omega"][0]),
            "qo_start_T": float(qo.columns["T"][0]),
            "PD": [p.params["Omega"] for p in qo.special("PD")],
            "SN": [p.params["Omega"] for p in qo.special("SN")]}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print("HB at Omega =", ", ".join(f"{w:.6f}" for w in result["HB"]))
    print(f"FRC-QO: {len(result['PD'])} PD and {len(result['SN'])} SN points")
