"""Paper Fig. FulltoROM: the computational framework as a flow chart, naming contcore's functions.

Full system -> SSM reduction -> 4-dimensional ROM (polar/Cartesian) -> its fixed points,
limit cycles and chaotic attractors -> periodic orbits, invariant tori (quasi-periodic orbits)
and chaotic attractors of the full system -> their bifurcations; the full system's own
collocation/shooting/integration checks the predictions. Every box names the contcore
function(s) doing that step; :data:`STEPS` holds them as dotted paths and the test imports
each one, so the chart cannot name a function that does not exist.

Nothing is computed: ``python examples/fig_FulltoROM.py --out figures`` takes about a second;
``--quick`` changes nothing.
"""

from __future__ import annotations

import argparse
import importlib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyBboxPatch  # noqa: E402
import numpy as np  # noqa: E402

# key: (title, dotted paths of the functions doing the step, (x, y) centre, colour)
STEPS = {
    "full": ("Full system  $M\\ddot x + C\\dot x + Kx + f(x) = \\epsilon F\\cos\\Omega t$\n(2n-dimensional)",
             ("contcore_model.MechanicalSystem", "contcore_oscillators.two_dof"), (0.27, 0.91), "#dddddd"),
    "ssm": ("SSM reduction: parametrisation method,\n1:2 internal resonance",
            ("contcore_ssm.reduce", "contcore_ssm.linear_spectrum"), (0.75, 0.91), "#cfe2f3"),
    "rom": ("SSM-based ROM (4-dim., polar / Cartesian)",
            ("contcore_ssm.ReducedModel",), (0.75, 0.745), "#cfe2f3"),
    "fp": ("fixed points of the ROM",
           ("contcore_ep.equilibrium_problem", "contcore_recipes.frc_po"), (0.17, 0.58), "#fff2cc"),
    "lc": ("limit cycles of the ROM",
           ("contcore_po.cycles_from_hopf", "contcore_recipes.frc_qo", "contcore_po.doubled_cycles"),
           (0.5, 0.58), "#fff2cc"),
    "ca": ("chaotic attractors of the ROM",
           ("contcore_recipes.rom_attractors", "contcore_dynamics.integrate"), (0.83, 0.58), "#fff2cc"),
    "po": ("periodic orbits (period $2\\pi/\\Omega$)",
           ("contcore_ssm.ReducedModel.periodic_orbit", "contcore_recipes.add_orbit_amplitudes"),
           (0.17, 0.40), "#d9ead3"),
    "qo": ("quasi-periodic orbits on 2-tori",
           ("contcore_ssm.ReducedModel.torus", "contcore_ssm.ReducedModel.poincare_points",
            "contcore_recipes.add_torus_amplitudes"), (0.5, 0.40), "#d9ead3"),
    "ch": ("chaotic attractors of the full system",
           ("contcore_ssm.ReducedModel.trajectory", "contcore_dynamics.lyapunov_spectrum",
            "contcore_dynamics.power_spectral_density"), (0.83, 0.40), "#d9ead3"),
    "bp": ("SN / HB of fixed points\n= SN / NS of periodic orbits",
           ("contcore_ep.fold_curve", "contcore_ep.hopf_curve"), (0.17, 0.20), "#f4cccc"),
    "bq": ("SN / PD / Tinf of cycles\n= SN / PD / homoclinic of tori",
           ("contcore_po.cycle_fold_curve", "contcore_po.pd_curve", "contcore_recipes.tinf_curve"),
           (0.5, 0.20), "#f4cccc"),
    "bc": ("PD cascade to chaos\n(attractor diagram)",
           ("contcore_recipes.period_doubling_cascade", "contcore_dynamics.attractor_diagram"),
           (0.83, 0.20), "#f4cccc"),
    "ref": ("full-system reference (checks every prediction):\ncollocation, shooting, integration",
            ("contcore_recipes.frc_po_full", "contcore_dynamics.shoot",
             "contcore_dynamics.stroboscopic_section"), (0.27, 0.745), "#eeeeee"),
}
# (from, to, label on the arrow)
ARROWS = (
    ("full", "ssm", ""),
    ("ssm", "rom", ""),
    ("rom", "fp", ""),
    ("rom", "lc", ""),
    ("rom", "ca", ""),
    ("fp", "po", "map back"),
    ("lc", "qo", "map back"),
    ("ca", "ch", "map back"),
    ("po", "bp", ""),
    ("qo", "bq", ""),
    ("ch", "bc", ""),
    ("full", "ref", ""),
)
WIDTH = {"full": 0.44, "ssm": 0.4, "rom": 0.4, "ref": 0.44}
BOX_W, BOX_H = 0.31, 0.13


