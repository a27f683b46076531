"""CSC assembly of COO triplets on a pattern that repeats from one Jacobian to the next.

The bordered Jacobian of the atlas is assembled from the triplets of every function
(:func:`contcore.problem.triplets`).  Along a run the functions give the same rows and columns
at every evaluation; only the values change.  The map from triplet order to CSC order
(sorting by column, then row, with duplicates summed) is computed once and reused while the
rows and columns stay equal, so each Jacobian costs one ``bincount`` instead of a COO to
CSC conversion.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


class CscAssembly:
    """Memo of one triplet pattern; :meth:`csc` builds matrices on it.

    Not thread-safe; one instance belongs to one problem (``Problem.assembly``), which
    evolves across the points of a run and keeps its pattern.
    """

    def __init__(self):
        self._key = None

    def csc(self, rows: np.ndarray, cols: np.ndarray, vals: np.ndarray, shape: tuple) -> sp.csc_matrix:
        """``sp.csc_matrix((vals, (rows, cols)), shape)`` (duplicates summed), reusing the pattern."""
        if self._key is None or self._key[0] != shape or not (
                np.array_equal(self._key[1], rows) and np.array_equal(self._key[2], cols)):
            order = np.lexsort((rows, cols))
            keys = cols[order] * shape[0] + rows[order]
            first = np.ones(keys.size, dtype=bool)
            first[1:] = keys[1:] != keys[:-1]
            slot = np.empty(keys.size, dtype=np.int64)
            slot[order] = np.cumsum(first) - 1
            indices = rows[order][first].astype(np.int32)
            indptr = np.searchsorted(cols[order][first], np.arange(shape[1] + 1)).astype(np.int32)
            self._key = (shape, rows.copy(), cols.copy(), slot, indices, indptr)
        _, _, _, slot, indices, indptr = self._key
        data = np.bincount(slot, weights=vals, minlength=indices.size)
        return sp.csc_matrix((data, indices, indptr), shape=shape)
