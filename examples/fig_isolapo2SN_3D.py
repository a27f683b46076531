"""Paper Fig. isolapo2SN_3D: the beam's fold curves of tori in (Omega, eps, ||q2||_inf) with sampled FRC-QOs.

The fold (SN) curves of Fig. isolapo2SN (through SN1 of Isola1 and SN7 of Isola2, O(3) reduced
model; green) with the one-parameter branches of tori at eps = 0.009, 0.01 and 0.011 (magenta,
solid stable, dashed unstable; circles SN, diamonds PD) continued in Omega from the fold cycles
where the curve crosses each level (:func:`contcore_recipes.isola_folds.level_branches`), and
at eps_SBA (upper panel) / eps_SBB (lower panel).  eps_SB is an extremum of eps along the fold
curve (kernel EX event, ``extrema=("eps",)``) between 0.01 and 0.011, where two isolas merge
(paper: Isola1 and Isola3 via SBA, Isola2 and Isola4 via SBB); its branch is reached from the
stable torus E (F) by continuing in eps to eps_SB at fixed Omega
(:func:`contcore_recipes.isola_folds.level_branch_through`).

Run ``python examples/fig_isolapo2SN_3D.py --out figures`` (20-30 minutes on a loaded 2-core
machine); ``--quick`` stops each curve after 25 steps either way and runs the eps = 0.01
branch only (no eps_SB).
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
from contcore_beam import beam  # noqa: E402
from contcore_beam.coexisting_attractors import EPS, OMEGA_E, OMEGA_F, attractor_start  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.isola_folds import (FOLD_CURVE_SETTINGS, distinct, eps_extrema,  # noqa: E402
                                          eps_minima, isola_fold_study, level_branch_through)
from contcore_ssm import reduce  # noqa: E402

WINDOWS = ((39.47, 39.476), (39.482, 39.486))
ISOLA_WINDOW = (39.46, 39.50)
LEVELS = (0.009, 0.01, 0.011)
EPS_RANGE = (1e-4, 0.015)
SB_RANGE = (0.01, 0.011)  # the paper samples eps_SB between these levels


def _line3d(ax, branch, color):
    """``(Omega, eps, amp.q2)`` of ``branch``: solid stable, dashed unstable, SN / PD markers."""
    w, e, a = branch.column("Omega"), branch.column("eps"), branch.column("amp.q2")
    stable = branch.column("n_unstable") == 0
    for flag, style in ((True, "-"), (False, "--")):
        mask = stable if flag else ~stable
        grow = mask | np.concatenate([mask[1:], [False]]) | np.concatenate([[False], mask[:-1]])
        ax.plot(w, e, np.where(grow, a, np.nan), color=color, linestyle=style, linewidth=1.0)
    for p in branch.special_points:
        if p.kind in ("SN", "PD"):
            ax.plot([w[p.index]], [e[p.index]], [a[p.index]], marker=MARKERS[p.kind], color="k",
                    markerfacecolor="none", markersize=4, linestyle="none")


def main(out_dir, quick: bool = False) -> dict:
    """Write ``isolapo2SN_3D.png``; return it with eps_SBA / eps_SBB, the EX points and the level SN points."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(beam(eps=EPS), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_isolapo2SN_3D")
    starts = [(omega, attractor_start(omega, "quasi-periodic"), window)
              for omega, window in zip((OMEGA_E, OMEGA_F), WINDOWS)]
    settings = attrs.evolve(FOLD_CURVE_SETTINGS, hmax=5.0, max_steps=25 if quick else 800)
    found = isola_fold_study(study, rom, starts, eps=EPS, isola_window=ISOLA_WINDOW, levels=LEVELS,
                             eps_range=EPS_RANGE, curve_settings=settings,
                             level_runs=(EPS,) if quick else LEVELS)
    fig = plt.figure(figsize=(7, 11))
    result = {"figures": [], "panels": []}
    for k, (item, window, sb) in enumerate(zip(found, WINDOWS, ("SBA", "SBB"))):
        ax = fig.add_subplot(2, 1, k + 1, projection="3d")
        curve = study.load(item["curve"])
        ax.plot(curve.column("Omega"), curve.column("eps"), curve.column("amp.q2"), color="g", linewidth=1.2)
        level_sn = {}
        for level, names in item["levels"].items():
            branches = [study.load(n) for n in names]
            for b in branches:
                _line3d(ax, b, "m")
            level_sn[level] = distinct([p.params["Omega"] for b in branches for p in b.special("SN")]).tolist()
        extrema = eps_extrema(curve)
        # the merging point: a local minimum of eps along the curve in (0.01, 0.011); level runs
        # at eps = 0.0102, 0.0104, 0.0106 from E and F bracket the merges of the beam's isolas
        # between 0.0104 and 0.0106 (A) and 0.0102 and 0.0104 (B), around the minima only
        candidates = [(w, e) for w, e in eps_minima(curve) if SB_RANGE[0] < e < SB_RANGE[1]]
        eps_sb = None
        if len(candidates) == 1 and not quick:
            omega_sb, eps_sb = candidates[0]
            start = min(item["isola"].special_points, key=lambda p: p.index)
            sb_branch = level_branch_through(study, rom, item["run"], start.label, eps_sb, name=f"level{k + 1}_sb",
                                             omega_range=window, outputs=("q2",))
            _line3d(ax, sb_branch, "m")
            level_sn[eps_sb] = distinct([p.params["Omega"] for p in sb_branch.special("SN")]).tolist()
        ax.set_xlim(*window)
        ax.set_xlabel(r"$\Omega$")
        ax.set_ylabel(r"$\epsilon$")
        ax.set_zlabel(r"$\Vert q_2 \Vert_\infty$")
        ax.ticklabel_format(axis="x", useOffset=False)
        title = f"SN curve from SN{1 if k == 0 else 7} (green), FRC-QO at eps = " + ", ".join(
            f"{lev:g}" for lev in sorted(level_sn))
        ax.set_title(title + (" (quick)" if quick else ""), fontsize=9)
        result["panels"].append({"curve": item["curve"], "eps_extrema": extrema, f"eps_{sb}": eps_sb,
                                 "eps_minima": eps_minima(curve),
                                 "eps_SB": eps_sb, "level_SN": level_sn,
                                 "isola_SN": sorted(p.params["Omega"] for p in item["isola"].special("SN")),
                                 "crossings": {lev: [p.params["Omega"] for p in curve.special("UZ")
                                                     if abs(p.params["eps"] - lev) < 1e-9] for lev in LEVELS}})
    path = out / "isolapo2SN_3D.png"
    save_figure(fig, path)
    result["figures"].append(path)
    return result


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="short curves, eps = 0.01 only")
    args = parser.parse_args()
    res = main(args.out, quick=args.quick)
    for panel in res["panels"]:
        print(panel["curve"], "eps_SB", panel["eps_SB"], "EX", [(round(w, 6), round(e, 6)) for w, e in panel["eps_extrema"]])
        for level, sn in sorted(panel["level_SN"].items()):
            print(f"  eps = {level:.6g}: SN at {np.round(sn, 6).tolist()}; curve crossings "
                  f"{np.round(panel['crossings'].get(level, []), 6).tolist()}")
