"""Paper Fig. system3: schematic of the shallow shell (Sect. 5.1).

Draws the finite-element model the paper's shell analyses run on, read from the model itself
(``shell().fe_model``): the 400 flat triangles of the cylindrical panel in 3D (rise
exaggerated) and in plan, the nodes of the two supported short ends (translations fixed),
the load point (the node where ``f_ext`` is non-zero) and the output nodes ``z_out1`` and
``z_out2`` (the nodes whose vertical DOF the outputs read). Returns the counts of nodes,
triangles and free DOFs and the plan coordinates of the marked nodes.

Run ``python examples/fig_system3.py --out figures`` (about 2 s: one ``shell()`` build);
``--quick`` changes nothing (the figure is cheap).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_shell import shell  # noqa: E402

DOFS_PER_NODE = 6
VERTICAL = 2
Z_EXAGGERATION = 5.0  # the rise (0.041 m) is 2 % of the length: drawn 5x taller


def _node_of_free_index(numbering: np.ndarray, index: int) -> int:
    (global_dof,) = np.flatnonzero(numbering == index)
    return int(global_dof // DOFS_PER_NODE)


def marked_nodes(system) -> dict:
    """Node of the load and of each output, from the model's load vector and output weights."""
    numbering = system.fe_model.numbering
    load = np.flatnonzero(system.forcing.amplitude_cos)
    nodes = {"load": _node_of_free_index(numbering, int(load[0]))}
    for name in system.outputs:
        nodes[name] = _node_of_free_index(numbering, int(np.argmax(np.abs(system.output_weights(name)))))
    return nodes


def main(out_dir, quick: bool = False) -> dict:
    """Write ``system3.png``; return it with the mesh counts and the marked nodes' coordinates."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    system = shell()
    mesh = system.fe_model.mesh
    xyz = np.array(mesh.nodes)
    marks = marked_nodes(system)
    supported = np.asarray(mesh.supported_nodes)
    style = {"load": ("v", "r", "load F (+Z)"), "z_out1": ("o", "b", r"$z_{out1}$"),
             "z_out2": ("s", "g", r"$z_{out2}$")}

    fig = plt.figure(figsize=(12, 5))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d", computed_zorder=False)  # markers over the facets
    shown = xyz * np.array([1.0, 1.0, Z_EXAGGERATION])
    ax3.add_collection3d(Poly3DCollection(shown[mesh.triangles], facecolor=(0.85, 0.85, 0.95),
                                          edgecolor="k", linewidth=0.3, zorder=1))
    ax3.scatter(*shown[supported].T, color="k", marker="^", s=12, label="supported (u = 0)")
    for name, node in marks.items():
        marker, color, label = style[name]
        size = 120 if name == "load" else 50
        ax3.scatter(*shown[node], color=color, marker=marker, s=size, label=label, depthshade=False, zorder=10)
    ax3.set_xlim(0, 1)
    ax3.set_ylim(0, 2)
    ax3.set_zlim(0, 0.5)
    ax3.set_box_aspect((1, 2, 0.5))
    ax3.set_xlabel("X [m] (H)")
    ax3.set_ylabel("Y [m] (L)")
    ax3.set_zlabel(f"Z [m] x {Z_EXAGGERATION:g}")
    ax3.set_title(f"{mesh.n_elements} facets, {mesh.n_nodes} nodes, n = {system.n} DOF")
    ax3.legend(fontsize=7, loc="upper left")

    ax = fig.add_subplot(1, 2, 2)
    ax.triplot(xyz[:, 1], xyz[:, 0], mesh.triangles, color="0.4", linewidth=0.5)
    ax.plot(xyz[supported, 1], xyz[supported, 0], "k^", markersize=4, label="supported ends")
    for name, node in marks.items():
        marker, color, label = style[name]
        ax.plot(xyz[node, 1], xyz[node, 0], marker, color=color, markersize=11 if name == "load" else 7,
                markerfacecolor="none" if name == "load" else color, markeredgewidth=2, label=label)
    ax.set_aspect("equal")
    ax.set_xlabel("Y [m] (along L, curved)")
    ax.set_ylabel("X [m] (across H)")
    ax.set_title(f"plan; rise w = {system.parameters['rise']} m")
    ax.legend(fontsize=7, loc="upper right", bbox_to_anchor=(1.0, 1.35), ncol=2)
    path = out / "system3.png"
    save_figure(fig, path)
    return {"figures": [path], "n_nodes": mesh.n_nodes, "n_elements": mesh.n_elements, "n_dof": system.n,
            "n_supported_nodes": int(supported.size),
            "marked": {name: tuple(float(c) for c in xyz[node]) for name, node in marks.items()}}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG")
    parser.add_argument("--quick", action="store_true", help="same as the full run")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"{result['n_elements']} facets, {result['n_nodes']} nodes, {result['n_dof']} DOF")
    for name, xyz in result["marked"].items():
        print(f"{name}: (X, Y, Z) = ({xyz[0]:.3f}, {xyz[1]:.3f}, {xyz[2]:.4f}) m")
