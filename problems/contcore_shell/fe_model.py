"""Assembled linear finite-element model of a panel mesh of flat shell facets.

Element matrices (spec shell_fe.md, Sects. 4-7): ``K_e = T^T K_loc T`` with ``K_loc`` the
membrane stiffness on the membrane DOFs and the bending stiffness on the bending DOFs (no
local coupling; the curvature of the shell enters through the facet orientations), and
``M_e = T^T diag(m) T`` with the lumped local masses.  Supports remove DOFs by deleting rows
and columns.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore_shell.assembly import DOFS_PER_NODE, ElementAssembler, element_global_dofs, free_dof_numbering
from contcore_shell.facet_geometry import FacetGeometry
from contcore_shell.internal_force import ShellInternalForce
from contcore_shell.lumped_mass import BENDING_DOFS, MEMBRANE_DOFS, lumped_mass_diagonal
from contcore_shell.membrane import membrane_stiffness
from contcore_shell.mesh import PanelMesh
from contcore_shell.plate_bending import bending_stiffness
from contcore_shell.shell_section import ShellSection
from contcore_shell.von_karman import VonKarmanFacets, element_rotation
from contcore_shell.readonly import readonly_int_array



def local_stiffness(geometry: FacetGeometry, section: ShellSection) -> np.ndarray:
    """``K_loc`` (E, 18, 18) [N/m, N, N m] in local element DOFs (u v w theta_x theta_y theta_z per node)."""
    k = np.zeros((geometry.n_elements, 18, 18))
    k[:, MEMBRANE_DOFS[:, None], MEMBRANE_DOFS] = membrane_stiffness(geometry, section.membrane_matrix)
    k[:, BENDING_DOFS[:, None], BENDING_DOFS] = bending_stiffness(geometry, section.bending_matrix)
    return k


def global_element_matrices(geometry: FacetGeometry, section: ShellSection) -> tuple[np.ndarray, np.ndarray]:
    """Element stiffness and lumped mass (E, 18, 18) in global element DOFs."""
    t = element_rotation(geometry)
    k = np.swapaxes(t, 1, 2) @ local_stiffness(geometry, section) @ t
    m_diag = lumped_mass_diagonal(geometry, section.mass_per_area)
    m = np.einsum("eai,ea,eaj->eij", t, m_diag, t)
    return k, m


def supported_translations(mesh: PanelMesh) -> np.ndarray:
    """Global DOFs of the three translations of every supported node."""
    return (DOFS_PER_NODE * mesh.supported_nodes[:, None] + np.arange(3)).ravel()


@frozen(kw_only=True, eq=False)
class ShellFEModel:
    """Linear FE matrices and the nonlinear force evaluator of one mesh.

    Parameters
    ----------
    mesh : PanelMesh
        The mesh.
    section : ShellSection
        Material and thickness.
    numbering : (6 n_nodes,) int array
        Free index of each global DOF, ``-1`` where constrained.
    stiffness, mass : scipy.sparse.csr_array
        ``K`` [N/m] and ``M`` [kg] on the free DOFs (exact zeros removed).
    internal_force : ShellInternalForce
        Evaluator of ``f_nl`` and its tangent.
    """

    mesh: PanelMesh
    section: ShellSection
    numbering: np.ndarray = field(converter=readonly_int_array)
    stiffness: sp.csr_array
    mass: sp.csr_array
    internal_force: ShellInternalForce

    @classmethod
    def build(cls, mesh: PanelMesh, section: ShellSection, constrained: np.ndarray) -> "ShellFEModel":
        """Assemble the model with the global DOFs ``constrained`` removed."""
        geometry = FacetGeometry.from_nodes(mesh.nodes[mesh.triangles])
        numbering = free_dof_numbering(mesh.n_nodes, constrained)
        assembler = ElementAssembler.from_numbering(element_global_dofs(mesh.triangles), numbering)
        k_e, m_e = global_element_matrices(geometry, section)
        k_data = assembler.matrix_data(k_e)
        stiffness = assembler.matrix_from_data(k_data)
        stiffness.eliminate_zeros()
        mass = assembler.matrix(m_e)
        mass.eliminate_zeros()
        force = ShellInternalForce(
            facets=VonKarmanFacets.from_geometry(geometry, section.membrane_matrix),
            assembler=assembler,
            linear_data=k_data,
        )
        return cls(mesh=mesh, section=section, numbering=numbering, stiffness=stiffness, mass=mass,
                   internal_force=force)

    @property
    def n(self) -> int:
        """Number of free DOFs."""
        return self.stiffness.shape[0]

    def free_index(self, node: int, component: int) -> int:
        """Free index of DOF ``component`` (0..5 = u_X u_Y u_Z theta_X theta_Y theta_Z) of ``node``."""
        index = int(self.numbering[DOFS_PER_NODE * node + component])
        if index < 0:
            raise ProblemSpecError(f"ShellFEModel.free_index: DOF {component} of node {node} is constrained")
        return index

    def natural_modes(self, count: int) -> tuple[np.ndarray, np.ndarray]:
        r"""Lowest ``count`` natural frequencies ``omega`` [rad/s] and mass-normalised modes (n, count).

        Solves ``K phi = omega^2 M phi`` by shift-invert Lanczos about 0 (``K`` must be
        nonsingular, i.e. the model supported).
        """
        if not 1 <= count < self.n:
            raise ProblemSpecError(f"natural_modes: `count` = {count!r} must lie in [1, {self.n})")
        # a fixed start vector: ARPACK's own random one differs from process to process, and so
        # would the modes past about 1e-13, and every reduced model and run built on them
        lam, phi = spla.eigsh(self.stiffness.tocsc(), k=count, M=self.mass.tocsc(), sigma=0.0, which="LM",
                              v0=np.random.default_rng(0).standard_normal(self.n))
        order = np.argsort(lam)
        return np.sqrt(lam[order]), phi[:, order]
