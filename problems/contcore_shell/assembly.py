"""Scatter of element arrays into free-DOF vectors and sparse matrices with a fixed pattern.

Global DOFs are node-major, ``6 p + c`` with ``c`` = (u_X, u_Y, u_Z, theta_X, theta_Y,
theta_Z); constrained DOFs are removed and the free ones keep ascending global order (spec
shell_fe.md, Sect. 3).  The CSR pattern of all element blocks and the position of every
element entry in it are computed once, so assembling a tangent is one ``bincount``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore_shell.readonly import readonly_int_array

DOFS_PER_NODE = 6



def element_global_dofs(triangles: np.ndarray) -> np.ndarray:
    """Global DOFs (E, 18) of each element, node-major in the element's node order."""
    return (DOFS_PER_NODE * np.asarray(triangles)[:, :, None] + np.arange(DOFS_PER_NODE)).reshape(
        len(triangles), 3 * DOFS_PER_NODE
    )


def free_dof_numbering(n_nodes: int, constrained: np.ndarray) -> np.ndarray:
    """Free index of every global DOF (``-1`` where constrained), in ascending global order."""
    n_total = DOFS_PER_NODE * n_nodes
    constrained = np.asarray(constrained, dtype=np.int64)
    if constrained.size and (constrained.min() < 0 or constrained.max() >= n_total):
        raise ProblemSpecError(
            f"free_dof_numbering: `constrained` must index the {n_total} global DOFs"
        )
    free = np.ones(n_total, dtype=bool)
    free[constrained] = False
    numbering = np.full(n_total, -1, dtype=np.int64)
    numbering[free] = np.arange(int(free.sum()))
    return numbering


@frozen(kw_only=True, eq=False)
class ElementAssembler:
    """Scatter/gather between element arrays (E, 18, ...) and the ``n`` free DOFs.

    Parameters
    ----------
    n : int
        Number of free DOFs.
    element_dofs : (E, 18) int array
        Free index of each element DOF, ``-1`` where constrained.
    indptr, indices : int arrays
        CSR pattern (n x n) of the union of all element blocks.
    entry_position : (E * 18 * 18,) int array
        Position in the CSR data of each element-matrix entry; entries touching a
        constrained DOF go to the discard slot ``nnz``.
    """

    n: int
    element_dofs: np.ndarray = field(converter=readonly_int_array)
    indptr: np.ndarray = field(converter=readonly_int_array)
    indices: np.ndarray = field(converter=readonly_int_array)
    entry_position: np.ndarray = field(converter=readonly_int_array)

    @classmethod
    def from_numbering(cls, global_dofs: np.ndarray, numbering: np.ndarray) -> "ElementAssembler":
        """Build from global element DOFs (E, 18) and the free numbering of :func:`free_dof_numbering`."""
        element_dofs = numbering[global_dofs]
        n = int(numbering.max()) + 1
        rows = np.repeat(element_dofs[:, :, None], element_dofs.shape[1], axis=2).ravel()
        cols = np.repeat(element_dofs[:, None, :], element_dofs.shape[1], axis=1).ravel()
        valid = (rows >= 0) & (cols >= 0)
        keys, inverse = np.unique(rows[valid] * n + cols[valid], return_inverse=True)
        position = np.full(rows.shape, keys.size, dtype=np.int64)
        position[valid] = inverse
        indptr = np.concatenate([[0], np.cumsum(np.bincount(keys // n, minlength=n))])
        return cls(n=n, element_dofs=element_dofs, indptr=indptr, indices=keys % n, entry_position=position)

    @property
    def nnz(self) -> int:
        """Number of stored entries of the pattern."""
        return self.indices.shape[0]

    def matrix_data(self, element_matrices: np.ndarray) -> np.ndarray:
        """CSR data (nnz,) of the sum of element matrices (E, 18, 18) on the fixed pattern."""
        summed = np.bincount(
            self.entry_position, weights=np.asarray(element_matrices).ravel(), minlength=self.nnz + 1
        )
        return summed[: self.nnz]

    def matrix_from_data(self, data: np.ndarray) -> sp.csr_array:
        """A CSR matrix on the fixed pattern owning copies of ``data`` and the pattern arrays.

        Copies keep later in-place edits of the matrix (``eliminate_zeros``) away from the caller's data.
        """
        return sp.csr_array(
            (np.array(data, dtype=float), self.indices.copy(), self.indptr.copy()), shape=(self.n, self.n)
        )

    def matrix(self, element_matrices: np.ndarray) -> sp.csr_array:
        """Assembled sparse (n, n) matrix of element matrices (E, 18, 18)."""
        return self.matrix_from_data(self.matrix_data(element_matrices))

    def gather(self, x: np.ndarray) -> np.ndarray:
        """Element DOF values (E, 18, m) of free-DOF states ``x`` (n, m); zero where constrained."""
        padded = np.concatenate([x, np.zeros((1,) + x.shape[1:])], axis=0)
        return padded[self.element_dofs]

    def scatter(self, element_vectors: np.ndarray) -> np.ndarray:
        """Sum of element vectors (E, 18, m) into free DOFs (n, m)."""
        m = element_vectors.shape[2]
        # Constrained entries (index -1) land in the discard row n.
        rows = np.where(self.element_dofs >= 0, self.element_dofs, self.n)
        index = (rows[:, :, None] * m + np.arange(m)).ravel() if m > 1 else rows.ravel()
        summed = np.bincount(index, weights=element_vectors.ravel(), minlength=(self.n + 1) * m)
        return summed[: self.n * m].reshape(self.n, m)
