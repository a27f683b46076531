"""Paper Fig. bif-chaos-ex1: attractor bifurcation diagram of the two oscillators' ROM.

The O(3) reduced model (eq. red-nonauto-th, Cartesian form) at eps = 0.01 is integrated at
Omega values in [1.0023, 1.0032]; after the transient, the maxima of q1 = rho1 cos(theta1)
(= Re z1) along the attractor are plotted (section q1' = 0, q1'' < 0 of the ROM). One point
is a period-1 limit cycle of the ROM (a torus of the full system), 2/4/8 points period-2/4/8
cycles, a cloud a chaotic attractor. Each value starts from the attractor of the previous one
(sweeps up and down). The paper shows a period-doubling cascade into chaos.

Run ``python examples/fig_bif_chaos_ex1.py --out figures`` (tens of minutes on 2 cores);
``--quick`` samples 6 values with short transients.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_dynamics import Observable, attractor_diagram  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

OMEGA_RANGE = (1.0023, 1.0032)
EPS = 0.01
START = np.array([0.01, 0.0, 0.0, 0.0])


def _sweep(quick: bool) -> dict:
    """Sampled values and ROM integration times (ROM time units; T_s is about 300)."""
    if quick:
        return {"values": np.linspace(*OMEGA_RANGE, 6), "n_transient": 6000.0, "n_record": 3000.0,
                "directions": ("up",)}
    return {"values": np.linspace(*OMEGA_RANGE, 91), "n_transient": 30000.0, "n_record": 15000.0,
            "directions": ("up", "down")}


def main(out_dir, quick: bool = False) -> dict:
    """Write ``bif_chaos_ex1.png``; return it and the number of distinct section points per Omega."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    sweep = _sweep(quick)
    rom = reduce(two_dof(eps=EPS), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    field = rom.cartesian
    diagram = attractor_diagram(
        field, [OMEGA_RANGE[0], EPS], "Omega", sweep["values"], [START],
        Observable.component(0, field.dim, name="Re z1"), n_transient=sweep["n_transient"],
        n_record=sweep["n_record"], directions=sweep["directions"], distinct_rtol=1e-3,
    )
    fig, ax = plt.subplots(figsize=(6, 4))
    colors = {"up": "b", "down": "r"}
    for branch in diagram.branches:
        for sample in branch.samples:
            ax.plot(np.full(sample.points.size, sample.value), sample.points, ".",
                    color=colors.get(branch.direction, "k"), markersize=1.5)
    ax.ticklabel_format(axis="x", useOffset=False)
    ax.set_xlabel(r"$\Omega$")
    ax.set_ylabel(r"max $\rho_1 \cos\theta_1$ on the attractor")
    ax.set_title("ROM attractors, two-dof, $\\epsilon$ = 0.01, O(3)")
    path = out / "bif_chaos_ex1.png"
    save_figure(fig, path)
    distinct = {}
    for branch in diagram.branches:
        for sample in branch.samples:
            distinct.setdefault(round(sample.value, 8), []).append(sample.n_distinct)
    return {"figures": [path], "n_distinct": distinct}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    for omega, counts in result["n_distinct"].items():
        print(f"Omega = {omega:.6f}: distinct section points {counts}")
