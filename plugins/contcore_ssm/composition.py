r"""Coefficients of the nonlinear force composed with the SSM parametrisation.

For a degree-``d`` tensor term ``f_r += v \prod_{a=1}^d z_{c_a}`` and ``z(p) = W(p) = \sum_m W_m p^m``
(spec ssm.md §2.5), the coefficient of ``p^m`` in ``f(W(p))`` is

.. math:: [f \circ W]_m = \sum_k v_k\, e_{r_k} \sum_{\alpha_1 + \dots + \alpha_d = m}
          \prod_a W_{c_{k,a}, \alpha_a}.

Because ``f`` starts at degree 2, only ``W`` of orders ``< |m|`` contributes, so the order-``k``
coefficients are available before ``W_k`` is solved for.

Cost control (issue 4): the product is built factor by factor over the *distinct prefixes*
``(c_1, ..., c_j)`` of the tensor's index tuples (a prefix tree), so shared factors such as the
pair polynomials ``z_a(p) z_b(p)`` of a cubic tensor are formed once; every stage costs
``O(#distinct prefixes x #monomial pairs)`` and the last one ``O(nnz x #pairs)``: linear in the
tensor's nonzeros, never ``n^d``.  Work arrays are processed in column chunks to bound memory.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from attrs import frozen

from contcore_ssm.multi_index import MonomialBasis

#: maximum number of complex entries of one work array (chunking of the monomial pairs)
_CHUNK_ENTRIES = 2_000_000


@frozen(eq=False)
class _PrefixTree:
    """Distinct prefixes of one tensor's index tuples, stage by stage."""

    parents: tuple  # parents[j][u]: index of the stage-(j-1) prefix of stage-j prefix u (j >= 1)
    columns: tuple  # columns[j][u]: state index of the last factor of stage-j prefix u
    term_prefix: np.ndarray  # stage-(d-2) prefix of each term's first d-1 factors
    term_last: np.ndarray  # last factor of each term
    scatter: sp.csr_array  # (n, nnz) with entries v_k at (r_k, k)

    @classmethod
    def build(cls, tensor) -> "_PrefixTree":
        d = tensor.degree
        cols = tensor.cols
        parents, columns = [], []
        prev_inverse = np.zeros(tensor.nnz, dtype=np.int64)
        width = 2 * tensor.n
        for j in range(d - 1):
            # (parent, column) pairs encoded as one integer: 1-D unique is much faster than axis=0
            key = prev_inverse * width + cols[:, j]
            uniq, inverse = np.unique(key, return_inverse=True)
            parents.append(uniq // width)
            columns.append(uniq % width)
            prev_inverse = inverse.reshape(-1)
        scatter = sp.csr_array(
            (tensor.values, (tensor.rows, np.arange(tensor.nnz))), shape=(tensor.n, tensor.nnz)
        )
        return cls(tuple(parents), tuple(columns), prev_inverse, cols[:, d - 1].copy(), scatter)


def _pairs(basis: MonomialBasis, targets, min_left: int, max_left: int):
    """``(left, right, dest)`` with ``alpha + beta = m_target``, ``min_left <= |alpha| <= max_left``, ``|beta| >= 1``."""
    left, right, dest = [], [], []
    for t, col in enumerate(targets):
        m = basis.indices[col]
        k = int(basis.orders[col])
        for ka in range(min_left, min(max_left, k - 1) + 1):
            for a in basis.of_order(ka):
                beta = m - basis.indices[a]
                if np.all(beta >= 0):
                    left.append(a)
                    right.append(basis.position(beta))
                    dest.append(t)
    as_int = lambda v: np.asarray(v, dtype=np.int64)  # noqa: E731
    return as_int(left), as_int(right), as_int(dest)


def _chunked_product(P, P_rows, Q, Q_rows, left, right, dest, n_targets, reduce=None):
    """``sum over pairs`` of ``P[P_rows][:, left] * Q[Q_rows][:, right]`` into ``dest`` columns.

    ``reduce`` (a sparse ``(r_out, rows)`` matrix) is applied to each chunk before scattering
    so that the ``(rows, pairs)`` work array never exists whole.
    """
    rows = P_rows.size
    r_out = rows if reduce is None else reduce.shape[0]
    out = np.zeros((r_out, n_targets), dtype=complex)
    if left.size == 0 or rows == 0:
        return out
    step = max(1, _CHUNK_ENTRIES // max(rows, 1))
    for s in range(0, left.size, step):
        sl = slice(s, s + step)
        work = P[np.ix_(P_rows, left[sl])] * Q[np.ix_(Q_rows, right[sl])]
        if reduce is not None:
            work = np.asarray(reduce @ work)
        gather = sp.csr_array(
            (np.ones(work.shape[1]), (np.arange(work.shape[1]), dest[sl])),
            shape=(work.shape[1], n_targets),
        )
        out += np.asarray((gather.T @ work.T).T)
    return out


class NonlinearComposition:
    """Order-by-order coefficients of ``f(W(p))`` for a :class:`MechanicalSystem`.

    Parameters
    ----------
    system : MechanicalSystem
        Provides the polynomial tensors.
    basis : MonomialBasis
        Monomials of the parametrisation.
    """

    def __init__(self, system, basis: MonomialBasis):
        self._n = system.n
        self._basis = basis
        self._trees = [(t.degree, _PrefixTree.build(t)) for t in system.nonlinearity if t.nnz]
        self._tables: dict = {}

    def _table(self, targets: np.ndarray, min_left: int, max_left: int):
        key = (targets.tobytes(), min_left, max_left)
        if key not in self._tables:
            self._tables[key] = _pairs(self._basis, targets, min_left, max_left)
        return self._tables[key]

    def coefficients(self, W: np.ndarray, k: int, targets: np.ndarray) -> np.ndarray:
        """``[f(W(p))]_m`` for the target columns (all of order ``k``), shape ``(n, len(targets))``.

        Parameters
        ----------
        W : (2n, basis.size) complex
            Parametrisation coefficients; only orders ``< k`` are read.
        k : int
            Order of the targets.
        targets : int array
            Columns of ``basis`` of order ``k``.
        """
        out = np.zeros((self._n, targets.size), dtype=complex)
        for d, tree in self._trees:
            if d > k:
                continue
            low = self._basis.orders <= k - 1
            prefix = W[tree.columns[0]] * low
            for j in range(1, d - 1):
                # stage-j prefixes have order >= j + 1; only orders <= k - 1 are needed later
                stage_targets = np.flatnonzero((self._basis.orders >= j + 1) & low)
                left, right, dest = self._table(stage_targets, j, k - 2)
                partial = _chunked_product(
                    prefix, tree.parents[j], W, tree.columns[j], left, right, dest, stage_targets.size
                )
                prefix = np.zeros((partial.shape[0], self._basis.size), dtype=complex)
                prefix[:, stage_targets] = partial
            left, right, dest = self._table(targets, d - 1, k - 1)
            out += _chunked_product(
                prefix, tree.term_prefix, W, tree.term_last, left, right, dest, targets.size,
                reduce=tree.scatter,
            )
        return out
