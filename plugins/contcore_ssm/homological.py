r"""Gauge-fixed (bordered) solves of the order-``k`` homological equations (spec ssm.md §2.4).

For a multi-index ``m`` with ``Lambda = Lambda_m`` and resonant coordinates ``J`` the unknowns
``(W_m, R_J)`` solve (first-order form, eq. (★) of the spec)

.. math::
    \begin{bmatrix} \Lambda B - A & B V_J \\ U_J^* B & 0 \end{bmatrix}
    \begin{bmatrix} W_m \\ R_J \end{bmatrix} =
    \begin{bmatrix} F_m - B Q_m \\ 0 \end{bmatrix},

the second row being the normal-form gauge ``u_i^* B W_m = 0``.  It is nonsingular at exact
resonance (where ``Lambda B - A`` is singular) and near it.

Second-order form (``n x n``, one factorisation per multi-index): with ``W_m = (w, w')``,
``Q_m = (Q_x, Q_v)`` and ``F_m = (F_x, 0)`` the velocity part is explicit,
``w' = Lambda w + Q_x + \sum_{j \in J} \phi_j R_j``, and

.. math::
    \begin{bmatrix} K + \Lambda C + \Lambda^2 M & G \\ H & E \end{bmatrix}
    \begin{bmatrix} w \\ R_J \end{bmatrix} =
    \begin{bmatrix} F_x - C Q_x - M Q_v - \Lambda M Q_x \\ -\Theta_J^* M Q_x \end{bmatrix},

``G_{:,j} = C\phi_j + (\Lambda + \lambda_j) M \phi_j``,
``H_{i,:} = \theta_i^*(C + (\Lambda + \lambda_i) M)``, ``E_{ij} = \theta_i^* M \phi_j``
(the gauge row ``u_i^* B W_m = 0`` with ``w'`` substituted).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contcore_ssm.spectrum import first_order_matrices


def _solve(matrix, rhs: np.ndarray) -> np.ndarray:
    """Direct solve, sparse LU for sparse matrices."""
    if sp.issparse(matrix):
        return spla.splu(sp.csc_array(matrix)).solve(rhs)
    return np.linalg.solve(matrix, rhs)


def _bordered(core, G: np.ndarray, H: np.ndarray, E: np.ndarray):
    """``[[core, G], [H, E]]`` in the storage kind of ``core``."""
    if sp.issparse(core):
        return sp.block_array(
            [[sp.csc_array(core), sp.csc_array(G)], [sp.csc_array(H), sp.csc_array(E)]], format="csc"
        )
    return np.block([[core, G], [H, E]])


class SecondOrderSolver:
    """Homological solves on ``K + Lambda C + Lambda^2 M`` (size ``n``).

    Parameters
    ----------
    system : MechanicalSystem
    phi, theta : (n, l) complex
        Right/left displacement vectors of the coordinates ``p_a``.
    lam : (l,) complex
        Eigenvalues of the coordinates.
    """

    def __init__(self, system, phi, theta, lam):
        self.M, self.C, self.K = system.M, system.C, system.K
        self.n = system.n
        self.phi, self.theta, self.lam = phi, theta, lam
        self._M_phi = self.M @ phi
        self._C_phi = self.C @ phi
        # rows theta_i^* M and theta_i^* C (as dense rows)
        self._thM = np.conj(self.M.T @ theta).T
        self._thC = np.conj(self.C.T @ theta).T

    def solve(self, Lam: complex, J: np.ndarray, Fx: np.ndarray, Q: np.ndarray):
        """``(W_m, R_J)`` for one multi-index; ``Q`` is the full mixed term ``(Q_x, Q_v)``."""
        n = self.n
        Qx, Qv = Q[:n], Q[n:]
        MQx = self.M @ Qx
        rhs = Fx - self.C @ Qx - self.M @ Qv - Lam * MQx
        core = self.K + Lam * self.C + Lam**2 * self.M
        if J.size == 0:
            w = _solve(core, rhs.astype(complex))
            R = np.zeros(0, dtype=complex)
        else:
            G = self._C_phi[:, J] + (Lam + self.lam[J]) * self._M_phi[:, J]
            H = self._thC[J] + (Lam + self.lam[J])[:, None] * self._thM[J]
            E = self._thM[J] @ self.phi[:, J]
            sol = _solve(_bordered(core, G, H, E), np.concatenate([rhs, -self._thM[J] @ Qx]))
            w, R = sol[:n], sol[n:]
        wdot = Lam * w + Qx + self.phi[:, J] @ R
        return np.concatenate([w, wdot]), R


class FirstOrderSolver:
    """Homological solves on the ``2n`` pencil ``Lambda B - A`` (the reference formulation)."""

    def __init__(self, system, phi, theta, lam):
        self.A, self.B = first_order_matrices(system)
        self.n = system.n
        V = np.concatenate([phi, lam * phi])
        U = np.concatenate([theta, np.conj(lam) * theta])
        self._BV = self.B @ V
        self._UB = np.conj(self.B.T @ U).T

    def solve(self, Lam: complex, J: np.ndarray, Fx: np.ndarray, Q: np.ndarray):
        """``(W_m, R_J)`` for one multi-index."""
        rhs = np.concatenate([Fx, np.zeros(self.n, dtype=complex)]) - self.B @ Q
        core = Lam * self.B - self.A
        if J.size == 0:
            return _solve(core, rhs.astype(complex)), np.zeros(0, dtype=complex)
        k = J.size
        sol = _solve(
            _bordered(core, self._BV[:, J], self._UB[J], np.zeros((k, k))),
            np.concatenate([rhs, np.zeros(k)]),
        )
        return sol[: 2 * self.n], sol[2 * self.n :]
