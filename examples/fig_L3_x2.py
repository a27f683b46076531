"""Paper Fig. L3_x2: the period-doubling cascade of quasi-periodic orbits, two oscillators.

FRC-QO from HB1 (magenta, O(3), eps = 0.01, as in Fig. HB2po_x1); at its ninth PD point
(PD9) the cycles of doubled period are started along the Floquet eigenfunction of the
multiplier -1 and continued in Omega with T free ("Period2", red); at the PD points of
that branch the next doubling starts ("Period4", black). Diamonds mark PD points. The paper
finds the Period2 branch between PD9 and PD10 with PD points near Omega = 1.0025 and 1.003,
and two more PD points on Period4.

Run ``python examples/fig_L3_x2.py --out figures`` (about 5 minutes on 2 cores); ``--quick``
shortens the doubled branches only (250 steps, past Period2's two PDs): the FRC-QO has to
reach PD9 (about 4 minutes).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import numpy as np

from contcore import Study
from contcore_recipes.figures import fresh_study
from contcore.plotting import plot_branch, save_figure
from contcore_oscillators.two_dof import two_dof
from contcore_recipes import add_torus_amplitudes, frc_po, frc_qo
from contcore_recipes.frc import QO_SETTINGS
from contcore_ssm import reduce

OMEGA_RANGE = (0.7, 1.1)
PD_INDEX = 8  # PD9 in the paper's numbering along the FRC-QO
ACTIVE = ("Omega", "T")
# samples per cycle for the torus amplitudes: the doubled cycles (T up to ~700) need more
# than the recipe's default 48 (amp.x2 moves by 5.6e-3 from 48 to 256 on Period2)
N_CYCLE = 256


def doubled_branch(study: Study, rom, run: str, point, name: str, settings):
    """Continue the cycles of doubled period born at PD ``point`` of ``run`` (contcore_po's PD
    switch; the parent's collapse test and torus outputs are carried onto the doubled cycles)."""
    study.continue_from(run, point.label, name=name, active=ACTIVE,
                        options={"field": rom.cartesian, "amplitude": 1e-3},
                        bounds={"Omega": OMEGA_RANGE}, uz={}, stop={}, settings=settings)
    return add_torus_amplitudes(study, name, rom, n_cycle=N_CYCLE)


def main(out_dir, quick: bool = False) -> dict:
    """Write ``L3_x2.png``; return it with the PD frequencies of each level of the cascade."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(two_dof(eps=0.01), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_L3_x2")
    frc_po(study, rom, OMEGA_RANGE)
    frc_qo(study, rom, "frc_po", hb=0)
    qo = add_torus_amplitudes(study, "frc_qo", rom, n_cycle=N_CYCLE)
    pd9, pd10 = qo.special("PD")[PD_INDEX : PD_INDEX + 2]
    # the Period2 branch's PDs (paper: near 1.0025 and 1.003) come after about 190 and 235
    # steps of hmax = 2 in the paper's gauge (1.002478 at step 190, 1.002953 at step 233), so
    # quick mode must not stop before 250
    steps = 250 if quick else 600
    settings = attrs.evolve(QO_SETTINGS, max_steps=steps, hmax=2.0)
    period2 = doubled_branch(study, rom, "frc_qo", pd9, "period2", settings)
    period4 = [doubled_branch(study, rom, "period2", p, f"period4_{p.label}", settings)
               for p in period2.special("PD")[:2]]
    ax = plot_branch(qo, "Omega", "amp.x2", color="m", label="FRC-QO from HB1")
    plot_branch(period2, "Omega", "amp.x2", ax=ax, color="r", label="Period2 (from PD9)")
    for k, branch in enumerate(period4):
        plot_branch(branch, "Omega", "amp.x2", ax=ax, color="k", label="Period4" if k == 0 else None)
    lo, hi = pd9.params["Omega"], pd10.params["Omega"]
    pad = 0.1 * (hi - lo)
    ax.set_xlim(lo - pad, hi + pad)
    inside = [b.columns["amp.x2"][(b.columns["Omega"] > lo - pad) & (b.columns["Omega"] < hi + pad)]
              for b in (qo, period2, *period4)]
    values = np.concatenate(inside)
    ax.set_ylim(values.min() - 0.005, values.max() + 0.005)
    ax.set_xlabel(r"$\Omega$")
    ax.set_ylabel(r"$\Vert x_2 \Vert_\infty$")
    ax.legend(loc="best", fontsize=8)
    ax.set_title("PD cascade of tori, two-dof, $\\epsilon$ = 0.01, O(3)")
    path = out / "L3_x2.png"
    save_figure(ax, path)
    return {
        "figures": [path],
        "PD9": lo,
        "PD10": hi,
        "period2_PD": [p.params["Omega"] for p in period2.special("PD")],
        "period4_PD": [[p.params["Omega"] for p in b.special("PD")] for b in period4],
        "period2_T_at_start": float(period2.columns["T"][0]),
        "T_at_PD9": float(pd9.params["T"]),
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"PD9 = {result['PD9']:.6f}, PD10 = {result['PD10']:.6f}")
    print("Period2 PD at", ", ".join(f"{w:.6f}" for w in result["period2_PD"]))
    for k, pds in enumerate(result["period4_PD"]):
        print(f"Period4 branch {k} PD at", ", ".join(f"{w:.6f}" for w in pds))
