"""Fast assembled evaluation of the shell's nonlinear internal force and its tangent.

Evaluates ``f_nl(x) = T2(x, x) + T3(x, x, x)`` directly from the element formulas of
:mod:`contcore_shell.von_karman` (identical to the tensors to round-off) and assembles the
tangent on a fixed CSR pattern, so a time integrator pays one gather, a few batched
products and one ``bincount`` per evaluation.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore_shell.assembly import ElementAssembler
from contcore_shell.von_karman import VonKarmanFacets
from contcore_shell.readonly import readonly_array



@frozen(kw_only=True, eq=False)
class ShellInternalForce:
    """Nonlinear internal force of the assembled shell on its ``n`` free DOFs.

    Parameters
    ----------
    facets : VonKarmanFacets
        Global-frame strain operators of all elements.
    assembler : ElementAssembler
        Element-to-free-DOF maps and the CSR pattern.
    linear_data : (nnz,) float array
        The linear stiffness ``K`` on the assembler's pattern [N/m].
    """

    facets: VonKarmanFacets
    assembler: ElementAssembler
    linear_data: np.ndarray = field(converter=readonly_array)

    @property
    def n(self) -> int:
        """Number of free DOFs."""
        return self.assembler.n

    def _columns(self, x: np.ndarray, name: str) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if x.shape[0] != self.n or x.ndim not in (1, 2):
            raise ProblemSpecError(
                f"ShellInternalForce: `{name}` has shape {x.shape}, expected ({self.n},) or ({self.n}, m)"
            )
        return x.reshape(self.n, -1)

    def force(self, x: np.ndarray) -> np.ndarray:
        """``f_nl(x)`` [N] for displacements ``x`` [m, rad] of shape (n,) or (n, m)."""
        cols = self._columns(x, "x")
        out = self.assembler.scatter(self.facets.force(self.assembler.gather(cols)))
        return out.reshape(np.shape(x))

    def energy(self, x: np.ndarray) -> np.ndarray:
        """Nonlinear strain energy ``U(x) - x^T K x / 2`` [J], scalar or (m,)."""
        cols = self._columns(x, "x")
        total = self.facets.energy(self.assembler.gather(cols)).sum(axis=0)
        return total[0] if np.ndim(x) == 1 else total

    def jacobian(self, x: np.ndarray) -> sp.csr_array:
        """``d f_nl / d x`` (n, n) sparse [N/m] at one state ``x`` (n,)."""
        xe = self.assembler.gather(self._columns(x, "x"))[:, :, 0]
        return self.assembler.matrix(self.facets.tangent(xe))

    def tangent_stiffness(self, x: np.ndarray) -> sp.csr_array:
        """``K + d f_nl / d x`` (n, n) sparse [N/m] at one state ``x`` (n,)."""
        xe = self.assembler.gather(self._columns(x, "x"))[:, :, 0]
        data = self.linear_data + self.assembler.matrix_data(self.facets.tangent(xe))
        return self.assembler.matrix_from_data(data)
