r"""The harmonic-balance matrices in DOF-major block form, on one fixed pattern.

With the coefficients of one DOF together (index ``i m + k`` for DOF ``i``, coefficient
``k``, ``m = 2 H + 1``; the harmonic-major index of :mod:`contcore_hb.balance` is
``k n + i``) every matrix of harmonic balance is the DOF pattern ``P`` of
``K, M, C, K_t, D_t`` with dense ``m x m`` blocks: a block-sparse (BSR) matrix.  Block
``(i, j)`` of the Jacobian (:mod:`contcore_hb.balance`, spec harmonic_balance.md §1) is

.. math:: \Omega^2 M_{ij} D^2 + \Omega C_{ij} D + K_{ij} I
          + \sum_s K_{t,ij}(\tau_s) W_s + \Omega \sum_s D_{t,ij}(\tau_s) W_s D,
          \qquad (W_s)_{kl} = A_{ks} E_{sl},

and those of the Hill matrices (spec §2) are ``Delta_1``: ``2 Omega M_ij D + C_ij I +
sum_s D_t,ij(tau_s) W_s`` and ``Delta_2``: ``M_ij I``.  The values are a few dense products
of the ``(nnz(P), N)`` tangent values with the ``(N, m^2)`` weights; no sparse matrix is
sorted or merged per point, and the DOFs are numbered in a fill-reducing order
(:func:`contcore_hb.ordering.nested_dissection`) once per problem, so the sparse LU of
``Q(sigma) = Delta_0 + sigma Delta_1 + sigma^2 Delta_2`` needs no ordering of its own.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from contcore_hb.ordering import nested_dissection


def _csr(a) -> sp.csr_array:
    out = sp.csr_array(a) if sp.issparse(a) else sp.csr_array(np.asarray(a, float))
    out.sum_duplicates()
    return out


class HarmonicBlocks:
    """The DOF-major block form of one :class:`~contcore_hb.balance.HarmonicBalance`.

    Parameters
    ----------
    balance : HarmonicBalance
        System and basis.  The pattern ``P`` is that of ``K + M + C`` and of the sample
        tangents seen so far; a tangent entry outside it extends ``P`` (and changes
        :attr:`generation`, so factorisations on the old pattern are not reused).
    """

    def __init__(self, balance):
        self.balance = balance
        basis = balance.basis
        linear = _csr(balance.K) + _csr(balance.M) + _csr(balance.C)
        self.order = nested_dissection(linear)
        self.position = np.empty(balance.n, dtype=np.int64)
        self.position[self.order] = np.arange(balance.n)
        E, A, D = basis.synthesis, basis.analysis, basis.derivative
        m = basis.size
        weights = A.T[:, :, None] * E[:, None, :]  # (N, m, m)
        self._weights = weights.reshape(basis.samples, m * m)
        self._weights_d = (weights @ D).reshape(basis.samples, m * m)
        self._D = D
        self.generation = 0
        self._set_pattern(sp.csr_array(linear != 0, dtype=float))

    def _set_pattern(self, pattern_original: sp.csr_array) -> None:
        """Pattern ``P`` (permuted) and the linear matrices' values on it."""
        n = self.balance.n
        permuted = sp.csr_array(pattern_original[self.order][:, self.order])
        permuted.sum_duplicates()
        permuted.sort_indices()
        self.indptr, self.indices = permuted.indptr.copy(), permuted.indices.copy()
        rows = np.repeat(np.arange(n), np.diff(self.indptr))
        self._keys = rows * n + self.indices  # sorted: row-major CSR order
        self.nnz = self._keys.size
        self._mass, self._damping, self._stiffness = (self.on_pattern(sp.coo_array(a)) for a in (
            self.balance.M, self.balance.C, self.balance.K))
        self.generation += 1

    def on_pattern(self, matrix: sp.coo_array) -> np.ndarray:
        """Values ``(nnz(P),)`` of a sparse ``(n, n)`` matrix (original numbering) on ``P``."""
        out = np.zeros(self.nnz)
        np.add.at(out, self.slots(matrix.row, matrix.col), matrix.data)
        return out

    def slots(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Positions in ``P`` of entries ``(rows, cols)`` in the original numbering (``P`` is
        extended first if some are missing)."""
        n = self.balance.n
        keys = self.position[rows] * n + self.position[cols]
        where = np.searchsorted(self._keys, keys)
        inside = where < self.nnz
        if not np.all(inside) or not np.all(self._keys[np.minimum(where, self.nnz - 1)] == keys):
            original = sp.csr_array((np.ones(self.nnz + keys.size), (
                np.concatenate([self.order[self._keys // n], rows]),
                np.concatenate([self.order[self._keys % n], cols]))), shape=(n, n))
            self._set_pattern(original)
            return self.slots(rows, cols)
        return where

    def _tangent_values(self, slots, values) -> np.ndarray:
        out = np.zeros((self.nnz, values.shape[1]))
        np.add.at(out, slots, values)
        return out

    def values(self, X: np.ndarray, omega: float):
        """``(Delta_0, Delta_1)`` block values ``(nnz(P), m, m)`` at the orbit ``X`` (module docstring).

        Each is one matrix product: the per-entry values ``(M, C, K, K_t(tau_s))`` times the
        ``m x m`` weights ``(Omega^2 D^2, Omega D, I, W_s)`` (and ``(M, C, D_t)`` times
        ``(2 Omega D, I, W_s)``).
        """
        b, m = self.balance, self.balance.basis.size
        x, v = b.samples(X, omega)
        stiffness, damping = b._sample_tangents(x, v)
        self.slots(damping[0], damping[1])  # extends the pattern first if need be
        kt = self._tangent_values(self.slots(stiffness[0], stiffness[1]), stiffness[2])
        D, eye = self._D, np.eye(m)
        linear = np.stack([(omega**2 * D @ D).ravel(), (omega * D).ravel(), eye.ravel()])
        entries = [np.column_stack([self._mass, self._damping, self._stiffness]), kt]
        weights = [linear, self._weights]
        if b.velocity_dependent:
            dt = self._tangent_values(self.slots(damping[0], damping[1]), damping[2])
            entries.append(dt)
            weights.append(omega * self._weights_d)
        delta0 = (np.concatenate(entries, axis=1) @ np.concatenate(weights)).reshape(-1, m, m)
        entries1 = [np.column_stack([self._mass, self._damping])]
        weights1 = [np.stack([(2 * omega * D).ravel(), eye.ravel()])]
        if b.velocity_dependent:
            entries1.append(dt)
            weights1.append(self._weights)
        delta1 = (np.concatenate(entries1, axis=1) @ np.concatenate(weights1)).reshape(-1, m, m)
        return delta0, delta1

    def mass_values(self) -> np.ndarray:
        """``Delta_2 = M (x) I`` block values ``(nnz(P), m, m)``."""
        return self._mass[:, None, None] * np.eye(self.balance.basis.size)

    def matrix(self, data: np.ndarray) -> sp.bsr_array:
        """The BSR matrix of block values ``data`` ``(nnz(P), m, m)`` (DOF-major, permuted)."""
        n, m = self.balance.n, self.balance.basis.size
        return sp.bsr_array((data, self.indices, self.indptr), shape=(n * m, n * m))

    def to_blocked(self, vector: np.ndarray) -> np.ndarray:
        """A harmonic-major vector ``(m n, ...)`` in the DOF-major permuted numbering."""
        m, n = self.balance.basis.size, self.balance.n
        tail = vector.shape[1:]
        return vector.reshape((m, n) + tail)[:, self.order].swapaxes(0, 1).reshape((m * n,) + tail)

    def from_blocked(self, vector: np.ndarray) -> np.ndarray:
        """The inverse of :meth:`to_blocked`."""
        m, n = self.balance.basis.size, self.balance.n
        tail = vector.shape[1:]
        out = np.empty((m, n) + tail, dtype=vector.dtype)
        out[:, self.order] = vector.reshape((n, m) + tail).swapaxes(0, 1)
        return out.reshape((m * n,) + tail)
