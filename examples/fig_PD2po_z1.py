"""Paper Fig. PD2po_z1: the period-doubling cascade of tori of the shallow shell.

O(5) SSM reduction on modes 1-2 (1:2 resonance), eps = 0.03. The FRC-QO (magenta: limit
cycles of the reduced model born at HB1, each an invariant torus of the full shell) is drawn
on [Omega_PD5, Omega_PD6], its fifth and sixth PD points. At PD5 the cycles of doubled
period are started along the Floquet eigenfunction of the multiplier -1 and continued in
Omega with T free ("Period2", red); at the first PD point of that branch the next doubling
starts ("Period4", black). Diamonds mark PD points; the vertical axis is
``||z_out1||_inf`` over the torus.

Run ``python examples/fig_PD2po_z1.py --out figures`` (on an idle 2-core machine about 1 minute:
ROM 8 s, FRC-PO 3 s, FRC-QO 20 s, cascade 20 s; 3.5 minutes at load 8); ``--quick`` stops each
doubled branch after 40 continuation steps (its first PD points are found within them; 4
minutes at load 11).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import numpy as np

from contcore.plotting import plot_branch, save_figure
from contcore_recipes.amplitudes import add_torus_amplitudes
from contcore_recipes.cascade import CASCADE_SETTINGS, period_doubling_cascade
from contcore_recipes.figures import fresh_study
from contcore_recipes.frc import frc_po, frc_qo
from contcore_shell import shell
from contcore_ssm import reduce

OUTPUTS = ("z_out1",)
OMEGA_RANGE = (144.0, 153.0)
PD_INDEX = 4  # PD5 in the paper's numbering of the PD points along the FRC-QO
# samples per cycle for the torus amplitudes of the doubled branches (T = 12-29 s against
# 6 s on the FRC-QO): the recipe's 48 leave spikes of 1e-5 m in the drawing
N_CYCLE = 256


@attrs.frozen
class FirstPass:
    """The points of a run up to its largest Omega, for :func:`plot_branch`.

    The doubled families close up (Period2 runs PD5 -> PD6 and back along the same tori shifted
    by half their period), so the second pass would be drawn on top of the first.
    """

    columns: dict
    special_points: list

    @classmethod
    def of(cls, branch) -> "FirstPass":
        end = int(np.argmax(branch.column("Omega"))) + 1
        columns = {k: np.asarray(v)[:end] for k, v in branch.columns.items()
                   if np.ndim(v) >= 1 and len(v) == branch.n_points}
        return cls(columns, [p for p in branch.special_points if p.index < end])

    def column(self, name: str) -> np.ndarray:
        return self.columns[name]


def main(out_dir, quick: bool = False) -> dict:
    """Write ``PD2po_z1.png``; return it with the PD frequencies and periods of each level."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(shell(), master=(0, 1), order=5, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_PD2po_z1")
    frc_po(study, rom, OMEGA_RANGE, outputs=OUTPUTS)
    qo = frc_qo(study, rom, "frc_po", hb=0, outputs=OUTPUTS)
    pd5, pd6 = qo.special("PD")[PD_INDEX : PD_INDEX + 2]
    settings = attrs.evolve(CASCADE_SETTINGS, max_steps=40) if quick else CASCADE_SETTINGS
    names = period_doubling_cascade(study, rom, "frc_qo", pd5.label, depth=2, max_branches=1,
                                    settings=settings, outputs=OUTPUTS)
    period2, period4 = (add_torus_amplitudes(study, n, rom, OUTPUTS, n_cycle=N_CYCLE) for n in names)
    ax = plot_branch(qo, "Omega", "amp.z_out1", color="m", label="FRC-QO from HB1")
    plot_branch(FirstPass.of(period2), "Omega", "amp.z_out1", ax=ax, color="r", label="Period2 (from PD5)")
    plot_branch(FirstPass.of(period4), "Omega", "amp.z_out1", ax=ax, color="k", label="Period4")
    lo, hi = pd5.params["Omega"], pd6.params["Omega"]
    pad = 0.05 * (hi - lo)
    ax.set_xlim(lo - pad, hi + pad)
    inside = [b.columns["amp.z_out1"][(b.columns["Omega"] > lo - pad) & (b.columns["Omega"] < hi + pad)]
              for b in (qo, period2, period4)]
    values = np.concatenate(inside)
    margin = 0.05 * np.ptp(values)
    ax.set_ylim(values.min() - margin, values.max() + margin)
    ax.ticklabel_format(axis="x", useOffset=False)
    ax.set_xlabel(r"$\Omega$ [rad/s]")
    ax.set_ylabel(r"$\Vert z_{out1} \Vert_\infty$ [m]")
    ax.legend(loc="best", fontsize=8)
    ax.set_title("PD cascade of tori, shallow shell, $\\epsilon$ = 0.03, O(5)")
    path = out / "PD2po_z1.png"
    save_figure(ax, path)
    pd2 = period2.special("PD")
    return {
        "figures": [path],
        "PD5": lo, "PD6": hi, "T_at_PD5": float(pd5.params["T"]),
        "period2_T_at_start": float(period2.columns["T"][0]),
        "period2_Omega_at_start": float(period2.columns["Omega"][0]),
        "period2_PD": [p.params["Omega"] for p in pd2],  # each doubling twice (there and back)
        "T_at_period2_PD": float(pd2[0].params["T"]),
        "period4_T_at_start": float(period4.columns["T"][0]),
        "period4_PD": [p.params["Omega"] for p in period4.special("PD")],
        "study": study.folder, "runs": {"frc_qo": "frc_qo", "period2": names[0], "period4": names[1]},
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="40 steps per doubled branch")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"PD5 = {result['PD5']:.6f}, PD6 = {result['PD6']:.6f}, T(PD5) = {result['T_at_PD5']:.6f}")
    print(f"Period2 starts at T = {result['period2_T_at_start']:.6f}; PD at",
          ", ".join(f"{w:.6f}" for w in result["period2_PD"]))
    print(f"Period4 starts at T = {result['period4_T_at_start']:.6f}; PD at",
          ", ".join(f"{w:.6f}" for w in result["period4_PD"]))
