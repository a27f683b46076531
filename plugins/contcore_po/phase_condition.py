"""Integral phase condition against the previous accepted orbit.

Autonomous orbits are invariant under time shifts; the shift is fixed by

.. math:: \\int_0^1 \\langle x(\\tau) - x_{prev}(\\tau), \\dot x_{prev}(\\tau) \\rangle \\, d\\tau = 0,

the condition that minimises the L2 distance to the previous orbit over shifts (Doedel,
AUTO manual Sect. 6; COCO ``po``).  Gauss quadrature at the collocation nodes turns it into
one linear equation ``a . x = a . x_prev``; the kernel's ``update`` hook recomputes ``a``
after every accepted point.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly_float
from contcore_po.collocation.mesh import Mesh


@frozen(eq=False)
class PhaseCondition:
    """The discrete phase condition ``weights . x - offset = 0``.

    Attributes
    ----------
    weights : (N dim,) array
        ``a``, the quadrature of ``<., x_prev'>`` over the mesh (rows of the base-point states).
    offset : float
        ``a . x_prev``.
    """

    weights: np.ndarray = field(converter=readonly_float)
    offset: float

    @classmethod
    def from_orbit(cls, mesh: Mesh, x_prev: np.ndarray) -> "PhaseCondition":
        """Weights from the previous orbit's base-point states ``x_prev`` (N, dim).

        ``a_{ij} = sum_k w_k l_j(c_k) sum_{j'} l_{j'}'(c_k) x_prev_{ij'}``, summed over the
        intervals sharing a base point (``d tau`` and the ``1 / h_i`` of the derivative cancel).
        """
        basis = mesh.basis
        ntst, ncol = mesh.ntst, mesh.ncol
        slope = basis.derivatives @ mesh.interval_states(x_prev)  # (ntst, ncol, dim)
        local = (basis.values.T * basis.weights) @ slope  # (ntst, ncol + 1, dim)
        weights = np.zeros_like(x_prev)
        # base points 0 .. ncol - 1 of every interval, then each interval's last point, which
        # is the next interval's first (two terms: the sum does not depend on their order)
        weights[:-1].reshape(ntst, ncol, -1)[...] = local[:, :ncol]
        weights[ncol::ncol] += local[:, ncol]
        weights = weights.ravel()
        return cls(weights, float(weights @ x_prev.ravel()))

    def residual(self, x_flat: np.ndarray) -> np.ndarray:
        """``[a . x - offset]``."""
        return np.array([self.weights @ x_flat - self.offset])
