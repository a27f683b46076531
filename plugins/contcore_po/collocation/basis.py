"""Lagrange basis on one mesh interval with Gauss-Legendre collocation nodes.

On the reference interval ``s in [0, 1]`` the state is the degree-``ncol`` polynomial

.. math:: x(s) = \\sum_{j=0}^{ncol} x_j \\, \\ell_j(s), \\qquad
          \\ell_j(s) = \\prod_{m \\ne j} \\frac{s - b_m}{b_j - b_m},

through the equispaced base points ``b_j = j / ncol``.  The collocation equations are
imposed at the ``ncol`` Gauss-Legendre nodes ``c_k`` (roots of the shifted Legendre
polynomial of degree ``ncol``), which makes the scheme superconvergent of order
``2 ncol`` at the mesh points (de Boor & Swartz 1973).
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly_float
from contcore.errors import ProblemSpecError


def lagrange_values(base: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Values ``l_j(s_k)`` of the Lagrange polynomials through ``base``; shape ``(len(s), len(base))``."""
    s = np.asarray(s, float)[:, None]
    out = np.ones((s.shape[0], base.size))
    for j, bj in enumerate(base):
        for m, bm in enumerate(base):
            if m != j:
                out[:, j] *= (s[:, 0] - bm) / (bj - bm)
    return out


def lagrange_derivatives(base: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Derivatives ``l_j'(s_k)``; shape ``(len(s), len(base))``.

    Uses ``l_j' = sum_{m != j} 1/(b_j - b_m) prod_{l != j, m} (s - b_l)/(b_j - b_l)``,
    which stays finite at the base points (unlike the logarithmic-derivative form).
    """
    s = np.asarray(s, float)
    out = np.zeros((s.size, base.size))
    for j, bj in enumerate(base):
        for m, bm in enumerate(base):
            if m == j:
                continue
            term = np.full(s.size, 1.0 / (bj - bm))
            for l, bl in enumerate(base):
                if l not in (j, m):
                    term *= (s - bl) / (bj - bl)
            out[:, j] += term
    return out


def highest_derivative(base: np.ndarray) -> np.ndarray:
    """The constant ``ncol``-th derivatives ``l_j^{(ncol)} = ncol! / prod_{m != j}(b_j - b_m)``."""
    ncol = base.size - 1
    out = np.empty(base.size)
    for j, bj in enumerate(base):
        out[j] = float(np.prod([bj - bm for m, bm in enumerate(base) if m != j]))
    return np.prod(np.arange(1, ncol + 1, dtype=float)) / out


@frozen(eq=False)
class CollocationBasis:
    """Base points, Gauss nodes and the Lagrange matrices of one interval.

    Parameters
    ----------
    ncol : int
        Polynomial degree and number of collocation nodes per interval (1 <= ncol <= 10).

    Attributes
    ----------
    base : (ncol + 1,) array
        Equispaced base points ``b_j`` in ``[0, 1]``.
    nodes : (ncol,) array
        Gauss-Legendre nodes ``c_k`` in ``(0, 1)``.
    weights : (ncol,) array
        Gauss weights on ``[0, 1]`` (they sum to 1).
    values : (ncol, ncol + 1) array
        ``l_j(c_k)``.
    derivatives : (ncol, ncol + 1) array
        ``l_j'(c_k)`` (derivative with respect to ``s``).
    nodal_bound : float
        ``max_{s in [0, 1]} prod_j |s - b_j|``, the constant of the interpolation-error bound.
    highest : (ncol + 1,) array
        The constant ``ncol``-th derivatives ``l_j^{(ncol)}`` (:func:`highest_derivative`), read
        by the mesh's error indicators at every point.
    """

    ncol: int = field()
    base: np.ndarray = field(init=False)
    nodes: np.ndarray = field(init=False)
    weights: np.ndarray = field(init=False)
    values: np.ndarray = field(init=False)
    derivatives: np.ndarray = field(init=False)
    nodal_bound: float = field(init=False)
    highest: np.ndarray = field(init=False)

    @ncol.validator
    def _check_ncol(self, _, value):
        if not isinstance(value, (int, np.integer)) or not 1 <= value <= 10:
            raise ProblemSpecError(
                f"CollocationBasis: `ncol` = {value!r} must be an integer in [1, 10]; "
                "4 is the usual choice"
            )

    def __attrs_post_init__(self):
        base = np.linspace(0.0, 1.0, self.ncol + 1)
        g, w = np.polynomial.legendre.leggauss(self.ncol)
        nodes = 0.5 * (g + 1.0)
        object.__setattr__(self, "base", readonly_float(base))
        object.__setattr__(self, "nodes", readonly_float(nodes))
        object.__setattr__(self, "weights", readonly_float(0.5 * w))
        object.__setattr__(self, "values", readonly_float(lagrange_values(base, nodes)))
        object.__setattr__(self, "derivatives", readonly_float(lagrange_derivatives(base, nodes)))
        s = np.linspace(0.0, 1.0, 4001)  # the maximum is attained inside an interval of b
        bound = float(np.max(np.abs(np.prod(s[:, None] - base[None, :], axis=1))))
        object.__setattr__(self, "nodal_bound", bound)
        object.__setattr__(self, "highest", readonly_float(highest_derivative(base)))
