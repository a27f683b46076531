r"""Quadratic and cubic internal-force tensors of the von Karman facets (spec shell_fe.md, Sect. 9).

Per element, with ``C = A B_L^T A_m`` and the strain Hessians ``K_a`` (all in global element
DOFs, see :mod:`contcore_shell.von_karman`),

.. math:: T^{(2)}_{ijk} = \tfrac12 \sum_a C_{ia} (K_a)_{jk} + \sum_a (K_a)_{ji} C_{ka},\qquad
          T^{(3)}_{ijkl} = \tfrac12 A \sum_{a,b} (K_a)_{ij} (A_m)_{ab} (K_b)_{kl},

so that ``f_nl,i = T2_ijk x_j x_k + T3_ijkl x_j x_k x_l`` equals the element force exactly.
The terms are scattered to free DOFs (terms touching a constrained DOF vanish), the trailing
indices are sorted (``j <= k <= l``) and equal terms summed, which is the convention of
:class:`contcore_model.mechanical_system.PolynomialTensor`: its ``rows`` are ``i`` and its
``cols`` the sorted trailing indices, all indexing displacements ``x``.  Only exact zeros
are dropped.  ``K_a`` lives on the nine translational element DOFs, which keeps the cubic
tensor at ``9^4`` terms per element before summation.
"""

from __future__ import annotations

import numpy as np

from contcore.errors import ProblemSpecError
from contcore_shell.assembly import ElementAssembler
from contcore_shell.von_karman import VonKarmanFacets
from contcore_model.mechanical_system import PolynomialTensor

TRANSLATION_POSITIONS = np.array([0, 1, 2, 6, 7, 8, 12, 13, 14])


def _summed_tensor(n: int, indices: np.ndarray, values: np.ndarray) -> PolynomialTensor:
    """Sort trailing indices, sum equal terms and drop exact zeros; ``indices`` (k, 1 + d)."""
    degree = indices.shape[1] - 1
    if float(n) ** (degree + 1) >= 2.0**62:
        raise ProblemSpecError(
            f"force tensor of degree {degree} with n = {n} DOFs is too large to index; "
            "use the element-level force evaluation instead"
        )
    trailing = np.sort(indices[:, 1:], axis=1)
    keys = indices[:, 0].copy()
    for a in range(degree):
        keys = keys * n + trailing[:, a]
    unique, inverse = np.unique(keys, return_inverse=True)
    summed = np.bincount(inverse, weights=values, minlength=unique.size)
    keep = summed != 0.0
    unique, summed = unique[keep], summed[keep]
    digits = np.empty((unique.size, degree + 1), dtype=np.int64)
    for a in range(degree, -1, -1):
        digits[:, a] = unique % n
        unique = unique // n
    return PolynomialTensor(n=n, rows=digits[:, 0], cols=digits[:, 1:], values=summed)


def _free_terms(dofs: np.ndarray, values: np.ndarray, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Free-DOF index tuples (k, d + 1) and values of the nonzero dense element terms.

    ``values`` has shape (E, p, ..., p) over the element positions ``positions`` (p,).
    """
    order = values.ndim - 1
    local = dofs[:, positions]  # (E, p)
    grids = np.meshgrid(*([np.arange(positions.size)] * order), indexing="ij")
    index = np.stack([local[:, g.ravel()] for g in grids], axis=-1)  # (E, p^order, order)
    flat = values.reshape(values.shape[0], -1)
    keep = (flat != 0.0) & np.all(index >= 0, axis=2)
    return index[keep], flat[keep]


def quadratic_tensor(facets: VonKarmanFacets, assembler: ElementAssembler) -> PolynomialTensor:
    """Assembled ``T2`` as a degree-2 :class:`PolynomialTensor` on the free DOFs."""
    coupling = facets.area[:, None, None] * np.einsum(
        "eai,ab->eib", facets.basic_strain, facets.membrane_matrix
    )
    hess = facets.hessians()
    t2 = 0.5 * np.einsum("eia,eajk->eijk", coupling, hess)
    t2 += np.einsum("eaji,eka->eijk", hess, coupling)
    index, values = _free_terms(assembler.element_dofs, t2, np.arange(18))
    return _summed_tensor(assembler.n, index, values)


def cubic_tensor(facets: VonKarmanFacets, assembler: ElementAssembler) -> PolynomialTensor:
    """Assembled ``T3`` as a degree-3 :class:`PolynomialTensor` on the free DOFs."""
    p = TRANSLATION_POSITIONS
    hess = facets.hessians()[:, :, p][:, :, :, p]
    t3 = 0.5 * facets.area[:, None, None, None, None] * np.einsum(
        "eaij,ab,ebkl->eijkl", hess, facets.membrane_matrix, hess, optimize=True
    )
    index, values = _free_terms(assembler.element_dofs, t3, p)
    return _summed_tensor(assembler.n, index, values)
