r"""The full first-order system as a forced :class:`~contcore_model.vector_field.VectorField`.

.. math:: \dot x = v, \qquad
          \dot v = M^{-1}\big(\epsilon\,(a_c \cos\Omega t + a_s \sin\Omega t) - C v - K x - f(x, v)\big),

state ``(x, v)`` of length ``2n``, parameters ``("Omega", "eps")``, period parameter ``Omega``.
This is the independent reference against which SSM reduced models are checked (periodic orbits
of the full system by collocation or shooting).

Jacobians are analytic:

.. math:: \frac{\partial \dot z}{\partial z} = \begin{bmatrix} 0 & I \\
          -M^{-1}(K + \partial_x f) & -M^{-1}(C + \partial_v f)\end{bmatrix},\quad
          \frac{\partial \dot v}{\partial \Omega} = \epsilon t M^{-1}(-a_c\sin\Omega t + a_s \cos\Omega t),\quad
          \frac{\partial \dot v}{\partial \epsilon} = M^{-1} f_{ext}(\Omega t).

Storage: dense arrays for dense systems (vectorised, ``(2n, 2n, m)`` for ``m`` states); for sparse
systems one state at a time, a sparse CSR matrix when ``M`` is diagonal (lumped mass) and a
dense matrix otherwise (``M^{-1}`` couples everything); ``m`` states give a tuple of those.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contcore_model.vector_field import VectorField


class _MassSolver:
    """Applies ``M^{-1}`` to dense columns (dense inverse, diagonal, or sparse LU)."""

    def __init__(self, M):
        if sp.issparse(M):
            diag = M.diagonal()
            self.diagonal = diag if (M - sp.diags_array(diag)).count_nonzero() == 0 else None
            self._lu = None if self.diagonal is not None else spla.splu(sp.csc_array(M))
            self._inv = None
        else:
            self.diagonal, self._lu = None, None
            self._inv = np.linalg.inv(np.asarray(M))

    def __call__(self, b: np.ndarray) -> np.ndarray:
        if self._inv is not None:
            return np.tensordot(self._inv, b, axes=(1, 0))
        if self.diagonal is not None:
            return b / self.diagonal.reshape((-1,) + (1,) * (b.ndim - 1))
        flat = b.reshape(b.shape[0], -1)
        return self._lu.solve(np.asarray(flat, dtype=float)).reshape(b.shape)


def _tensor_jacobian_dense(system, z: np.ndarray) -> np.ndarray:
    """``df/dz`` of shape ``(n, 2n, m)`` for ``z`` of shape ``(2n, m)``."""
    n, m = system.n, z.shape[1]
    jac = np.zeros((n, 2 * n, m))
    for tensor in system.nonlinearity:
        zc = z[tensor.cols]  # (nnz, d, m)
        for a in range(tensor.degree):
            others = np.prod(np.delete(zc, a, axis=1), axis=1)
            np.add.at(jac, (tensor.rows, tensor.cols[:, a]), tensor.values[:, None] * others)
    return jac


def first_order_field(system) -> VectorField:
    """Build the full-system :class:`VectorField` of the module docstring for ``system``."""
    n = system.n
    solve_mass = _MassSolver(system.M)
    a_c = np.asarray(system.forcing.amplitude_cos)
    a_s = np.asarray(system.forcing.amplitude_sin)
    K, C = system.K, system.C

    def split(t, x, p):
        X = np.asarray(x, dtype=float)
        P = np.asarray(p, dtype=float)
        single = X.ndim == 1 and P.ndim == 1 and np.ndim(t) == 0
        X = X.reshape(2 * n, -1)
        P = P.reshape(2, -1)
        T = np.asarray(t, dtype=float).reshape(-1)
        m = max(X.shape[1], P.shape[1], T.size)
        return (np.broadcast_to(X, (2 * n, m)), np.broadcast_to(P, (2, m)),
                np.broadcast_to(T, (m,)), single)

    def f(t, x, p):
        X, P, T, single = split(t, x, p)
        Omega, eps = P
        xx, vv = X[:n], X[n:]
        load = eps * (np.outer(a_c, np.cos(Omega * T)) + np.outer(a_s, np.sin(Omega * T)))
        acc = solve_mass(load - C @ vv - K @ xx - system.internal_force(xx, vv))
        out = np.concatenate([vv, acc])
        return out[:, 0] if single else out

    def dfdx_dense(t, x, p):
        X, _, _, single = split(t, x, p)
        m = X.shape[1]
        df = _tensor_jacobian_dense(system, X)
        Kd = K.toarray() if sp.issparse(K) else np.asarray(K)
        Cd = C.toarray() if sp.issparse(C) else np.asarray(C)
        lower = -solve_mass(np.concatenate([Kd, Cd], axis=1)[:, :, None] + df)
        upper = np.zeros((n, 2 * n, m))
        upper[np.arange(n), n + np.arange(n)] = 1.0
        J = np.concatenate([upper, lower], axis=0)
        return J[:, :, 0] if single else J

    def dfdx_sparse_one(x):
        dfx, dfv = system.internal_force_jacobian(x[:n], x[n:])
        stiffness = sp.csr_array(K + dfx)
        damping = sp.csr_array(C + dfv)
        eye = sp.eye_array(n, format="csr")
        if solve_mass.diagonal is not None:
            inv = sp.diags_array(1.0 / solve_mass.diagonal)
            return sp.block_array([[None, eye], [-(inv @ stiffness), -(inv @ damping)]], format="csr")
        lower = -solve_mass(sp.hstack([stiffness, damping]).toarray())
        upper = np.hstack([np.zeros((n, n)), np.eye(n)])
        return np.vstack([upper, lower])

    def dfdx_sparse(t, x, p):
        X, _, _, single = split(t, x, p)
        jacs = tuple(dfdx_sparse_one(X[:, j]) for j in range(X.shape[1]))
        return jacs[0] if single else jacs

    def dfdp(t, x, p):
        X, P, T, single = split(t, x, p)
        Omega, eps = P
        m = X.shape[1]
        dOmega = solve_mass(eps * T * (np.outer(-a_c, np.sin(Omega * T)) + np.outer(a_s, np.cos(Omega * T))))
        deps = solve_mass(np.outer(a_c, np.cos(Omega * T)) + np.outer(a_s, np.sin(Omega * T)))
        out = np.zeros((2 * n, 2, m))
        out[n:, 0], out[n:, 1] = dOmega, deps
        return out[:, :, 0] if single else out

    names = tuple(f"x{i + 1}" for i in range(n)) + tuple(f"v{i + 1}" for i in range(n))
    return VectorField(
        dim=2 * n, parameters=("Omega", "eps"), f=f,
        dfdx=dfdx_sparse if system.is_sparse else dfdx_dense, dfdp=dfdp, autonomous=False,
        period_parameter="Omega", state_names=names, name=f"{system.name} (full, first order)",
    )
