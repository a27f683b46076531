r"""Multi-indices of the parametrisation coordinates and their product tables.

The SSM coordinates are ``p = (q_1, \bar q_1, \dots, q_M, \bar q_M)`` (``l = 2M`` entries) and
``p^m = \prod_a p_a^{m_a}``.  The conjugate of ``m`` swaps the two entries of every pair
(spec ssm.md §2.7): ``\bar m = (m_2, m_1, m_4, m_3, \dots)``, so that on the real SSM
``\overline{p^m} = p^{\bar m}``.

All monomials of orders ``1..q`` are stored in one :class:`MonomialBasis`, ordered by order and
lexicographically (descending) within an order; a coefficient array ``W`` of shape
``(N, basis.size)`` then represents ``W(p) = \sum_m W_m p^m``.
"""

from __future__ import annotations

import itertools

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly_int
from contcore.errors import ProblemSpecError


def multi_indices_of_order(l: int, k: int) -> np.ndarray:
    """All ``m`` in ``N^l`` with ``|m| = k``, lexicographically descending, shape ``(n_k, l)``."""
    rows = [
        np.bincount(np.asarray(c, dtype=np.int64), minlength=l)
        for c in itertools.combinations_with_replacement(range(l), k)
    ]
    return np.array(rows, dtype=np.int64).reshape(-1, l)


def conjugate_multi_index(m: np.ndarray) -> np.ndarray:
    """Swap the entries of every conjugate pair (last axis of length ``2M``)."""
    m = np.asarray(m)
    return m.reshape(m.shape[:-1] + (-1, 2))[..., ::-1].reshape(m.shape)


@frozen(eq=False)
class MonomialBasis:
    """All multi-indices of orders ``1..order`` in ``l`` variables, with lookup tables.

    Parameters
    ----------
    l : int
        Number of parametrisation coordinates (even: conjugate pairs).
    order : int
        Highest order ``q``.
    """

    l: int
    order: int
    indices: np.ndarray = field(init=False)
    orders: np.ndarray = field(init=False)
    conjugate: np.ndarray = field(init=False)
    _position: dict = field(init=False, repr=False)

    def __attrs_post_init__(self):
        if self.l < 2 or self.l % 2:
            raise ProblemSpecError(f"MonomialBasis: `l` = {self.l} must be a positive even number")
        if self.order < 1:
            raise ProblemSpecError(f"MonomialBasis: `order` = {self.order} must be >= 1")
        idx = np.concatenate([multi_indices_of_order(self.l, k) for k in range(1, self.order + 1)])
        position = {tuple(row): j for j, row in enumerate(idx)}
        conj = np.array([position[tuple(row)] for row in conjugate_multi_index(idx)], dtype=np.int64)
        object.__setattr__(self, "indices", readonly_int(idx))
        object.__setattr__(self, "orders", readonly_int(idx.sum(axis=1)))
        object.__setattr__(self, "conjugate", readonly_int(conj))
        object.__setattr__(self, "_position", position)

    @property
    def size(self) -> int:
        """Number of monomials of orders ``1..order``."""
        return self.indices.shape[0]

    def position(self, m) -> int:
        """Column of multi-index ``m`` (a sequence of ``l`` ints)."""
        key = tuple(int(v) for v in m)
        if key not in self._position:
            raise ProblemSpecError(f"multi-index {key} is not in the basis (l={self.l}, order<={self.order})")
        return self._position[key]

    def of_order(self, k: int) -> np.ndarray:
        """Columns of the monomials of order ``k``."""
        return np.flatnonzero(self.orders == k)

    def representatives(self, k: int) -> np.ndarray:
        r"""Columns of order ``k`` with ``m >= \bar m`` lexicographically (one per conjugate pair)."""
        cols = self.of_order(k)
        return cols[cols <= self.conjugate[cols]]

    def evaluate(self, p: np.ndarray) -> np.ndarray:
        """Monomial values ``p^m`` for ``p`` of shape ``(l,)`` or ``(l, s)``; ``(size,)``/``(size, s)``."""
        p = np.asarray(p)
        powers = self._powers(p)
        out = np.ones((self.size,) + p.shape[1:], dtype=np.result_type(p, float))
        for a in range(self.l):
            out = out * powers[a][self.indices[:, a]]
        return out

    def evaluate_derivatives(self, p: np.ndarray) -> np.ndarray:
        """``d p^m / d p_a`` of shape ``(l, size)`` or ``(l, size, s)``."""
        p = np.asarray(p)
        powers = self._powers(p)
        out = []
        for a in range(self.l):
            ma = self.indices[:, a]
            term = ma.reshape((-1,) + (1,) * (p.ndim - 1)) * powers[a][np.maximum(ma - 1, 0)]
            for b in range(self.l):
                if b != a:
                    term = term * powers[b][self.indices[:, b]]
            out.append(term)
        return np.stack(out)

    def _powers(self, p: np.ndarray) -> list:
        """``powers[a][e] = p_a**e`` for ``e = 0..order``."""
        return [
            np.stack([np.ones_like(p[a]) if e == 0 else p[a] ** e for e in range(self.order + 1)])
            for a in range(self.l)
        ]
