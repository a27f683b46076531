r"""Structured triangle mesh of a cylindrical (shallow) panel.

The panel spans ``0 <= X <= width`` (straight direction) and ``0 <= Y <= length`` (curved
direction); its mid-surface is the circular arc

.. math:: Z(Y) = R\cos\!\Big(\arcsin\frac{Y - L/2}{R}\Big) - R\cos\theta_0,\qquad
          R = \frac{w^2 + (L/2)^2}{2 w},\quad \theta_0 = \arcsin\frac{L/2}{R},

so ``Z = 0`` on the supported ends ``Y = 0, L`` and ``Z = w`` (the rise) at ``Y = L/2``
(spec shell_fe.md, Sect. 2).  Nodes are evenly spaced in plan, ``p = j (n_width + 1) + i``
with ``X_i = i width / n_width`` and ``Y_j = length - j length / n_length`` (Y decreases
with ``j``).  Cell ``(j, i)`` with corners ``a = p(j, i)``, ``b = p(j, i+1)``,
``c = p(j+1, i)``, ``d = p(j+1, i+1)`` gives the triangles ``(a, d, b)`` and ``(a, c, d)``,
both counter-clockwise seen from +Z.  The node order matters: the facet's local x-axis is
its first edge, and the lumped mass treats node 1 differently.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore_shell.readonly import readonly_array, readonly_int_array



@frozen(kw_only=True, eq=False)
class PanelMesh:
    """Nodes, triangles and the two supported edges of a panel mesh.

    Parameters
    ----------
    nodes : (n_nodes, 3) float array
        Global coordinates ``(X, Y, Z)`` [m].
    triangles : (n_elements, 3) int array
        Node indices of each facet, counter-clockwise seen from +Z.
    supported_nodes : (k,) int array
        Nodes on the two short ends ``Y = 0`` and ``Y = length``.
    """

    nodes: np.ndarray = field(converter=readonly_array)
    triangles: np.ndarray = field(converter=readonly_int_array)
    supported_nodes: np.ndarray = field(converter=readonly_int_array)

    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return self.nodes.shape[0]

    @property
    def n_elements(self) -> int:
        """Number of triangular facets."""
        return self.triangles.shape[0]

    def nearest_node(self, x: float, y: float) -> int:
        """Index of the node nearest to the plan point ``(X, Y) = (x, y)`` [m]."""
        d2 = (self.nodes[:, 0] - x) ** 2 + (self.nodes[:, 1] - y) ** 2
        return int(np.argmin(d2))


def _check_positive(name: str, value: float) -> None:
    if not np.isfinite(value) or value <= 0:
        raise ProblemSpecError(f"cylindrical_panel: `{name}` = {value!r} must be a positive finite number")


def arc_height(y: np.ndarray, length: float, rise: float) -> np.ndarray:
    """Height ``Z(Y)`` [m] of the circular mid-line through ``(0, 0)``, ``(L/2, w)``, ``(L, 0)``."""
    radius = (rise**2 + (length / 2) ** 2) / (2 * rise)
    theta0 = np.arcsin((length / 2) / radius)
    return radius * np.cos(np.arcsin((np.asarray(y) - length / 2) / radius)) - radius * np.cos(theta0)


def cylindrical_panel(
    length: float = 2.0, width: float = 1.0, rise: float = 0.041, n_width: int = 10, n_length: int = 20
) -> PanelMesh:
    """Mesh a cylindrical panel of plan ``width x length`` [m] and mid-line rise ``rise`` [m].

    Parameters
    ----------
    length : float
        Curved (supported-to-supported) length ``L`` along global Y [m].
    width : float
        Straight width ``H`` along global X [m].
    rise : float
        Height ``w`` of the mid-line above the supported ends [m].
    n_width, n_length : int
        Number of cells across X and along Y; ``2 n_width n_length`` triangles.

    Returns
    -------
    PanelMesh
        ``(n_width + 1)(n_length + 1)`` nodes in the order of the module docstring.
    """
    for name, value in (("length", length), ("width", width), ("rise", rise)):
        _check_positive(name, value)
    if rise >= length / 2:
        raise ProblemSpecError(
            f"cylindrical_panel: `rise` = {rise!r} must be below length / 2 = {length / 2!r} "
            "for the arc to be a shallow panel over the plan"
        )
    for name, value in (("n_width", n_width), ("n_length", n_length)):
        if int(value) != value or value < 1:
            raise ProblemSpecError(f"cylindrical_panel: `{name}` = {value!r} must be a positive integer")
    n_width, n_length = int(n_width), int(n_length)
    i, j = np.meshgrid(np.arange(n_width + 1), np.arange(n_length + 1))
    x = (i * width / n_width).ravel()
    y = (length - j * length / n_length).ravel()
    nodes = np.column_stack([x, y, arc_height(y, length, rise)])
    jc, ic = np.meshgrid(np.arange(n_length), np.arange(n_width), indexing="ij")
    a = (jc * (n_width + 1) + ic).ravel()
    b, c, d = a + 1, a + n_width + 1, a + n_width + 2
    triangles = np.empty((2 * a.size, 3), dtype=np.int64)
    triangles[0::2] = np.column_stack([a, d, b])
    triangles[1::2] = np.column_stack([a, c, d])
    first_row = np.arange(n_width + 1)
    supported = np.concatenate([first_row, first_row + n_length * (n_width + 1)])
    return PanelMesh(nodes=nodes, triangles=triangles, supported_nodes=supported)
