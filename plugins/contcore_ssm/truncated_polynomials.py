r"""Polynomials in the SSM coordinates truncated at order ``k``, including the constant term.

The autonomous parametrisation starts at order 1 (:class:`~contcore_ssm.multi_index.MonomialBasis`);
the forced part ``X(p, phi)`` of the time-periodic SSM (spec ssm.md §3.1) starts at order 0
(``X_0 = x_0``).  Here a polynomial ``P(p) = \sum_{|m| \le k} P_m p^m`` is a coefficient array of
shape ``(rows, size)`` over all multi-indices of orders ``0..k`` and

.. math:: [P Q]_m = \sum_{\alpha + \beta = m} P_\alpha Q_\beta \qquad (|m| \le k)

is one gather-multiply-scatter over a precomputed table of index pairs.

The linearised force along the SSM, needed by the order-``eps`` invariance equation,

.. math:: [Df(W(p))\, X(p)]_m, \qquad
          Df(z) X = \sum_{\text{terms}} v\, e_r \sum_{a=1}^{d} X_{c_a} \prod_{b \ne a} z_{c_b},

is built factor by factor for every tensor term: with ``P_0 = W_{c_1}`` (product of the ``W``
factors so far) and ``P_1 = X_{c_1}`` (the sum of the products with one ``X`` factor),
``P_1 <- P_1 W_{c_a} + P_0 X_{c_a}`` and ``P_0 <- P_0 W_{c_a}``.  The cost is
``O(nnz x d x #pairs)``, processed in chunks of terms to bound memory.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from contcore_ssm.multi_index import multi_indices_of_order

#: maximum number of complex entries of one work array (chunking over tensor terms)
_CHUNK_ENTRIES = 2_000_000


class TruncatedProduct:
    """Multi-indices of orders ``0..order`` in ``l`` variables and their product table.

    Parameters
    ----------
    l : int
        Number of coordinates ``p_a``.
    order : int
        Truncation order ``k >= 0``.
    """

    def __init__(self, l: int, order: int):
        self.l, self.order = int(l), int(order)
        self.indices = np.concatenate([np.zeros((1, l), dtype=np.int64)]
                                      + [multi_indices_of_order(l, j) for j in range(1, order + 1)])
        self.orders = self.indices.sum(axis=1)
        # base-(order + 1) codes: a sum of two indices of total order <= order never carries
        self._weights = (order + 1) ** np.arange(l, dtype=np.int64)
        codes = self.indices @ self._weights
        self._sorted = np.argsort(codes)
        self._codes = codes[self._sorted]
        left, right = np.meshgrid(np.arange(self.size), np.arange(self.size), indexing="ij")
        keep = (self.orders[left] + self.orders[right]) <= order
        self._left, self._right = left[keep], right[keep]
        dest = self.positions(self.indices[self._left] + self.indices[self._right])
        self._gather = sp.csr_array(
            (np.ones(dest.size), (np.arange(dest.size), dest)), shape=(dest.size, self.size)
        )

    @property
    def size(self) -> int:
        """Number of multi-indices of orders ``0..order``."""
        return self.indices.shape[0]

    @property
    def n_pairs(self) -> int:
        """Number of index pairs ``(alpha, beta)`` with ``|alpha + beta| <= order``."""
        return self._left.size

    def positions(self, m: np.ndarray) -> np.ndarray:
        """Columns of the multi-indices ``m`` (shape ``(s, l)``; all of order ``<= order``)."""
        codes = np.asarray(m, dtype=np.int64) @ self._weights
        return self._sorted[np.searchsorted(self._codes, codes)]

    def of_order(self, j: int) -> np.ndarray:
        """Columns of order ``j``."""
        return np.flatnonzero(self.orders == j)

    def multiply(self, P: np.ndarray, Q: np.ndarray) -> np.ndarray:
        """Row-wise truncated product of coefficient arrays ``P``, ``Q`` of shape ``(rows, size)``."""
        work = P[:, self._left] * Q[:, self._right]
        return np.asarray((self._gather.T @ work.T).T)

    def evaluate(self, p: np.ndarray) -> np.ndarray:
        """Monomial values ``p^m`` of shape ``(size, s)`` for ``p`` of shape ``(l, s)``."""
        p = np.asarray(p)
        out = np.ones((self.size,) + p.shape[1:], dtype=np.result_type(p, float))
        for a in range(self.l):
            powers = np.stack([p[a] ** e for e in range(self.order + 1)])
            out = out * powers[self.indices[:, a]]
        return out


def linearised_force(system, product: TruncatedProduct, W: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Coefficients ``[Df(W(p)) X(p)]_m``, ``|m| <= product.order``, shape ``(n, product.size)``.

    Parameters
    ----------
    system : MechanicalSystem
        Provides the polynomial tensors of ``f(x, x')`` (indices into ``z = (x, x')``).
    product : TruncatedProduct
    W, X : (2n, product.size) complex
        Coefficients of ``W(p)`` (constant term zero) and of ``X(p)``.
    """
    out = np.zeros((system.n, product.size), dtype=complex)
    for tensor in system.nonlinearity:
        if not tensor.nnz:
            continue
        step = max(1, _CHUNK_ENTRIES // max(1, product.n_pairs))
        for s in range(0, tensor.nnz, step):
            cols = tensor.cols[s : s + step]
            P0, P1 = W[cols[:, 0]], X[cols[:, 0]]
            for a in range(1, tensor.degree):
                Wa, Xa = W[cols[:, a]], X[cols[:, a]]
                P1 = product.multiply(P1, Wa) + product.multiply(P0, Xa)
                if a < tensor.degree - 1:
                    P0 = product.multiply(P0, Wa)
            np.add.at(out, tensor.rows[s : s + step], tensor.values[s : s + step, None] * P1)
    return out
