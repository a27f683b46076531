r"""Plate-bending stiffness of the flat facet: Allman's (1976) cubic triangle in hybrid form.

Seven polynomial moment modes ``M^(m) = D_b kappa^(m)`` (kappa of the monomials x^2, xy,
y^2, x^3, x^2 y, x y^2, y^3) are paired with a boundary displacement field that is the
cubic Hermite interpolant of the nodal ``w`` and tangential slopes along each edge, with
a linear normal slope (spec shell_fe.md, Sect. 6).  With

.. math:: H_{mn} = \int_A \kappa^{(m)T} D_b\,\kappa^{(n)}\,dA,\qquad
          G_m a = \sum_k R^{(m)}_k w_k - \sum_e V^{(m)}_{n,e}\int_e w\,ds
                  + \sum_e \int_e M^{(m)}_{nn}\,\partial_n w\,ds,

(``R_k`` the corner jumps of the twisting moment ``M_nt``, ``V_n = Q.n + d M_nt/ds`` the
Kirchhoff shear), the stiffness on Allman's nodal variables ``(w, w_x, w_y)`` is
``G^T H^{-1} G``.  It is mapped to the shell DOFs ``(w, theta_x, theta_y)`` by
``w_x = -theta_y``, ``w_y = theta_x`` and symmetrised.
"""

from __future__ import annotations

import numpy as np

from contcore_shell.facet_geometry import FacetGeometry

# Curvatures (w_xx, w_yy, 2 w_xy) of the seven modes: kappa = K0 + KX x + KY y.
_K0 = np.zeros((7, 3))
_K0[0], _K0[1], _K0[2] = (2, 0, 0), (0, 0, 2), (0, 2, 0)
_KX = np.zeros((7, 3))
_KX[3], _KX[4], _KX[5] = (6, 0, 0), (0, 0, 4), (0, 2, 0)
_KY = np.zeros((7, 3))
_KY[4], _KY[5], _KY[6] = (2, 0, 0), (0, 0, 4), (0, 6, 0)

# (w, w_x, w_y) = P (w, theta_x, theta_y) at each node.
_ALLMAN_FROM_SHELL = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def _normal_twist(m: np.ndarray, n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(M_nn, M_nt)`` of moments ``m[..., (xx, yy, xy)]`` on normals ``n[..., (x, y)]``."""
    nx, ny = n[..., 0], n[..., 1]
    mxx, myy, mxy = m[..., 0], m[..., 1], m[..., 2]
    m_nn = mxx * nx**2 + myy * ny**2 + 2 * mxy * nx * ny
    m_nt = (myy - mxx) * nx * ny + mxy * (nx**2 - ny**2)
    return m_nn, m_nt


def _mode_moments(x: np.ndarray, y: np.ndarray, bending_matrix: np.ndarray) -> np.ndarray:
    """Moments (..., 7, 3) of the seven modes at points ``x, y`` of shape (...)."""
    kappa = _K0 + _KX * x[..., None, None] + _KY * y[..., None, None]
    return kappa @ bending_matrix.T


def hybrid_matrices(geometry: FacetGeometry, bending_matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``H`` (E, 7, 7) and ``G`` (E, 7, 9) of the hybrid formulation (G on ``(w, w_x, w_y)`` per node)."""
    xy = geometry.xy
    area = geometry.area
    mid = 0.5 * (xy + np.roll(xy, -1, axis=1))
    kappa_mid = _K0 + _KX * mid[..., 0, None, None] + _KY * mid[..., 1, None, None]
    h = np.einsum("e,ekma,ab,eknb->emn", area / 3, kappa_mid, bending_matrix, kappa_mid)

    start, end = xy, np.roll(xy, -1, axis=1)  # edge e runs from node e to node e+1
    chord = end - start
    length = np.linalg.norm(chord, axis=2)
    t = chord / length[..., None]
    n = np.stack([t[..., 1], -t[..., 0]], axis=-1)
    m_start = _mode_moments(start[..., 0], start[..., 1], bending_matrix)  # (E, 3, 7, 3)
    m_end = _mode_moments(end[..., 0], end[..., 1], bending_matrix)
    mnn_i, mnt_i = _normal_twist(m_start, n[:, :, None, :])
    mnn_j, mnt_j = _normal_twist(m_end, n[:, :, None, :])

    dmx, dmy = _KX @ bending_matrix.T, _KY @ bending_matrix.T  # (7, 3) moment gradients
    shear = np.stack([dmx[:, 0] + dmy[:, 2], dmx[:, 2] + dmy[:, 1]], axis=-1)  # (7, 2)
    _, dmnt_dx = _normal_twist(dmx[None, None], n[:, :, None, :])
    _, dmnt_dy = _normal_twist(dmy[None, None], n[:, :, None, :])
    v_n = (
        np.einsum("mc,ekc->ekm", shear, n)
        + t[..., 0, None] * dmnt_dx
        + t[..., 1, None] * dmnt_dy
    )

    g = np.zeros((geometry.n_elements, 7, 3, 3))  # (E, mode, node, (w, w_x, w_y))
    for e in range(3):
        i, j = e, (e + 1) % 3
        ell = length[:, e, None]
        tx, ty = t[:, e, 0, None], t[:, e, 1, None]
        nx, ny = n[:, e, 0, None], n[:, e, 1, None]
        vn = v_n[:, e]
        # Corner jumps of M_nt: this edge ends at j and starts at i.
        g[:, :, j, 0] += mnt_j[:, e]
        g[:, :, i, 0] -= mnt_i[:, e]
        # -V_n times the integral of the cubic Hermite w along the edge.
        g[:, :, i, 0] -= vn * ell / 2
        g[:, :, j, 0] -= vn * ell / 2
        g[:, :, i, 1] -= vn * ell**2 / 12 * tx
        g[:, :, i, 2] -= vn * ell**2 / 12 * ty
        g[:, :, j, 1] += vn * ell**2 / 12 * tx
        g[:, :, j, 2] += vn * ell**2 / 12 * ty
        # Linear M_nn times linear normal slope.
        wi = ell / 6 * (2 * mnn_i[:, e] + mnn_j[:, e])
        wj = ell / 6 * (mnn_i[:, e] + 2 * mnn_j[:, e])
        g[:, :, i, 1] += wi * nx
        g[:, :, i, 2] += wi * ny
        g[:, :, j, 1] += wj * nx
        g[:, :, j, 2] += wj * ny
    return h, g.reshape(geometry.n_elements, 7, 9)


def bending_stiffness(geometry: FacetGeometry, bending_matrix: np.ndarray) -> np.ndarray:
    """``K_bend`` (E, 9, 9) [N m] on ``(w1 theta_x1 theta_y1 ... w3 theta_x3 theta_y3)``."""
    h, g = hybrid_matrices(geometry, bending_matrix)
    k9 = np.einsum("emi,emj->eij", g, np.linalg.solve(h, g))
    p = np.kron(np.eye(3), _ALLMAN_FROM_SHELL)
    k = np.einsum("ai,eab,bj->eij", p, k9, p)
    return 0.5 * (k + np.swapaxes(k, 1, 2))
