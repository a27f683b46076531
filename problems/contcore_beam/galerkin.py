r"""Closed-form Galerkin integrals of the pinned-pinned shallow curved beam (paper Appendix B).

Basis (paper eq. Galerkin): :math:`\Phi_j(\xi) = \sqrt 2 \sin(j \pi \xi)`, ``j = 1..n``, which
satisfies :math:`\Phi_j = \Phi_j'' = 0` at both ends and is orthonormal on ``[0, 1]``.
Initial shape :math:`\varphi_0(\xi) = 4 a_0 \xi (1 - \xi)`, so :math:`\varphi_0'' = -8 a_0`.
The integrals of eq. (matrix) then have closed forms (derivation in ``docs/problems/beam.md``):

.. math::

    M_{ij} &= \int_0^1 \Phi_i \Phi_j = \delta_{ij}, \qquad
    K_{ij} = \int_0^1 \Phi_i \Phi_j'''' = (j\pi)^4 \delta_{ij}, \qquad
    B_{ij} = \int_0^1 \Phi_i \Phi_j'' = -(j\pi)^2 \delta_{ij}, \\
    d_j &= \int_0^1 \Phi_j \varphi_0'' = -8\sqrt 2\, a_0 \frac{1 - (-1)^j}{j \pi}, \qquad
    H = \kappa\, d\, d^T .

Everything here is dimensionless (paper eq. overL).
"""

from __future__ import annotations

import numpy as np


def mode_numbers(n: int) -> np.ndarray:
    """``j = 1..n`` as floats."""
    return np.arange(1, n + 1, dtype=float)


def mode_shapes(n: int, xi) -> np.ndarray:
    r"""``Phi_j(xi) = sqrt(2) sin(j pi xi)``, shape ``(n,) + shape(xi)``."""
    return np.sqrt(2.0) * np.sin(np.multiply.outer(mode_numbers(n) * np.pi, np.asarray(xi, float)))


def bending_stiffness(n: int) -> np.ndarray:
    r"""Diagonal of ``K``: ``(j pi)^4``."""
    return (mode_numbers(n) * np.pi) ** 4


def second_derivative_diagonal(n: int) -> np.ndarray:
    r"""Diagonal of ``B``: ``-(j pi)^2`` (``Phi_j'' = -(j pi)^2 Phi_j``)."""
    return -((mode_numbers(n) * np.pi) ** 2)


def curvature_load(n: int, a0: float) -> np.ndarray:
    r"""``d_j = -8 sqrt(2) a0 (1 - (-1)^j) / (j pi)``: zero for even (antisymmetric) modes."""
    j = mode_numbers(n)
    return -8.0 * np.sqrt(2.0) * a0 * (1.0 - (-1.0) ** j) / (j * np.pi)


def linear_stiffness(n: int, kappa: float, a0: float) -> np.ndarray:
    r"""``K + H = diag((j pi)^4) + kappa d d^T``, the stiffness about the curved shape."""
    d = curvature_load(n, a0)
    return np.diag(bending_stiffness(n)) + kappa * np.outer(d, d)


def point_load(n: int, F: float, xi0: float) -> np.ndarray:
    r"""``f_j = F Phi_j(xi0)``: projection of the point load ``F delta(xi - xi0)``."""
    return F * mode_shapes(n, xi0)
