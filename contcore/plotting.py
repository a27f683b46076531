"""Branch plots in the paper's conventions.

Solid lines are stable parts (column ``n_unstable`` zero), dashed lines unstable parts;
special points are marked: circles SN, squares HB, diamonds PD, triangles NS, crosses BP,
stars Tinf.
"""

from __future__ import annotations

import numpy as np

from contcore.branch import Branch

MARKERS = {"SN": "o", "HB": "s", "PD": "D", "NS": "^", "BP": "x", "Tinf": "*", "UZ": "v", "EX": "P"}


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt.figure(figsize=(6, 4)).add_subplot(1, 1, 1)


def plot_branch(branch: Branch, x: str, y: str, ax=None, color="C0", label=None,
                stability: str = "n_unstable", markers: bool = True):
    """Plot column ``y`` against column ``x`` of ``branch``; return the axes.

    Parameters
    ----------
    branch : Branch
        The run to draw.
    x, y : str
        Column names (parameters, monitors, test columns such as ``amp.x1``).
    stability : str
        Column counting unstable eigenvalues/multipliers; solid where it is zero.
    """
    ax = _axes(ax)
    xs, ys = branch.column(x), branch.column(y)
    stable = branch.columns.get(stability, np.zeros(xs.size)) == 0
    first = True
    for flag in (True, False):
        masked = np.where(_extend(stable if flag else ~stable), ys, np.nan)
        ax.plot(xs, masked, color=color, linestyle="-" if flag else "--",
                label=label if first else None, linewidth=1.4)
        first = False
    if markers:
        for sp_ in branch.special_points:
            marker = MARKERS.get(sp_.kind)
            if marker is None:
                continue
            ax.plot(xs[sp_.index], ys[sp_.index], marker=marker, color="k", markersize=6,
                    markerfacecolor="none", linestyle="none")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    return ax


def _extend(mask: np.ndarray) -> np.ndarray:
    """Grow a mask by one point at each end of its runs so line pieces join up."""
    grown = mask.copy()
    grown[1:] |= mask[:-1]
    grown[:-1] |= mask[1:]
    return grown


def save_figure(ax, path) -> None:
    """Save ``ax``'s figure (or ``ax`` itself, a Figure) as PNG (tight layout, 130 dpi) and close it."""
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    fig = ax if isinstance(ax, Figure) else ax.figure
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
