r"""Normal-form coefficients at codimension-two points of equilibria (Kuznetsov 2004, Ch. 8).

``B(u, v) = f_xx[u, v]`` and ``C(u, v, w) = f_xxx[u, v, w]`` come from differences of ``f_x``
(:mod:`contcore_model.directional_derivatives`); ``A = f_x`` at the point.

* Cusp (``CP`` on a fold curve): ``A q = 0``, ``A^T p = 0``, ``<p, q> = 1``, ``|q| = 1``;
  ``h_2`` solves ``A h_2 = -B(q, q)``, ``<p, h_2> = 0`` (consistent there, as
  ``<p, B(q, q)> = 0`` at a cusp).  The restriction to the center manifold is
  ``w' = c w^3 + O(w^4)`` with

  .. math:: c = \tfrac16 \langle p, C(q, q, q) + 3 B(q, h_2) \rangle

  (Kuznetsov 2004, Eq. (8.23)).
* Bogdanov-Takens (``BT``): the Jordan chains ``A q_0 = 0``, ``A q_1 = q_0`` and
  ``A^T p_1 = 0``, ``A^T p_0 = p_1`` with ``<p_0, q_0> = <p_1, q_1> = 1``,
  ``<p_0, q_1> = <p_1, q_0> = 0``; the normal form ``w_0' = w_1``,
  ``w_1' = a w_0^2 + b w_0 w_1`` has

  .. math:: a = \tfrac12 \langle p_1, B(q_0, q_0) \rangle, \qquad
            b = \langle p_0, B(q_0, q_0) \rangle + \langle p_1, B(q_0, q_1) \rangle

  (Kuznetsov 2004, Eq. (8.52)); ``a b != 0`` is the nondegeneracy condition, ``sign(a b)``
  decides on which side the homoclinic and the Hopf curves lie.  ``q_0`` is normalised to
  unit length with its largest component positive and ``q_1`` orthogonal to it, which fixes
  the scaling and the sign of ``(a, b)``.
* Bautin (``GH`` on a Hopf curve): the first Lyapunov coefficient ``l_1`` is the column
  ``hopf.l1`` (:mod:`contcore_ep.lyapunov_coefficient`); its zero is the point.
"""

from __future__ import annotations

import numpy as np
from attrs import frozen

from contcore.errors import ProblemSpecError
from contcore_model.directional_derivatives import bilinear, third_along
from contcore_model.vector_field import VectorField

#: largest |A q| / |A| accepted for the null vector (a point off the curve is refused)
NULL_TOLERANCE = 1e-6


@frozen(kw_only=True)
class BogdanovTakens:
    """Coefficients ``a`` (of ``w_0^2``) and ``b`` (of ``w_0 w_1``) of the BT normal form."""

    a: float
    b: float


def _dense_jacobian(field: VectorField, x, p) -> np.ndarray:
    A = field.jacobian_x(np.asarray(x, float), np.asarray(p, float))
    return A.toarray() if hasattr(A, "toarray") else np.asarray(A, float)


def _null_vector(A: np.ndarray, what: str) -> np.ndarray:
    _, sv, vt = np.linalg.svd(A)
    if sv[-1] > NULL_TOLERANCE * max(1.0, sv[0]):
        raise ProblemSpecError(
            f"{what}: f_x is not singular here (smallest singular value {sv[-1]:.3g}); pass a "
            "labelled point of the curve")
    return vt[-1]


def _bordered_solve(A: np.ndarray, rhs: np.ndarray, column: np.ndarray, row: np.ndarray) -> np.ndarray:
    """``h`` with ``A h = rhs`` and ``<row, h> = 0`` for a singular ``A`` and ``rhs`` in its
    range, from ``[[A, column], [row^T, 0]]`` (``column`` outside the range of ``A``, ``row``
    not orthogonal to its null vector; the border's multiplier then vanishes)."""
    n = A.shape[0]
    bordered = np.block([[A, column.reshape(-1, 1)], [row.reshape(1, -1), np.zeros((1, 1))]])
    return np.linalg.solve(bordered, np.append(rhs, 0.0))[:n]


def cusp_coefficient(field: VectorField, x, p) -> float:
    """``c`` of the module docstring at a cusp point ``(x, p)`` of equilibria."""
    x, p = np.asarray(x, float), np.asarray(p, float)
    A = _dense_jacobian(field, x, p)
    q = _null_vector(A, "cusp_coefficient")
    adj = _null_vector(A.T, "cusp_coefficient")
    adj = adj / (adj @ q)
    h2 = _bordered_solve(A, -bilinear(field, x, p, q, q), adj, adj)  # <p, h2> = 0
    return float(adj @ (third_along(field, x, p, q, q) + 3.0 * bilinear(field, x, p, q, h2)) / 6.0)


def jordan_chain(A: np.ndarray, what: str = "jordan_chain"):
    """``(q_0, q_1, p_1)`` at a Bogdanov-Takens point: ``A q_0 = 0`` (unit, largest component
    positive), ``A q_1 = q_0`` with ``<q_0, q_1> = 0``, ``A^T p_1 = 0`` with ``<p_1, q_1> = 1``."""
    q0 = _null_vector(A, what)
    q0 = q0 * np.sign(q0[int(np.argmax(np.abs(q0)))])  # (a, b) and (-a, -b) differ by q0 -> -q0
    p1 = _null_vector(A.T, what)
    if abs(p1 @ q0) > 1e-6:
        raise ProblemSpecError(
            f"{what}: the zero eigenvalue is simple here (<p, q> = {p1 @ q0:.3g} != 0); pass a BT point")
    # borders: a column outside the range (range A = p1^perp, range A^T = q0^perp) and a
    # row not orthogonal to the null space keep the bordered matrices regular
    q1 = _bordered_solve(A, q0, p1, q0)          # A q1 = q0, <q0, q1> = 0
    return q0, q1, p1 / (p1 @ q1)                # <p1, q1> = 1


def bogdanov_takens_coefficients(field: VectorField, x, p) -> BogdanovTakens:
    """``(a, b)`` of the module docstring at a Bogdanov-Takens point ``(x, p)``."""
    x, p = np.asarray(x, float), np.asarray(p, float)
    A = _dense_jacobian(field, x, p)
    q0, q1, p1 = jordan_chain(A, "bogdanov_takens_coefficients")
    p0 = _bordered_solve(A.T, p1, q0, q1)        # A^T p0 = p1, <p0, q1> = 0
    # then <p0, q0> = <p0, A q1> = <p1, q1> = 1 and <p1, q0> = <p1, A q1> = 0
    b00 = bilinear(field, x, p, q0, q0)
    a = 0.5 * float(p1 @ b00)
    b = float(p0 @ b00 + p1 @ bilinear(field, x, p, q0, q1))
    return BogdanovTakens(a=a, b=b)