def resolve(dotted: str):
    """The object named by ``dotted`` (``package.attr.attr``), as ``from package import attr`` finds it.

    An attribute of a package wins over a submodule of the same name (``contcore_ep.fold_curve``
    is the function exported by ``contcore_ep``, not the module ``fold_curve.py``); a missing name
    raises ``AttributeError`` / ``ImportError``.
    """
    parts = dotted.split(".")
    obj = importlib.import_module(parts[0])
    for k, name in enumerate(parts[1:], start=1):
        if hasattr(obj, name):
            obj = getattr(obj, name)
        elif isinstance(obj, type(importlib)):
            obj = importlib.import_module(".".join(parts[: k + 1]))
        else:
            raise AttributeError(f"{'.'.join(parts[:k])} has no attribute {name!r}")
    return obj


def _box(ax, key):
    title, functions, (x, y), colour = STEPS[key]
    w = WIDTH.get(key, BOX_W)
    h = BOX_H
    ax.add_patch(FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.008",
                                facecolor=colour, edgecolor="k", linewidth=0.8))
    ax.text(x, y + h / 2 - 0.012, title, ha="center", va="top", fontsize=7.2, weight="bold")
    names = "\n".join(functions)
    ax.text(x, y - h / 2 + 0.01, names, ha="center", va="bottom", fontsize=6.2, family="monospace",
            color="#1f3b73")


def _edge(key):
    _, _, (x, y), _ = STEPS[key]
    return x, y, WIDTH.get(key, BOX_W) / 2, BOX_H / 2 + 0.008


def _arrow(ax, a, b, label):
    xa, ya, wa, ha = _edge(a)
    xb, yb, wb, hb = _edge(b)
    if abs(ya - yb) < 1e-9:  # same row: side to side
        start = (xa + np.sign(xb - xa) * wa, ya)
        end = (xb - np.sign(xb - xa) * wb, yb)
    else:  # downwards
        start, end = (float(np.clip(xb, xa - 0.8 * wa, xa + 0.8 * wa)), ya - ha), (xb, yb + hb)
    ax.annotate("", xy=end, xytext=start, arrowprops=dict(arrowstyle="-|>", lw=1.0, color="k"))
    if label:
        mx, my = 0.5 * (start[0] + end[0]), 0.5 * (start[1] + end[1])
        same_row = abs(ya - yb) < 1e-9
        ax.text(mx if same_row else mx + 0.01, my - 0.012 if same_row else my, label, fontsize=6.5,
                style="italic", ha="center" if same_row else "left", va="top" if same_row else "center")


def main(out_dir, quick: bool = False) -> dict:
    """Write ``FulltoROM.png``; return it with the dotted names of every function the chart shows."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(10, 7.2))
    ax.set_xlim(0, 1)
    ax.set_ylim(0.1, 1.0)
    ax.axis("off")
    for key in STEPS:
        _box(ax, key)
    for a, b, label in ARROWS:
        _arrow(ax, a, b, label)
    ax.set_title("contcore: bifurcation analysis of 1:2 internally resonant systems via SSM reduction",
                 fontsize=10)
    path = out / "FulltoROM.png"
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)
    functions = [f for _, names, _, _ in STEPS.values() for f in names]
    return {"figures": [path], "functions": functions}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG")
    parser.add_argument("--quick", action="store_true", help="no effect (nothing is computed)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"{len(result['functions'])} functions named in {result['figures'][0]}")
