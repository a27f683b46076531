r"""Membrane stiffness of the flat facet: ANDES-type template with corner drilling rotations.

``K_mem = K_basic + K_h`` on the membrane DOFs ``(u1 v1 t1 u2 v2 t2 u3 v3 t3)`` (``t = theta_z``),
spec shell_fe.md Sect. 5 (after Felippa, CMAME 192 (2003) 2125, with alpha_b = 1,
beta_0 = 4/9 and the beta_1..9 below).

* Basic part: ``K_basic = A B_L^T A_m B_L`` with the constant-strain matrix ``B_L`` of
  :func:`basic_strain_matrix` (CST columns plus Allman-type drilling columns).
* Higher-order part: ``K_h = T_{theta u}^T K_theta T_{theta u}`` acting on the hierarchical
  rotations ``theta_i - omega_bar`` (``omega_bar = (v_x - u_y) / 2`` of the linear field), with
  ``K_theta = (3/4) beta_0 A sum_{k=4..6} Q_k^T E_nat Q_k``; it does no work in any
  constant-strain state.
"""

from __future__ import annotations

import numpy as np

from contcore_shell.facet_geometry import FacetGeometry

ALPHA_B = 1.0
BETA_0 = 4.0 / 9.0
BETAS = np.array([1 / 12, 5 / 12, 1 / 2, 0.0, 1 / 3, -1 / 3, -1 / 12, -1 / 2, -5 / 12])
# Rows of Q1, Q2, Q3 as indices into (beta_1..beta_9), spec Sect. 5.
_Q_PATTERNS = (
    ((0, 1, 2), (3, 4, 5), (6, 7, 8)),
    ((8, 6, 7), (2, 0, 1), (5, 3, 4)),
    ((4, 5, 3), (7, 8, 6), (1, 2, 0)),
)


def basic_strain_matrix(geometry: FacetGeometry) -> np.ndarray:
    r"""Constant-strain matrix ``B_L`` (E, 3, 9) mapping membrane DOFs to ``(e_x, e_y, gamma_xy)``.

    Node ``a`` with cyclic successors ``b, c`` contributes the columns

    .. math:: \frac{1}{2A}\begin{bmatrix} y_{bc} & 0 & \frac{\alpha_b}{6} y_{bc}(y_{ac}-y_{ba})\\
              0 & x_{cb} & \frac{\alpha_b}{6} x_{cb}(x_{ca}-x_{ab})\\
              x_{cb} & y_{bc} & \frac{\alpha_b}{3}(x_{ca}y_{ac}-x_{ab}y_{ba})\end{bmatrix}.
    """
    xd, yd = geometry.coordinate_differences()
    area = geometry.area
    blocks = []
    for a in range(3):
        b, c = (a + 1) % 3, (a + 2) % 3
        ybc, xcb = yd[:, b, c], xd[:, c, b]
        drill_x = ALPHA_B / 6 * ybc * (yd[:, a, c] - yd[:, b, a])
        drill_y = ALPHA_B / 6 * xcb * (xd[:, c, a] - xd[:, a, b])
        drill_s = ALPHA_B / 3 * (xd[:, c, a] * yd[:, a, c] - xd[:, a, b] * yd[:, b, a])
        zero = np.zeros_like(ybc)
        blocks.append(
            np.stack(
                [
                    np.stack([ybc, zero, drill_x], axis=-1),
                    np.stack([zero, xcb, drill_y], axis=-1),
                    np.stack([xcb, ybc, drill_s], axis=-1),
                ],
                axis=1,
            )
        )
    return np.concatenate(blocks, axis=2) / (2 * area)[:, None, None]


def hierarchical_rotation_matrix(geometry: FacetGeometry) -> np.ndarray:
    """``T_{theta u}`` (E, 3, 9): the corner rotations relative to the CST rotation ``omega_bar``."""
    xd, yd = geometry.coordinate_differences()
    area = geometry.area
    row = np.zeros((geometry.n_elements, 9))
    for a in range(3):
        b, c = (a + 1) % 3, (a + 2) % 3
        row[:, 3 * a] = xd[:, c, b]
        row[:, 3 * a + 1] = yd[:, c, b]
    t = np.repeat(row[:, None, :], 3, axis=1)
    for a in range(3):
        t[:, a, 3 * a + 2] = 4 * area
    return t / (4 * area)[:, None, None]


def _squared_edge_lengths(geometry: FacetGeometry) -> np.ndarray:
    """``(l12^2, l23^2, l31^2)`` (E, 3)."""
    xy = geometry.xy
    return np.sum((xy - np.roll(xy, -1, axis=1)) ** 2, axis=2)


def natural_strain_transform(geometry: FacetGeometry) -> np.ndarray:
    """``T_e`` (E, 3, 3): Cartesian strains from the natural (edge) strains."""
    xd, yd = geometry.coordinate_differences()
    l2 = _squared_edge_lengths(geometry)
    cols = []
    for a in range(3):
        b, c = (a + 1) % 3, (a + 2) % 3
        # Column a belongs to edge (a, b); the opposite corner is c.
        cols.append(
            np.stack(
                [
                    yd[:, b, c] * yd[:, a, c],
                    xd[:, b, c] * xd[:, a, c],
                    yd[:, b, c] * xd[:, c, a] + xd[:, c, b] * yd[:, a, c],
                ],
                axis=-1,
            )
            * l2[:, a, None]
        )
    return np.stack(cols, axis=2) / (4 * geometry.area**2)[:, None, None]


def higher_order_stiffness(geometry: FacetGeometry, membrane_matrix: np.ndarray) -> np.ndarray:
    """``K_h`` (E, 9, 9) [N/m]: the higher-order (drilling) part of the membrane stiffness."""
    area = geometry.area
    t_e = natural_strain_transform(geometry)
    e_nat = np.einsum("eai,ab,ebj->eij", t_e, membrane_matrix, t_e)
    l2 = _squared_edge_lengths(geometry)
    q = [
        (2 * area / 3)[:, None, None] * BETAS[np.array(pattern)][None] / l2[:, :, None]
        for pattern in _Q_PATTERNS
    ]
    k_theta = np.zeros_like(e_nat)
    for q_mid in (0.5 * (q[0] + q[1]), 0.5 * (q[1] + q[2]), 0.5 * (q[2] + q[0])):
        k_theta += np.einsum("eai,eab,ebj->eij", q_mid, e_nat, q_mid)
    k_theta *= (0.75 * BETA_0 * area)[:, None, None]
    t_theta = hierarchical_rotation_matrix(geometry)
    return np.einsum("eai,eab,ebj->eij", t_theta, k_theta, t_theta)


def membrane_stiffness(geometry: FacetGeometry, membrane_matrix: np.ndarray) -> np.ndarray:
    """``K_mem = A B_L^T A_m B_L + K_h`` (E, 9, 9) [N/m] on ``(u1 v1 t1 ... u3 v3 t3)``."""
    b_l = basic_strain_matrix(geometry)
    k_basic = geometry.area[:, None, None] * np.einsum("eai,ab,ebj->eij", b_l, membrane_matrix, b_l)
    return k_basic + higher_order_stiffness(geometry, membrane_matrix)
