"""Paper Fig. po2PD_x1: curves of PD and SN bifurcated tori of the two oscillators.

Each PD (SN) point of the FRC-QO at eps = 0.01 is a limit cycle of the reduced model with a
Floquet multiplier -1 (+1); the curve through it in (Omega, eps) is continued with the
cycle's Floquet eigenfunction (``contcore_po.pd_curve`` / ``cycle_fold_curve``) for
eps in [1e-4, 0.03], and mapped to ``||x1||_inf`` of the full system's tori. Upper panels:
projections onto (Omega, eps, ||x1||_inf); lower panels: the (Omega, eps) plane. Black PD
curves, red SN curves, as in the paper.

The paper uses O(7) for eps up to 0.03; this script uses the O(3) model of Figs.
HB2po_x1 and L3_x2 (its PD and SN labels are those curves' starting points), so amplitudes
above eps ~ 0.02 differ from the paper's by the truncation error.

Run ``python examples/fig_po2PD_x1.py --out figures`` (all 20 + 20 curves: tens of
minutes); ``--quick`` continues the curves of the first two PD and two SN points only, with
fewer steps (the FRC-QO itself still takes about 3 minutes).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore import Settings, Study  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_recipes import add_torus_amplitudes, frc_po, frc_qo  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

OMEGA_RANGE = (0.7, 1.1)
EPS_RANGE = (1e-4, 0.03)
# steps are arclengths in the whole discretised cycle (about 1000 unknowns), hence hmax = 1
CURVE_SETTINGS = Settings(h0=1e-2, hmin=1e-9, hmax=1.0, max_steps=400, directions=(1, -1))
COLORS = {"PD": "k", "SN": "r"}


def curve(study: Study, rom, kind: str, point, settings):
    """The ``kind`` curve through ``point`` of run ``frc_qo`` in (Omega, eps)."""
    name = f"{kind.lower()}_curve_{point.label}"
    study.continue_from("frc_qo", point.label, name=name, active=("Omega", "eps"), options={"field": rom.cartesian},
                        bounds={"Omega": OMEGA_RANGE, "eps": EPS_RANGE}, uz={}, stop={}, settings=settings)
    return add_torus_amplitudes(study, name, rom, outputs=("x1",))


def main(out_dir, quick: bool = False) -> dict:
    """Write ``po2PD_x1.png``; return it and the smallest eps reached by each curve."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(two_dof(eps=0.01), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_po2PD_x1")
    frc_po(study, rom, OMEGA_RANGE)
    qo = frc_qo(study, rom, "frc_po", hb=0)
    count = 2 if quick else None
    settings = attrs.evolve(CURVE_SETTINGS, max_steps=40) if quick else CURVE_SETTINGS
    curves = {kind: [curve(study, rom, kind, p, settings) for p in qo.special(kind)[:count]]
              for kind in ("PD", "SN")}
    fig = plt.figure(figsize=(11, 8))
    for col, kind in enumerate(("PD", "SN")):
        top = fig.add_subplot(2, 2, 1 + col, projection="3d")
        plane = fig.add_subplot(2, 2, 3 + col)
        for branch in curves[kind]:
            omega, eps = branch.column("Omega"), branch.column("eps")
            top.plot(omega, eps, branch.columns["amp.x1"], color=COLORS[kind], linewidth=1)
            plane.plot(omega, eps, color=COLORS[kind], linewidth=1)
        top.set_xlabel(r"$\Omega$")
        top.set_ylabel(r"$\epsilon$")
        top.set_zlabel(r"$\Vert x_1 \Vert_\infty$")
        top.set_title(f"{kind} bifurcated tori")
        plane.axhline(0.01, color="0.6", linewidth=0.6)
        plane.set_xlabel(r"$\Omega$")
        plane.set_ylabel(r"$\epsilon$")
    path = out / "po2PD_x1.png"
    save_figure(fig, path)
    return {
        "figures": [path],
        # the start label (column 0 is the far end of the backward sweep of a two-way run)
        "start_omega": {kind: [float(b.special_points[0].params["Omega"]) for b in curves[kind]] for kind in curves},
        "qo_omega": {kind: [p.params["Omega"] for p in qo.special(kind)[:count]] for kind in curves},
        "min_eps": {kind: [float(b.column("eps").min()) for b in curves[kind]] for kind in curves},
        "critical_error": {kind: [float(abs(b.columns["critical_error"]).max()) for b in curves[kind]
                                  if "critical_error" in b.columns] for kind in curves},
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    for kind, values in result["min_eps"].items():
        print(f"{kind} curves reach eps down to", ", ".join(f"{e:.4g}" for e in values))
