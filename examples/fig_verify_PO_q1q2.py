"""Paper Fig. verify PO_q1q2: FRC-PO of the curved beam, SSM vs full-system collocation.

Curved beam (eq. system 2, five Galerkin modes, eps = 0.01), Omega in [39.2, 39.7]. Lines:
the O(3) ROM's fixed points (Fig. ep_q1_q2; solid stable, dashed unstable). Markers: the full
10-dimensional first-order model continued by forced collocation from its linear response
(:func:`contcore_recipes.full_system.frc_po_full`, independent of the SSM; the paper used
COCO's po toolbox); circles stable, squares unstable orbits (Floquet multipliers of the
collocated orbit). The ROM's SN and HB points are compared with the full system's folds and
Neimark-Sacker (NS) points.

Run ``python examples/fig_verify_PO_q1q2.py --out figures`` (about 1 minute on 2 cores:
collocation with ntst = 40 from Omega = 39.2); ``--quick`` uses ntst = 20 (about 30 s).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from contcore.plotting import plot_branch, save_figure
from contcore_beam import beam
from contcore_recipes import frc_po, frc_po_full
from contcore_recipes.figures import fresh_study
from contcore_ssm import reduce

EPS = 0.01
OMEGA_RANGE = (39.2, 39.7)
OUTPUTS = ("q1", "q2")
N_MARKERS = 70  # full-system orbits drawn, evenly spaced along the curve


def marker_indices(branch, output: str, count: int) -> np.ndarray:
    """About ``count`` point indices evenly spaced in arc length of the (Omega, amplitude) curve."""
    x = branch.column("Omega") / np.ptp(branch.column("Omega"))
    y = branch.column(f"amp.{output}") / np.ptp(branch.column(f"amp.{output}"))
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
    return np.unique(np.searchsorted(s, np.linspace(0.0, s[-1], count)).clip(0, branch.n_points - 1))


def nearest_distances(rom_omegas, full_omegas) -> list:
    """Relative distance of each ROM point to the nearest full-system point."""
    return [float(min(abs(w - f) for f in full_omegas) / w) if full_omegas else float("nan") for w in rom_omegas]


def main(out_dir, quick: bool = False) -> dict:
    """Write ``verify_PO_q1q2_q1.png`` and ``_q2.png``; return them, the ROM SN / HB and the full
    fold / NS frequencies, and the relative distances of the ROM points to the full ones."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    system = beam(eps=EPS)
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_verify_PO_q1q2")
    po = frc_po(study, rom, OMEGA_RANGE, outputs=OUTPUTS)
    # one run from the linear response at 39.2 covers the whole curve (docs/problems/beam.md)
    runs = frc_po_full(study, system, OMEGA_RANGE, ntst=20 if quick else 40, ends=("lo",))
    full = [study.load(r) for r in runs]
    # the full runs label their folds BP (docs/problems/beam.md, Validation): take both labels
    folds = sorted({round(p.params["Omega"], 9) for b in full for p in b.special("SN") + b.special("BP")})
    ns = sorted({round(p.params["Omega"], 9) for b in full for p in b.special("NS")})
    sn_rom = sorted(p.params["Omega"] for p in po.special("SN"))
    hb_rom = sorted(p.params["Omega"] for p in po.special("HB"))
    figures = []
    for output in OUTPUTS:
        ax = plot_branch(po, "Omega", f"amp.{output}", color="b", label="SSM (O(3))", markers=False)
        for n, branch in enumerate(full):
            k = marker_indices(branch, output, N_MARKERS)
            stable = branch.column("n_unstable")[k] == 0
            omega, amp = branch.column("Omega")[k], branch.column(f"amp.{output}")[k]
            ax.plot(omega[stable], amp[stable], "o", color="k", markerfacecolor="none", markersize=5,
                    label="full system, stable" if n == 0 else None)
            ax.plot(omega[~stable], amp[~stable], "s", color="r", markerfacecolor="none", markersize=5,
                    label="full system, unstable" if n == 0 else None)
        ax.set_xlim(*OMEGA_RANGE)
        ax.set_xlabel(r"$\Omega$")
        ax.set_ylabel(rf"$\Vert q_{output[1:]} \Vert_\infty$")
        ax.legend(loc="upper center", fontsize=8)
        ax.set_title("FRC-PO, curved beam, $\\epsilon$ = 0.01: SSM vs collocation")
        path = out / f"verify_PO_q1q2_{output}.png"
        save_figure(ax, path)
        figures.append(path)
    return {"figures": figures, "SN": sn_rom, "HB": hb_rom, "full_folds": folds, "full_NS": ns,
            "SN_distance": nearest_distances(sn_rom, folds), "HB_distance": nearest_distances(hb_rom, ns)}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs and the study")
    parser.add_argument("--quick", action="store_true", help="coarser collocation, one run")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    for kind, full_kind in (("SN", "full_folds"), ("HB", "full_NS")):
        for w, d in zip(result[kind], result[f"{kind}_distance"]):
            print(f"{kind} at Omega = {w:.7f}: nearest full-system point at relative distance {d:.1e}")
