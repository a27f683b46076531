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

Gauges (spec §2.4).  Every solution of the invariance equation at ``p^m`` differs from the
bordered one by ``W_m -> W_m + V_J c``, ``R_J -> R_J - diag(Lambda - lambda_J) c`` (because
``A v_i = lambda_i B v_i``), for any ``c``.  Two choices of ``c`` are offered:

* ``"normal-form"``: ``c = 0``, i.e. ``u_i^* B W_m = 0`` for every resonant ``i``;
* ``"ssmtool"``: SSMTool's choice, the Euclidean minimum-norm solution in ``C^{2n}`` of
  ``(Lambda B - A) W_m = b_m`` (MATLAB ``lsqminnorm``), taken only where ``Lambda B - A`` is
  singular, i.e. for the resonant ``i`` with relative spectral detuning
  ``|Lambda - lambda_i| / |lambda_i| <= EXACT_RESONANCE_TOL``:
  ``c_S = -V_S^+ W_m`` (the projection of ``W_m`` off ``span V_S``).  Where the detuning is larger
  the matrix is regular and ``b_m`` has no component along ``u_i`` (``u_i^* b_m = 0`` by the choice
  of ``R``), so its ordinary solve is the normal-form one: ``c = 0``, as SSMTool.  The ``R``
  correction ``-(Lambda - lambda_i) c_i`` (``<= EXACT_RESONANCE_TOL |lambda_i| |c_i|``) keeps the
  invariance exact where SSMTool leaves that residual; it makes the coefficients continuous as the
  detuning goes to zero inside the tolerance.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contcore_ssm.spectrum import first_order_matrices

#: Gauges of the resonant homological solves (module docstring).
GAUGES = ("normal-form", "ssmtool")

#: Relative spectral detuning ``|Lambda_m - lambda_i| / |lambda_i|`` at or below which a resonant
#: solve counts as exactly resonant (``Lambda_m B - A`` singular) in the ``"ssmtool"`` gauge.  Exact
#: resonances built into a model (the two-dof oscillators: ``K = diag(1, 4)``, ``c2 = 2 c1``) hold to
#: round-off (``~1e-15``); ``1e-8 ~ sqrt(machine eps)`` separates them from physical detunings (the
#: beam: 1.3e-4, the shell: 1.1e-3).
EXACT_RESONANCE_TOL = 1e-8

#: Resonant solves with detuning in ``(EXACT_RESONANCE_TOL, NEAR_EXACT_FACTOR * EXACT_RESONANCE_TOL]``
#: are regular but close to the switch: there the ``"ssmtool"`` coefficients jump (by ``O(1)``,
#: from the minimum-norm to the normal-form gauge) as the detuning crosses the tolerance, and
#: :class:`NearExactResonanceWarning` says so.
NEAR_EXACT_FACTOR = 1e3


class NearExactResonanceWarning(UserWarning):
    """A resonance is just too detuned to count as exact in the ``"ssmtool"`` gauge (see the module)."""


def singular_coordinates(Lam: complex, lam_J: np.ndarray, tol: float = EXACT_RESONANCE_TOL) -> np.ndarray:
    """Boolean mask of the resonant coordinates with ``|Lam - lambda_i| <= tol |lambda_i|``."""
    return np.abs(Lam - lam_J) <= tol * np.abs(lam_J)


def minimum_norm_gauge(W: np.ndarray, R: np.ndarray, Lam: complex, lam_J: np.ndarray, V_J: np.ndarray,
                       tol: float = EXACT_RESONANCE_TOL):
    r"""Move a normal-form-gauge ``(W_m, R_J)`` to SSMTool's minimum-norm gauge.

    For the exactly resonant coordinates ``S`` (see :func:`singular_coordinates`):
    ``c = -V_S^+ W_m``, ``W_m + V_S c`` (the minimum-norm member of ``W_m + span V_S``) and
    ``R_S - (Lam - lambda_S) c`` (module docstring).  ``V_J`` are the first-order right vectors
    ``(phi_j, lambda_j phi_j)`` of the resonant coordinates, in the order of ``R``.
    """
    S = np.flatnonzero(singular_coordinates(Lam, lam_J, tol))
    if S.size == 0:
        return W, R
    V = V_J[:, S]
    c = -np.linalg.lstsq(V, W, rcond=None)[0]
    R = R.copy()
    R[S] -= (Lam - lam_J[S]) * c
    return W + V @ c, R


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
    gauge : {"normal-form", "ssmtool"}
        Gauge of the resonant solves (module docstring).
    """

    def __init__(self, system, phi, theta, lam, gauge: str = "normal-form"):
        self.M, self.C, self.K = system.M, system.C, system.K
        self.n = system.n
        self.phi, self.theta, self.lam = phi, theta, lam
        self.gauge = gauge
        self._V = np.concatenate([phi, lam * phi])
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
        W = np.concatenate([w, wdot])
        if self.gauge == "ssmtool" and J.size:
            return minimum_norm_gauge(W, R, Lam, self.lam[J], self._V[:, J])
        return W, R


class FirstOrderSolver:
    """Homological solves on the ``2n`` pencil ``Lambda B - A`` (the reference formulation).

    Parameters as :class:`SecondOrderSolver`.
    """

    def __init__(self, system, phi, theta, lam, gauge: str = "normal-form"):
        self.A, self.B = first_order_matrices(system)
        self.n = system.n
        self.lam, self.gauge = lam, gauge
        V = np.concatenate([phi, lam * phi])
        self._V = V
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
        W, R = sol[: 2 * self.n], sol[2 * self.n :]
        if self.gauge == "ssmtool":
            return minimum_norm_gauge(W, R, Lam, self.lam[J], self._V[:, J])
        return W, R
