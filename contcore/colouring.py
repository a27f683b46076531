"""Sparse finite-difference Jacobians by column grouping (Curtis-Powell-Reid).

Columns that share no nonzero row can be perturbed together: a banded pattern of
bandwidth ``b`` needs ``b`` function evaluations per Jacobian, whatever its size.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def column_groups(pattern) -> np.ndarray:
    """Greedy colouring of the columns of a sparse ``pattern`` (largest-first order).

    Returns an int array ``group[j]``: columns in one group are structurally orthogonal.
    """
    pat = sp.csc_array(pattern, dtype=bool)
    pat.eliminate_zeros()
    ncol = pat.shape[1]
    rows_of = [pat.indices[pat.indptr[j] : pat.indptr[j + 1]] for j in range(ncol)]
    order = np.argsort([-len(r) for r in rows_of], kind="stable")
    group = np.full(ncol, -1, dtype=np.int64)
    used_rows: list[np.ndarray] = []  # boolean row occupancy per group
    for j in order:
        rows = rows_of[j]
        for g, occupied in enumerate(used_rows):
            if not occupied[rows].any():
                occupied[rows] = True
                group[j] = g
                break
        else:
            occupied = np.zeros(pat.shape[0], dtype=bool)
            occupied[rows] = True
            used_rows.append(occupied)
            group[j] = len(used_rows) - 1
    return group


class GroupedDifferences:
    """Forward-difference Jacobian of ``fun`` with a fixed sparsity pattern.

    Parameters
    ----------
    pattern : sparse (m, k)
        Structural nonzeros of the Jacobian.
    """

    def __init__(self, pattern):
        coo = sp.coo_array(pattern)
        self.shape = coo.shape
        self.rows = coo.row.astype(np.int64)
        self.cols = coo.col.astype(np.int64)
        self.group = column_groups(coo)
        self.n_groups = int(self.group.max()) + 1 if self.group.size else 0

    def __call__(self, fun, v: np.ndarray, f0: np.ndarray) -> sp.csr_array:
        """Jacobian at ``v`` given ``f0 = fun(v)``; ``n_groups`` evaluations of ``fun``."""
        vals = np.zeros(self.rows.shape[0])
        h = 1e-7 * np.maximum(1.0, np.abs(v))
        entry_group = self.group[self.cols]
        for g in range(self.n_groups):
            mask = self.group == g
            vp = v.copy()
            vp[mask] += h[mask]
            diff = fun(vp) - f0
            sel = entry_group == g
            vals[sel] = diff[self.rows[sel]] / h[self.cols[sel]]
        return sp.csr_array((vals, (self.rows, self.cols)), shape=self.shape)
