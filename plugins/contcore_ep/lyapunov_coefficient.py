r"""The first Lyapunov coefficient of a Hopf point (criticality; Bautin points where it vanishes).

At an equilibrium with ``A = f_x`` having eigenvalues ``+- i omega``, ``A q = i omega q`` with
``<q, q> = 1`` (which fixes the scale of ``l_1``; its sign is scale-free) and
``A^T p = -i omega p`` with ``<p, q> = conj(p)^T q = 1``,

.. math:: l_1 = \frac{1}{2\omega} \operatorname{Re}\Big[ \langle p, C(q, q, \bar q)\rangle
          - 2 \langle p, B(q, A^{-1} B(q, \bar q))\rangle
          + \langle p, B(\bar q, (2 i\omega I - A)^{-1} B(q, q))\rangle \Big]

(Kuznetsov 2004, Eq. (3.20)), with ``B``, ``C`` the second and third derivatives of ``f``.
``l_1 < 0``: supercritical (stable cycles are born), ``l_1 > 0``: subcritical.  ``B`` and
``C`` come from differences of ``f_x`` (:mod:`contcore_model.directional_derivatives`), split
into real directions by multilinearity:
``C(q, q, conj q) = C(a,a,a) + C(b,b,a) + i (C(a,a,b) + C(b,b,b))`` for ``q = a + i b``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contcore.errors import ConvergenceError
from contcore_model.directional_derivatives import bilinear, third_along
from contcore_model.vector_field import VectorField


def _solve(matrix, rhs, transpose=False):
    if sp.issparse(matrix):
        m = sp.csc_matrix(matrix.T if transpose else matrix)
        return spla.splu(m).solve(np.asarray(rhs, dtype=m.dtype))
    m = np.asarray(matrix)
    return np.linalg.solve(m.T if transpose else m, rhs)


def _identity(A):
    return sp.identity(A.shape[0], format="csc") if sp.issparse(A) else np.eye(A.shape[0])


def adjoint_eigenvector(A, q: np.ndarray, omega: float) -> np.ndarray:
    """``p`` with ``A^T p = -i omega p`` and ``conj(p)^T q = 1``, from a bordered solve."""
    n = A.shape[0]
    shifted = (A.T if not sp.issparse(A) else sp.csr_array(A).T) - 1j * omega * _identity(A)
    col, row = np.conj(q).reshape(-1, 1), q.reshape(1, -1)
    if sp.issparse(A):
        bordered = sp.block_array([[sp.csr_array(shifted), col], [row, None]], format="csc")
    else:
        bordered = np.block([[shifted, col], [row, np.zeros((1, 1))]])
    rhs = np.zeros(n + 1, dtype=complex)
    rhs[-1] = 1.0
    try:
        y = _solve(bordered, rhs)[:n]  # y is proportional to conj(p)
    except (RuntimeError, np.linalg.LinAlgError):
        raise ConvergenceError("the bordered adjoint Hopf system is singular; the eigenvalues "
                               "+- i omega are not simple here") from None
    return np.conj(y / (y @ q))


def first_lyapunov_coefficient(field: VectorField, x, p, omega: float, q: np.ndarray) -> float:
    """``l_1`` at the Hopf point ``(x, p)`` with frequency ``omega`` and eigenvector ``q``
    (normalised here to ``<q, q> = 1``)."""
    q = np.asarray(q, complex)
    q = q / np.linalg.norm(q)
    x = np.asarray(x, float)
    p = np.asarray(p, float)
    A = field.jacobian_x(x, p)
    A = sp.csr_array(A) if sp.issparse(A) else np.asarray(A, float)
    padj = adjoint_eigenvector(A, q, omega)
    a, b = np.real(q), np.imag(q)
    cubic = (third_along(field, x, p, a, a) + third_along(field, x, p, b, a)
             + 1j * (third_along(field, x, p, a, b) + third_along(field, x, p, b, b)))
    b_qqbar = np.real(bilinear(field, x, p, q, np.conj(q)))
    b_qq = bilinear(field, x, p, q, q)
    h11 = _solve(A, b_qqbar)
    h20 = _solve(2j * omega * _identity(A) - A, b_qq)
    inner = (np.conj(padj) @ cubic - 2.0 * (np.conj(padj) @ bilinear(field, x, p, q, h11))
             + np.conj(padj) @ bilinear(field, x, p, np.conj(q), h20))
    return float(np.real(inner) / (2.0 * omega))
