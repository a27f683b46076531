r"""Von Karman membrane nonlinearity of flat facets, written in global element DOFs.

In each facet's local frame the membrane strain is (spec shell_fe.md, Sect. 8)

.. math:: \varepsilon(q) = B_L q + \big(\tfrac12 w_x^2,\ \tfrac12 w_y^2,\
          w_x w_y + u_x u_y + v_x v_y\big),

with the linear-triangle gradients ``w_x = g_wx . q`` etc. (the in-plane quadratic terms
appear in the shear component only, as in the reference model).  The element energy is

.. math:: U(q) = \tfrac12 q^T (K_{loc} - A B_L^T A_m B_L) q + \tfrac12 A\,\varepsilon^T A_m \varepsilon,

so the nonlinear force and tangent (the parts beyond ``K_loc q`` and ``K_loc``) are

.. math:: f_{nl} = A\big[B_L^T A_m \varepsilon_{nl} + B_{NL}^T N\big],\qquad
          K_{nl} = A\big[B_L^T A_m B_{NL} + B_{NL}^T A_m B_L + B_{NL}^T A_m B_{NL}\big]
                   + A \sum_a N_a K_a,

with ``N = A_m eps``, ``B_NL = d eps_nl / dq`` and ``K_a`` the Hessians of ``eps_nl``.  All
quantities are constant over the facet, so the area weight ``A`` integrates exactly.  Every
row operator is rotated once to global element DOFs (``B_L T``, ``g T``), so evaluation needs
no rotations; ``x_e`` are the 18 global DOFs (u_X u_Y u_Z theta_X theta_Y theta_Z per node).
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore_shell.facet_geometry import FacetGeometry
from contcore_shell.lumped_mass import MEMBRANE_DOFS
from contcore_shell.membrane import basic_strain_matrix
from contcore_shell.readonly import readonly_array

# Rows of `gradients`: derivatives of the linear interpolants, in this order.
GRADIENT_NAMES = ("w_x", "w_y", "u_x", "u_y", "v_x", "v_y")
# Symmetric 6x6 pattern of the shear Hessian K_xy in gradient space.
_SHEAR_PAIRS = ((0, 1), (2, 3), (4, 5))



def element_rotation(geometry: FacetGeometry) -> np.ndarray:
    """``T = blockdiag(R, ..., R)`` (E, 18, 18): local element DOFs ``q = T x_e``."""
    t = np.zeros((geometry.n_elements, 18, 18))
    for b in range(6):
        t[:, 3 * b : 3 * b + 3, 3 * b : 3 * b + 3] = geometry.rotation
    return t


def _local_gradients(geometry: FacetGeometry) -> np.ndarray:
    """``(g_wx, g_wy, g_ux, g_uy, g_vx, g_vy)`` (E, 6, 18) on local element DOFs."""
    xd, yd = geometry.coordinate_differences()
    two_a = 2 * geometry.area
    g = np.zeros((geometry.n_elements, 6, 18))
    for a in range(3):
        b, c = (a + 1) % 3, (a + 2) % 3
        dndx, dndy = yd[:, b, c] / two_a, xd[:, c, b] / two_a
        for row, component in ((0, 2), (2, 0), (4, 1)):
            g[:, row, 6 * a + component] = dndx
            g[:, row + 1, 6 * a + component] = dndy
    return g


@frozen(kw_only=True, eq=False)
class VonKarmanFacets:
    """Global-frame strain operators of ``E`` facets.

    Parameters
    ----------
    area : (E,) float array
        Facet areas ``A`` [m^2].
    membrane_matrix : (3, 3) float array
        ``A_m`` [N/m].
    basic_strain : (E, 3, 18) float array
        ``B_L T``: linear membrane strain from global element DOFs [1/m].
    gradients : (E, 6, 18) float array
        ``g T`` for ``GRADIENT_NAMES``: in-plane gradients of the local u, v, w [1/m].
    """

    area: np.ndarray = field(converter=readonly_array)
    membrane_matrix: np.ndarray = field(converter=readonly_array)
    basic_strain: np.ndarray = field(converter=readonly_array)
    gradients: np.ndarray = field(converter=readonly_array)
    # [B_L T; g T] (E, 9, 18) and A [B_L T; g T]^T (E, 18, 9): one product in, one out per force.
    _operators: np.ndarray = field(init=False, repr=False)
    _weighted_transpose: np.ndarray = field(init=False, repr=False)

    def __attrs_post_init__(self):
        operators = np.concatenate([self.basic_strain, self.gradients], axis=1)
        weighted = np.ascontiguousarray(self.area[:, None, None] * np.swapaxes(operators, 1, 2))
        operators.setflags(write=False)
        weighted.setflags(write=False)
        object.__setattr__(self, "_operators", operators)
        object.__setattr__(self, "_weighted_transpose", weighted)

    @classmethod
    def from_geometry(cls, geometry: FacetGeometry, membrane_matrix: np.ndarray) -> "VonKarmanFacets":
        """Rotate the local ``B_L`` and gradient rows of ``geometry`` to global element DOFs."""
        t = element_rotation(geometry)
        b_local = np.zeros((geometry.n_elements, 3, 18))
        b_local[:, :, MEMBRANE_DOFS] = basic_strain_matrix(geometry)
        return cls(
            area=geometry.area,
            membrane_matrix=membrane_matrix,
            basic_strain=b_local @ t,
            gradients=_local_gradients(geometry) @ t,
        )

    @property
    def n_elements(self) -> int:
        """Number of facets."""
        return self.area.shape[0]

    def _quadratic_strain(self, grads: np.ndarray) -> np.ndarray:
        """``eps_nl`` (E, 3, m) from gradients (E, 6, m)."""
        wx, wy, ux, uy, vx, vy = (grads[:, k] for k in range(6))
        return np.stack([0.5 * wx**2, 0.5 * wy**2, wx * wy + ux * uy + vx * vy], axis=1)

    def strain(self, xe: np.ndarray) -> np.ndarray:
        """Membrane strain ``eps`` (E, 3, m) at element DOFs ``xe`` (E, 18, m)."""
        grads = np.einsum("egi,eim->egm", self.gradients, xe)
        return np.einsum("eai,eim->eam", self.basic_strain, xe) + self._quadratic_strain(grads)

    def energy(self, xe: np.ndarray) -> np.ndarray:
        r"""Nonlinear part of the strain energy (E, m) [J]: ``U - x^T K x / 2`` per element."""
        eps_lin = np.einsum("eai,eim->eam", self.basic_strain, xe)
        eps = self.strain(xe)
        return 0.5 * self.area[:, None] * (self._strain_norm(eps) - self._strain_norm(eps_lin))

    def _strain_norm(self, eps: np.ndarray) -> np.ndarray:
        """``eps^T A_m eps`` (E, m) for strains (E, 3, m)."""
        return np.einsum("eam,ab,ebm->em", eps, self.membrane_matrix, eps)

    def force(self, xe: np.ndarray) -> np.ndarray:
        """Nonlinear internal force ``f_nl`` (E, 18, m) [N] at element DOFs ``xe`` (E, 18, m)."""
        strains_and_grads = np.matmul(self._operators, xe)
        grads = strains_and_grads[:, 3:]
        eps_nl = self._quadratic_strain(grads)
        n_res = np.matmul(self.membrane_matrix, strains_and_grads[:, :3] + eps_nl)
        wx, wy, ux, uy, vx, vy = (grads[:, k] for k in range(6))
        n1, n2, n3 = n_res[:, 0], n_res[:, 1], n_res[:, 2]
        coefficients = np.empty_like(strains_and_grads)
        coefficients[:, :3] = np.matmul(self.membrane_matrix, eps_nl)
        # B_NL^T N = g^T c with c the gradient-space coefficients of the Hessians K_a.
        coefficients[:, 3] = n1 * wx + n3 * wy
        coefficients[:, 4] = n2 * wy + n3 * wx
        coefficients[:, 5] = n3 * uy
        coefficients[:, 6] = n3 * ux
        coefficients[:, 7] = n3 * vy
        coefficients[:, 8] = n3 * vx
        return np.matmul(self._weighted_transpose, coefficients)

    def tangent(self, xe: np.ndarray) -> np.ndarray:
        """Nonlinear tangent ``K_nl = d f_nl / d x_e`` (E, 18, 18) [N/m] at ``xe`` (E, 18).

        With ``B_NL = J g`` (``J`` the 3 x 6 derivative of ``eps_nl`` with respect to the
        gradients) every term is a product through the 6-dimensional gradient space:
        ``K_nl = A [X g + g^T X^T + g^T (J^T A_m J + S) g]``, ``X = B_L^T A_m J``, ``S`` the
        stress-weighted Hessian pattern.
        """
        grads = np.einsum("egi,ei->eg", self.gradients, xe)
        wx, wy, ux, uy, vx, vy = (grads[:, k] for k in range(6))
        jac = np.zeros((self.n_elements, 3, 6))
        jac[:, 0, 0], jac[:, 1, 1] = wx, wy
        jac[:, 2] = np.stack([wy, wx, uy, ux, vy, vx], axis=1)
        eps = np.einsum("eai,ei->ea", self.basic_strain, xe) + self._quadratic_strain(grads[..., None])[..., 0]
        n_res = eps @ self.membrane_matrix.T
        am_jac = np.matmul(self.membrane_matrix, jac)
        core = np.matmul(np.swapaxes(jac, 1, 2), am_jac)
        core[:, 0, 0] += n_res[:, 0]
        core[:, 1, 1] += n_res[:, 1]
        for p, q in _SHEAR_PAIRS:
            core[:, p, q] += n_res[:, 2]
            core[:, q, p] += n_res[:, 2]
        # K_nl / A = [g^T | X] @ [core g + X^T ; g], one batched product of inner size 12.
        g = self.gradients
        x_mat = np.matmul(np.swapaxes(self.basic_strain, 1, 2), am_jac)
        left = np.concatenate([np.swapaxes(g, 1, 2), x_mat], axis=2)
        right = np.concatenate([np.matmul(core, g) + np.swapaxes(x_mat, 1, 2), g], axis=1)
        return np.matmul(left, self.area[:, None, None] * right)

    def hessians(self) -> np.ndarray:
        """``K_a`` (E, 3, 18, 18): Hessians of ``eps_nl`` in global element DOFs."""
        g = self.gradients
        k = np.zeros((self.n_elements, 3, 18, 18))
        k[:, 0] = np.einsum("ei,ej->eij", g[:, 0], g[:, 0])
        k[:, 1] = np.einsum("ei,ej->eij", g[:, 1], g[:, 1])
        for p, q in _SHEAR_PAIRS:
            outer = np.einsum("ei,ej->eij", g[:, p], g[:, q])
            k[:, 2] += outer + np.swapaxes(outer, 1, 2)
        return k
