"""Paper Fig. po2SN&PD_z1: PD and SN curves of tori of the shallow shell in (Omega, eps).

O(5) SSM reduction on modes 1-2 (1:2 resonance). The FRC-QO at eps = 0.03 (magenta, solid
stable / dashed unstable, diamonds PD, circles SN) is computed from HB1; from its PD points
(Floquet multiplier -1) and SN points (+1) the curves of period-doubling (black) and fold
(red) tori are continued in (Omega, eps) with eps in [0.0001, 0.06]. A curve through one PD
label usually crosses eps = 0.03 again at another PD label, so labels already on a computed
curve (within 1e-3 rad/s of one of its eps = 0.03 crossings) are skipped. Upper panels:
projection onto (Omega, eps, ||z_out1||_inf); lower panels: top views (Omega, eps).

Run ``python examples/fig_po2SN_PD_z1.py --out figures`` (every distinct curve, up to 400
steps per direction: 6 PD curves, through labels 4-5, 6-7, 8-9, 10-11, 12-13, 16-17, and 3 SN
curves, through 2-3, 14-15, 18-19; 31 minutes on the shared 2-core machine at load 10-12);
``--quick`` continues only the curves through the first PD and the first SN point, 120 steps
per direction (7 minutes at load 11, about 2 on an idle machine).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import MARKERS, save_figure  # noqa: E402
from contcore_recipes.curves import CURVE_SETTINGS, bifurcation_curves, level_crossings  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.frc import frc_po, frc_qo  # noqa: E402
from contcore_shell import shell  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

OUTPUTS = ("z_out1",)
OMEGA_RANGE = (144.0, 153.0)
EPS = 0.03
EPS_RANGE = (1e-4, 0.06)
SAME_POINT = 1e-3  # rad/s: a label this close to a curve's eps = 0.03 crossing lies on that curve
CURVE_COLOR = {"PD": "k", "SN": "r"}
MM = 1e3  # amplitudes drawn in mm


def distinct_curves(study, rom, kind: str, settings, max_curves=None) -> list:
    """Curves through the ``kind`` labels of the FRC-QO, skipping labels already on a curve.

    Returns ``[(label, Omega of the label, run name, eps = 0.03 crossings)]``.
    """
    curves, covered = [], []
    for point in study.load("frc_qo").special(kind):
        omega = point.params["Omega"]
        if any(abs(omega - c) < SAME_POINT for c in covered):
            continue
        (name,) = bifurcation_curves(study, rom, "frc_qo", kind, labels=[point.label], eps_range=EPS_RANGE,
                                     settings=settings, outputs=OUTPUTS)
        crossings = level_crossings(study.load(name), EPS)
        covered += list(crossings)
        curves.append((point.label, omega, name, crossings))
        if max_curves is not None and len(curves) >= max_curves:
            break
    return curves


def _qo_3d(ax, qo):
    """The FRC-QO at eps = 0.03 in (Omega, eps, amp): solid stable, dashed unstable."""
    w, a = qo.column("Omega"), MM * qo.column("amp.z_out1")
    stable = qo.column("n_unstable") == 0
    grown = stable.copy()
    grown[1:] |= stable[:-1]
    grown[:-1] |= stable[1:]
    ax.plot(w, np.full(w.size, EPS), np.where(grown, a, np.nan), "m-", linewidth=1.2, label="FRC-QO")
    ax.plot(w, np.full(w.size, EPS), np.where(~stable, a, np.nan), "m--", linewidth=1.2)
    for p in qo.special_points:
        if p.kind in ("PD", "SN"):
            ax.plot([w[p.index]], [EPS], [a[p.index]], MARKERS[p.kind], color="k", markerfacecolor="none")


def _panel_pair(fig, col: int, qo, branches, kind: str):
    ax3 = fig.add_subplot(2, 2, col + 1, projection="3d")
    top = fig.add_subplot(2, 2, col + 3)
    _qo_3d(ax3, qo)
    top.plot(qo.column("Omega"), np.full(qo.n_points, EPS), "m-", linewidth=1.0)
    for p in qo.special(kind):
        top.plot(p.params["Omega"], EPS, MARKERS[kind], color="k", markerfacecolor="none")
    for k, branch in enumerate(branches):
        w, e, a = branch.column("Omega"), branch.column("eps"), MM * branch.column("amp.z_out1")
        label = f"{kind} curves" if k == 0 else None
        ax3.plot(w, e, a, "-", color=CURVE_COLOR[kind], linewidth=1.0, label=label)
        top.plot(w, e, "-", color=CURVE_COLOR[kind], linewidth=1.0, label=label)
    ax3.set_xlabel(r"$\Omega$")
    ax3.set_ylabel(r"$\epsilon$")
    ax3.set_zlabel(r"$\Vert z_{out1} \Vert_\infty$ [mm]")
    ax3.set_title(f"{kind} bifurcations of tori")
    ax3.legend(fontsize=7)
    top.set_xlabel(r"$\Omega$ [rad/s]")
    top.set_ylabel(r"$\epsilon$")
    top.set_ylim(0.0, EPS_RANGE[1] * 1.05)
    top.ticklabel_format(axis="x", useOffset=False)
    top.legend(fontsize=7)


def main(out_dir, quick: bool = False) -> dict:
    """Write ``po2SN_PD_z1.png``; return it with the labels, runs and eps = 0.03 crossings of the curves."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(shell(), master=(0, 1), order=5, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_po2SN_PD_z1")
    frc_po(study, rom, OMEGA_RANGE, outputs=OUTPUTS)
    qo = frc_qo(study, rom, "frc_po", hb=0, outputs=OUTPUTS)
    settings = attrs.evolve(CURVE_SETTINGS, max_steps=120 if quick else 400)
    limit = 1 if quick else None
    curves = {kind: distinct_curves(study, rom, kind, settings, limit) for kind in ("PD", "SN")}
    fig = plt.figure(figsize=(12, 9))
    for col, kind in enumerate(("PD", "SN")):
        _panel_pair(fig, col, qo, [study.load(c[2]) for c in curves[kind]], kind)
    path = out / "po2SN_PD_z1.png"
    save_figure(fig, path)
    return {
        "figures": [path],
        "qo_PD": {p.label: p.params["Omega"] for p in qo.special("PD")},
        "qo_SN": {p.label: p.params["Omega"] for p in qo.special("SN")},
        "curves": {kind: [{"label": lab, "Omega": w, "run": name, "crossings": np.asarray(cr)}
                          for lab, w, name, cr in c] for kind, c in curves.items()},
        "eps_min": {kind: [float(study.load(c[2]).column("eps").min()) for c in cs] for kind, cs in curves.items()},
        "study": study.folder,
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="one PD and one SN curve, 120 steps each way")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    for kind, curves in result["curves"].items():
        for c, emin in zip(curves, result["eps_min"][kind]):
            print(f"{kind} curve from label {c['label']} (Omega {c['Omega']:.5f}): min eps {emin:.5f}, "
                  "eps = 0.03 at", ", ".join(f"{w:.5f}" for w in c["crossings"]))
