"""Paper Fig. bif-chaos-ex3: attractor bifurcation diagram of the shallow shell's ROM.

The O(5) SSM-based reduced model of the shell (modes 1-2, 1:2 resonance, eps = 0.03) is
integrated at Omega values in [149.388, 149.438] (between PD5 and PD6 of the FRC-QO), each
value starting from the attractor of the previous one (sweep up from the ROM fixed point
perturbed off the unstable periodic orbit; the full run also sweeps down). Plotted are the
maxima of q3 = rho1 sin(theta1) = Im z1 along each attractor (the paper's section q3' = 0;
its caption writes q3'' > 0 but plots "the maximum of rho1 sin theta1", which is what is
recorded here): one point per value for a limit cycle of the
ROM (a torus of the shell), 2 / 4 for the period-2 / period-4 tori, a cloud for chaos.
The value 149.398 lies in the window of the stable Period2 branch (PD5 149.3888 to its
PD at 149.4042) and is always included.

Run ``python examples/fig_bif_chaos_ex3.py --out figures`` (41 values, transient 400 s and
record 300 s of ROM time, up and down on a pool of 2 processes: 16 minutes at load 7-8);
``--quick`` takes 6 values, sweep up only, transient 300 s, record 200 s (4 minutes at load 10).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_dynamics import Observable, attractor_diagram, process_pool  # noqa: E402
from contcore_shell import shell  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

EPS = 0.03
WINDOW = (149.388, 149.438)
PERIOD2_OMEGA = 149.398  # inside the stable part of the Period2 branch
IM_Z1 = 1  # q3 = rho1 sin(theta1): the second Cartesian coordinate (Re z1, Im z1, Re z2, Im z2)


def _sweep(quick: bool) -> dict:
    if quick:
        return {"values": np.append(np.linspace(*WINDOW, 5), PERIOD2_OMEGA), "n_transient": 300.0,
                "n_record": 200.0, "directions": ("up",)}
    return {"values": np.append(np.linspace(*WINDOW, 41), PERIOD2_OMEGA), "n_transient": 400.0,
            "n_record": 300.0, "directions": ("up", "down")}


def main(out_dir, quick: bool = False) -> dict:
    """Write ``bif_chaos_ex3.png``; return it and the section points per Omega (one list per chain)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    sweep = _sweep(quick)
    rom = reduce(shell(), master=(0, 1), order=5, resonance=(1, 2), gauge="ssmtool")
    field = rom.cartesian
    start = rom.initial_fixed_point(WINDOW[0], EPS)
    start = start + 1e-2 * np.max(np.abs(start)) * np.ones(start.size)  # off the unstable orbit
    pool = process_pool(2) if len(sweep["directions"]) > 1 else None  # one chain per direction
    try:
        diagram = attractor_diagram(
            field, [WINDOW[0], EPS], "Omega", np.unique(sweep["values"]), [start],
            Observable.component(IM_Z1, field.dim, name="Im z1"), n_transient=sweep["n_transient"],
            n_record=sweep["n_record"], directions=sweep["directions"], distinct_rtol=1e-4, executor=pool,
        )
    finally:
        if pool is not None:
            pool.shutdown()
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    points, distinct = {}, {}
    for branch in diagram.branches:
        color = "b" if branch.direction == "up" else "r"
        for sample in branch.samples:
            ax.plot(np.full(sample.points.size, sample.value), sample.points, ".", color=color, markersize=1.5)
            key = round(float(sample.value), 8)
            points.setdefault(key, []).append(np.asarray(sample.points))
            distinct.setdefault(key, []).append(int(sample.n_distinct))
    ax.ticklabel_format(axis="x", useOffset=False)
    ax.set_xlabel(r"$\Omega$ [rad/s]")
    ax.set_ylabel(r"max $\rho_1 \sin\theta_1$")
    ax.set_title("ROM attractors, shallow shell, $\\epsilon$ = 0.03, O(5) (blue up, red down)", fontsize=9)
    path = out / "bif_chaos_ex3.png"
    save_figure(fig, path)
    return {"figures": [path], "points": points, "n_distinct": distinct, "period2_omega": PERIOD2_OMEGA}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG")
    parser.add_argument("--quick", action="store_true", help="6 values, sweep up, short transients")
    args = parser.parse_args()
    for omega, n in main(args.out, quick=args.quick)["n_distinct"].items():
        print(f"Omega = {omega:.6f}: distinct section points {n}")
