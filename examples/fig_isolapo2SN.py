"""Paper Fig. isolapo2SN: fold (SN) curves of tori of the curved beam in (Omega, eps).

O(3) reduced model.  Isola1 and Isola2 at eps = 0.01 (from the stable cycles at E and F, as in
Fig. isola_q2&L3); the fold of cycles at the first SN point of each (SN1 on Isola1, SN7 on
Isola2) is continued in (Omega, eps) with :func:`contcore_po.cycle_fold_curve`, eps in
[1e-4, 0.015], Omega in [39.47, 39.476] (upper panel) and [39.482, 39.486] (lower panel).
Circles: the crossings of eps = 0.01 (UZ events), the paper's SN1-SN6 and SN7-SN12; squares:
extrema of eps along the curve (EX events, ``extrema=("eps",)``: isola births and simple
bifurcations).  Full mode also continues the one-parameter families at eps = 0.01 from the
crossings that are not on Isola1/2: Isola3 and Isola4 of the paper, and their SN points.

Run ``python examples/fig_isolapo2SN.py --out figures`` (10-20 minutes on a loaded 2-core
machine); ``--quick`` stops each curve after 25 steps either way from SN1 / SN7 (under a
minute besides the isolas).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_beam import beam  # noqa: E402
from contcore_beam.coexisting_attractors import EPS, OMEGA_E, OMEGA_F, attractor_start  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.isola_folds import (FOLD_CURVE_SETTINGS, distinct, eps_extrema,  # noqa: E402
                                          isola_fold_study, level_points)
from contcore_ssm import reduce  # noqa: E402

WINDOWS = ((39.47, 39.476), (39.482, 39.486))
ISOLA_WINDOW = (39.46, 39.50)
LEVELS = (0.009, 0.01, 0.011)
EPS_RANGE = (1e-4, 0.015)


def curve_settings(quick: bool):
    """Fold-curve continuation settings (quick: 25 steps each way)."""
    return attrs.evolve(FOLD_CURVE_SETTINGS, hmax=5.0, max_steps=25 if quick else 800)


def compute(out: Path, quick: bool, level_runs=None):
    """The study with the isolas, their fold curves and (full mode) the level runs; the per-isola dicts."""
    rom = reduce(beam(eps=EPS), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out)
    starts = [(omega, attractor_start(omega, "quasi-periodic"), window)
              for omega, window in zip((OMEGA_E, OMEGA_F), WINDOWS)]
    if level_runs is None:
        level_runs = () if quick else (EPS,)
    found = isola_fold_study(study, rom, starts, eps=EPS, isola_window=ISOLA_WINDOW, levels=LEVELS,
                             eps_range=EPS_RANGE, curve_settings=curve_settings(quick), level_runs=level_runs)
    return rom, study, found


def item_first(item) -> float:
    """``Omega`` of the isola's SN point the fold curve starts from."""
    return item["isola"].point(item["sn_label"]).params["Omega"]


def main(out_dir, quick: bool = False) -> dict:
    """Write ``isolapo2SN.png``; return it with the crossings of eps = 0.01 and the eps extrema per curve."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom, study, found = compute(out / "study_isolapo2SN", quick)
    fig, axes = plt.subplots(2, 1, figsize=(6.5, 8))
    result = {"figures": [], "curves": []}
    first_number = (1, 7)
    for ax, item, window, n0 in zip(axes, found, WINDOWS, first_number):
        curve = study.load(item["curve"])
        ax.plot(curve.column("Omega"), curve.column("eps"), "g-", linewidth=1.2, label="SN curve of tori")
        crossings = level_points(curve, EPS)
        for p in crossings:
            ax.plot(p.params["Omega"], p.params["eps"], "o", color="k", markerfacecolor="none")
        for w, e in eps_extrema(curve):
            ax.plot(w, e, "s", color="k", markerfacecolor="none", markersize=5)
        ax.axhline(EPS, color="grey", linewidth=0.6, linestyle=":")
        level_sn = {}
        for level, names in item["levels"].items():
            values = [p.params["Omega"] for n in names for p in study.load(n).special("SN")]
            level_sn[level] = distinct(values).tolist()
        isola_sn = sorted(p.params["Omega"] for p in item["isola"].special("SN"))
        number = len(result["curves"]) + 1
        ax.plot(isola_sn, np.full(len(isola_sn), EPS), "x", color="m", label=f"SN of Isola{number} (one-parameter run)")
        others = [w for w in level_sn.get(EPS, []) if min(abs(np.array(isola_sn) - w)) > 1e-6]
        if others:
            ax.plot(others, np.full(len(others), EPS), "+", color="b", markersize=9,
                    label=f"SN of Isola{number + 2} (run from a crossing)")
        ax.annotate(f"SN{n0}", (item_first(item), EPS), textcoords="offset points",
                    xytext=(4, -12), fontsize=8)
        ax.set_xlim(*window)
        lowest = float(curve.column("eps").min())
        ax.set_ylim(*((lowest - 5e-4, EPS_RANGE[1]) if not quick else (0.0095, 0.0105)))
        ax.ticklabel_format(axis="x", useOffset=False)
        ax.set_xlabel(r"$\Omega$")
        ax.set_ylabel(r"$\epsilon$")
        ax.legend(loc="best", fontsize=8)
        ax.set_title(f"from SN{n0} (Isola{len(result['curves']) + 1})" + (" — quick: 25 steps each way" if quick else ""))
        result["curves"].append({
            "run": item["curve"], "n_points": curve.n_points, "message": curve.message,
            "crossings": {lev: [p.params["Omega"] for p in level_points(curve, lev)] for lev in LEVELS},
            "eps_extrema": eps_extrema(curve), "isola_SN": isola_sn, "level_SN": level_sn,
            "end": {"Omega": float(curve.column("Omega")[-1]), "eps": float(curve.column("eps")[-1]),
                    "T": float(curve.column("T")[-1]), "x0": np.array(curve.solutions[-1][: rom.cartesian.dim])},
        })
    path = out / "isolapo2SN.png"
    save_figure(fig, path)
    result["figures"].append(path)
    return result


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="short curves (about a minute)")
    args = parser.parse_args()
    res = main(args.out, quick=args.quick)
    for c in res["curves"]:
        print(c["run"], c["n_points"], "points:", c["message"])
        print("  crossings of eps = 0.01:", np.round(c["crossings"][EPS], 6), "isola SN:", np.round(c["isola_SN"], 6))
        print("  eps extrema (Omega, eps):", [(round(w, 6), round(e, 6)) for w, e in c["eps_extrema"]])
        print("  SN of the level runs:", {k: np.round(v, 6).tolist() for k, v in c["level_SN"].items()})
