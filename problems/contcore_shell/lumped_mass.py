r"""Diagonally lumped facet mass with rotational inertia (spec shell_fe.md, Sect. 7).

Each displacement field ``c`` (u, v of the membrane; w of the plate) is written as linear
interpolation of its nodal values plus six auxiliary edge functions with amplitudes
``a = Gamma q`` (edge-quadratic and edge-cubic, driven by the drilling rotations for u, v
and by the nodal slopes for w).  With the integrals ``N_kk = 1/6``, ``Nt = int L_k phi_e / A``
and ``Phi = int phi_e phi_f / A`` the consistent-like diagonal is

.. math:: \hat M_{dd} = m_0\Big[\delta_{d=c_k}N_{kk} + 2\,\delta_{d=c_k}\sum_e \tilde N_{ke}\Gamma_{ed}
          + \sum_{e,f}\Gamma_{ed}\Phi_{ef}\Gamma_{fd}\Big],\qquad m_0 = \rho h A,

and only these diagonals are kept, rescaled so that the v masses (membrane) and the w
masses (plate) each sum to ``m0``.  The tables reproduce the reference model exactly,
including its two quirks: the entry ``Nt[L1, phi6] = -1/180`` breaks the cyclic pattern,
and the membrane uses the upper-triangular ``Phi`` symmetrised by halving (its bending
part the full symmetric completion).  The result is node-order dependent by design.
"""

from __future__ import annotations

import numpy as np

from contcore_shell.facet_geometry import FacetGeometry
from contcore_shell.membrane import hierarchical_rotation_matrix

MEMBRANE_DOFS = np.array([0, 1, 5, 6, 7, 11, 12, 13, 17])
BENDING_DOFS = np.array([2, 3, 4, 8, 9, 10, 14, 15, 16])

_NODAL_SELF = 1.0 / 6.0
_EDGE_LINEAR = np.array(
    [
        [1 / 30, 1 / 60, 1 / 30, -1 / 180, 0.0, -1 / 180],
        [1 / 30, 1 / 30, 1 / 60, 1 / 180, -1 / 180, 0.0],
        [1 / 60, 1 / 30, 1 / 30, 0.0, 1 / 180, -1 / 180],
    ]
)
_EDGE_EDGE_UPPER = np.array(
    [
        [1 / 90, 1 / 180, 1 / 180, 0.0, -1 / 1260, 1 / 1260],
        [0.0, 1 / 90, 1 / 180, 1 / 1260, 0.0, -1 / 1260],
        [0.0, 0.0, 1 / 90, -1 / 1260, 1 / 1260, 0.0],
        [0.0, 0.0, 0.0, 1 / 840, -1 / 2520, -1 / 2520],
        [0.0, 0.0, 0.0, 0.0, 1 / 840, -1 / 2520],
        [0.0, 0.0, 0.0, 0.0, 0.0, 1 / 840],
    ]
)
_PHI_MEMBRANE = 0.5 * (_EDGE_EDGE_UPPER + _EDGE_EDGE_UPPER.T)
_PHI_BENDING = _EDGE_EDGE_UPPER + np.triu(_EDGE_EDGE_UPPER, 1).T


def _edge_vectors(geometry: FacetGeometry) -> np.ndarray:
    """``d_e = x_j - x_i`` (E, 3, 2) for edges (1->2, 2->3, 3->1)."""
    return np.roll(geometry.xy, -1, axis=1) - geometry.xy


def _membrane_amplitudes(geometry: FacetGeometry) -> tuple[np.ndarray, np.ndarray]:
    """``Gamma`` (E, 6, 9) of the u and v fields on the membrane DOFs ``(u v theta_z)`` per node."""
    d = _edge_vectors(geometry)
    omega_bar = -hierarchical_rotation_matrix(geometry)[:, 0, :].copy()
    omega_bar[:, [2, 5, 8]] = 0.0
    gammas = []
    for factor in (d[..., 1], -d[..., 0]):  # u field uses d_y, v field uses -d_x
        gamma = np.zeros((geometry.n_elements, 6, 9))
        for e in range(3):
            i, j = e, (e + 1) % 3
            f = factor[:, e]
            gamma[:, e, 3 * j + 2] += 0.5 * f
            gamma[:, e, 3 * i + 2] -= 0.5 * f
            gamma[:, e + 3, 3 * i + 2] += 0.5 * f
            gamma[:, e + 3, 3 * j + 2] += 0.5 * f
            gamma[:, e + 3] -= f[:, None] * omega_bar
        gammas.append(gamma)
    return gammas[0], gammas[1]


def _bending_amplitudes(geometry: FacetGeometry) -> np.ndarray:
    """``Gamma`` (E, 6, 9) of the w field on ``(w theta_x theta_y)`` per node."""
    d = _edge_vectors(geometry)
    gamma = np.zeros((geometry.n_elements, 6, 9))
    for e in range(3):
        i, j = e, (e + 1) % 3
        dx, dy = d[:, e, 0], d[:, e, 1]
        # sigma_k = d . grad w_k = d_y theta_x,k - d_x theta_y,k
        for node, sign_half, sign_cubic in ((i, 0.5, -0.5), (j, -0.5, -0.5)):
            gamma[:, e, 3 * node + 1] += sign_half * dy
            gamma[:, e, 3 * node + 2] -= sign_half * dx
            gamma[:, e + 3, 3 * node + 1] += sign_cubic * dy
            gamma[:, e + 3, 3 * node + 2] -= sign_cubic * dx
        gamma[:, e + 3, 3 * j] += 1.0
        gamma[:, e + 3, 3 * i] -= 1.0
    return gamma


def _field_diagonal(gamma: np.ndarray, nodal: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Diagonal (E, 9) of the field's mass in units of m0; ``nodal`` (3,) are its nodal DOF indices."""
    diag = np.einsum("eid,ij,ejd->ed", gamma, phi, gamma)
    coupling = np.einsum("ki,eid->ekd", _EDGE_LINEAR, gamma)  # (E, node, dof)
    for k, dof in enumerate(nodal):
        diag[:, dof] += _NODAL_SELF + 2 * coupling[:, k, dof]
    return diag


def lumped_mass_diagonal(geometry: FacetGeometry, mass_per_area: float) -> np.ndarray:
    """Local lumped masses (E, 18) [kg, kg m^2] in the order (u v w theta_x theta_y theta_z) per node.

    Parameters
    ----------
    geometry : FacetGeometry
        The facets.
    mass_per_area : float
        ``rho h`` [kg/m^2].
    """
    m0 = mass_per_area * geometry.area
    gamma_u, gamma_v = _membrane_amplitudes(geometry)
    membrane = _field_diagonal(gamma_u, np.array([0, 3, 6]), _PHI_MEMBRANE)
    membrane += _field_diagonal(gamma_v, np.array([1, 4, 7]), _PHI_MEMBRANE)
    membrane /= membrane[:, [1, 4, 7]].sum(axis=1, keepdims=True)
    bending = _field_diagonal(_bending_amplitudes(geometry), np.array([0, 3, 6]), _PHI_BENDING)
    bending /= bending[:, [0, 3, 6]].sum(axis=1, keepdims=True)
    out = np.empty((geometry.n_elements, 18))
    out[:, MEMBRANE_DOFS] = membrane * m0[:, None]
    out[:, BENDING_DOFS] = bending * m0[:, None]
    return out
