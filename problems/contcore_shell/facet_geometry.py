r"""Local frames and in-plane coordinates of flat triangular facets (all facets at once).

For a facet with global node positions ``X1, X2, X3`` (spec shell_fe.md, Sect. 4):

.. math:: e_x = \frac{X_2 - X_1}{|X_2 - X_1|},\quad
          e_z = \frac{(X_2 - X_1)\times(X_3 - X_1)}{|\cdot|},\quad e_y = e_z \times e_x,

and ``R`` has rows ``e_x, e_y, e_z``.  Local in-plane coordinates are taken relative to the
centroid (the element matrices are translation invariant; centring improves conditioning).
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore_shell.readonly import readonly_array



@frozen(kw_only=True, eq=False)
class FacetGeometry:
    """Geometry of ``E`` flat triangles in their local frames.

    Parameters
    ----------
    rotation : (E, 3, 3) float array
        ``R`` with rows ``e_x, e_y, e_z``; local vectors are ``R @ global``.
    xy : (E, 3, 2) float array
        Local in-plane coordinates of the three nodes, relative to the centroid [m].
    """

    rotation: np.ndarray = field(converter=readonly_array)
    xy: np.ndarray = field(converter=readonly_array)

    @property
    def n_elements(self) -> int:
        """Number of facets ``E``."""
        return self.xy.shape[0]

    @property
    def area(self) -> np.ndarray:
        """``A = (x21 y31 - x31 y21) / 2`` [m^2], positive for counter-clockwise nodes."""
        d21 = self.xy[:, 1] - self.xy[:, 0]
        d31 = self.xy[:, 2] - self.xy[:, 0]
        return 0.5 * (d21[:, 0] * d31[:, 1] - d31[:, 0] * d21[:, 1])

    def coordinate_differences(self) -> tuple[np.ndarray, np.ndarray]:
        """``(x_ij, y_ij)`` as (E, 3, 3) arrays, ``x_ij = x_i - x_j`` (0-based node labels)."""
        x, y = self.xy[:, :, 0], self.xy[:, :, 1]
        return x[:, :, None] - x[:, None, :], y[:, :, None] - y[:, None, :]

    @classmethod
    def from_local_coordinates(cls, xy: np.ndarray) -> "FacetGeometry":
        """Facets lying in the global XY plane with node coordinates ``xy`` of shape (E, 3, 2)."""
        xy = np.asarray(xy, dtype=float)
        rotation = np.broadcast_to(np.eye(3), (xy.shape[0], 3, 3))
        return cls.from_nodes(np.concatenate([xy, np.zeros(xy.shape[:2] + (1,))], axis=2), rotation)

    @classmethod
    def from_nodes(cls, positions: np.ndarray, rotation: np.ndarray | None = None) -> "FacetGeometry":
        """Frames and local coordinates from global node positions of shape (E, 3, 3).

        ``rotation`` overrides the frame (used for facets already given in local axes).
        """
        positions = np.asarray(positions, dtype=float)
        if positions.ndim != 3 or positions.shape[1:] != (3, 3):
            raise ProblemSpecError(
                f"FacetGeometry: `positions` has shape {positions.shape}, expected (E, 3, 3)"
            )
        if rotation is None:
            rotation = facet_frames(positions)
        centred = positions - positions.mean(axis=1, keepdims=True)
        local = np.einsum("eab,ekb->eka", rotation, centred)
        geometry = cls(rotation=rotation, xy=local[:, :, :2])
        bad = np.flatnonzero(geometry.area <= 0)
        if bad.size:
            raise ProblemSpecError(
                f"FacetGeometry: facets {bad[:5].tolist()} have non-positive area in their frame; "
                "nodes must be distinct and not collinear"
            )
        return geometry


def facet_frames(positions: np.ndarray) -> np.ndarray:
    """Rotation matrices ``R`` (E, 3, 3) of the facets with node positions (E, 3, 3)."""
    d21 = positions[:, 1] - positions[:, 0]
    d31 = positions[:, 2] - positions[:, 0]
    normal = np.cross(d21, d31)
    norm = np.linalg.norm(normal, axis=1)
    if np.any(norm == 0):
        raise ProblemSpecError("facet_frames: a facet has collinear nodes (zero area)")
    ez = normal / norm[:, None]
    ex = d21 / np.linalg.norm(d21, axis=1)[:, None]
    ey = np.cross(ez, ex)
    return np.stack([ex, ey, ez], axis=1)
