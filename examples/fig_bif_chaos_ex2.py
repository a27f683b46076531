"""Paper Fig. bif-chaos-ex2: attractor bifurcation diagrams of the curved beam's ROM.

The O(3) reduced model of the beam (eq. system 2, eps = 0.01) is integrated at Omega values in
[39.4735, 39.4755] (upper panel, maxima of q2 = rho2 cos(theta2) = Re z2 on the attractor)
and [39.482, 39.4845] (lower panel, maxima of q1 = rho1 cos(theta1) = Re z1), each value
starting from the attractor of the previous one (sweeps up and down). The paper shows the
period-doubling cascades of Fig. isola_q2&L3 into chaos.

Run ``python examples/fig_bif_chaos_ex2.py --out figures`` (tens of minutes); ``--quick``
samples 5 values per window with short transients.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_beam import beam  # noqa: E402
from contcore_dynamics import Observable, attractor_diagram  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

EPS = 0.01
WINDOWS = ((39.4735, 39.4755, 2, r"max $\rho_2 \cos\theta_2$"), (39.482, 39.4845, 0, r"max $\rho_1 \cos\theta_1$"))


def _sweep(quick: bool) -> dict:
    """Number of values and ROM integration times (time units of eq. system 2)."""
    if quick:
        return {"n_values": 5, "n_transient": 3000.0, "n_record": 1500.0, "directions": ("up",)}
    return {"n_values": 81, "n_transient": 20000.0, "n_record": 8000.0, "directions": ("up", "down")}


def main(out_dir, quick: bool = False) -> dict:
    """Write ``bif_chaos_ex2.png``; return it and the distinct section points per window and Omega."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    sweep = _sweep(quick)
    rom = reduce(beam(eps=EPS), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    field = rom.cartesian
    fig, axes = plt.subplots(2, 1, figsize=(6, 7))
    distinct = []
    for ax, (lo, hi, component, label) in zip(axes, WINDOWS):
        start = rom.initial_fixed_point(lo, EPS)
        start = start + 1e-2 * np.max(np.abs(start)) * np.ones(start.size)  # off the unstable orbit
        diagram = attractor_diagram(
            field, [lo, EPS], "Omega", np.linspace(lo, hi, sweep["n_values"]), [start],
            Observable.component(component, field.dim), n_transient=sweep["n_transient"],
            n_record=sweep["n_record"], directions=sweep["directions"], distinct_rtol=1e-3,
        )
        counts = {}
        for branch in diagram.branches:
            color = "b" if branch.direction == "up" else "r"
            for sample in branch.samples:
                ax.plot(np.full(sample.points.size, sample.value), sample.points, ".", color=color,
                        markersize=1.5)
                counts.setdefault(round(sample.value, 8), []).append(sample.n_distinct)
        distinct.append(counts)
        ax.ticklabel_format(axis="x", useOffset=False)
        ax.set_xlabel(r"$\Omega$")
        ax.set_ylabel(label)
    axes[0].set_title("ROM attractors, curved beam, $\\epsilon$ = 0.01, O(3)")
    path = out / "bif_chaos_ex2.png"
    save_figure(fig, path)
    return {"figures": [path], "n_distinct": distinct}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG")
    parser.add_argument("--quick", action="store_true", help="reduced settings")
    args = parser.parse_args()
    for k, counts in enumerate(main(args.out, quick=args.quick)["n_distinct"]):
        for omega, n in counts.items():
            print(f"window {k + 1}: Omega = {omega:.6f}: distinct section points {n}")
