r"""The harmonic-balance Jacobian of a large model as products, its preconditioner and Hill solves.

For finite-element models the assembled Jacobian of :mod:`contcore_hb.balance` has
``nnz(K_t) (2 H + 1)^2`` entries and its sparse LU fills badly (shell, ``H = 5``: 3.9 million
entries, 26 million in the factors, tens of seconds).  Instead, at one orbit ``X`` the sample
tangents ``K_t(tau_j) = df/dx``, ``D_t(tau_j) = df/dx'`` are computed once and

* ``J_X Y = Omega^2 D^2 Y M^T + Omega D Y C^T + Y K^T + F[K_t(tau_j) y(tau_j) + D_t(tau_j) y'(tau_j)]``
  costs two FFTs and ``N`` sparse products (one AFT of the linearised force, spec §1);
* the preconditioner is ``J_X`` with the tangents replaced by their means
  ``\bar K_t = (1/N) sum_j K_t(tau_j)``, ``\bar D_t``: block diagonal over harmonics, each
  block ``[[A_k, B_k], [-B_k, A_k]]`` (``A_k = K + \bar K_t - k^2 Omega^2 M``,
  ``B_k = k Omega (C + \bar D_t)``) solved as the complex ``n x n`` system
  ``(A_k + i B_k)(c_k - i s_k) = r_{c,k} - i r_{s,k}``, one sparse LU per harmonic.  It is
  exact at zero amplitude and misses only the oscillating part of the tangent;
* ``Q(sigma)^{-1}`` (Hill's shift-invert; ``Q(0) = J_X``) is GMRES
  (``scipy.sparse.linalg.gmres``) with the same preconditioner shifted: on harmonic ``k``
  the time derivative of ``e^{sigma t} e^{i k tau}`` is ``sigma + i k Omega``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contcore.errors import ConvergenceError


class Linearisation:
    """The linearised balance at one orbit (module docstring).

    Parameters
    ----------
    balance : HarmonicBalance
        System and basis.
    X : (m, n) array
        Coefficients of the orbit.
    omega : float
        Forcing frequency.
    """

    def __init__(self, balance, X: np.ndarray, omega: float):
        self.balance, self.omega = balance, float(omega)
        system, basis = balance.system, balance.basis
        x, v = balance.samples(X, omega)
        pairs = [system.internal_force_jacobian(x[j], v[j]) for j in range(basis.samples)]
        self.stiffness = [sp.csr_array(p[0]) for p in pairs]
        self.damping = [sp.csr_array(p[1]) for p in pairs] if balance.velocity_dependent else None
        self.x_tau = v / omega
        self._blocks = {}
        self.products = 0

    def _nonlinear(self, Y: np.ndarray) -> np.ndarray:
        basis = self.balance.basis
        y = basis.to_samples(Y)
        f = np.stack([k @ yj for k, yj in zip(self.stiffness, y)])
        if self.damping is not None:
            yv = self.omega * basis.to_samples(basis.differentiate(Y))
            f = f + np.stack([d @ yj for d, yj in zip(self.damping, yv)])
        return basis.to_coefficients(f)

    def apply(self, Y: np.ndarray) -> np.ndarray:
        """``J_X Y`` for coefficients ``Y`` ``(m, n)``."""
        self.products += 1
        return self.balance.linear_part(Y, self.omega) + self._nonlinear(Y)

    def d_omega(self, X: np.ndarray) -> np.ndarray:
        """``dR / dOmega`` at the orbit ``X`` ``(m, n)``."""
        b = self.balance
        D = b.basis.derivative
        out = 2 * self.omega * (D @ D @ b.mass_product(X)) + D @ b.damping_product(X)
        if self.damping is not None:
            out = out + b.basis.to_coefficients(np.stack([d @ xt for d, xt in zip(self.damping, self.x_tau)]))
        return out

    def hill_damping(self, P: np.ndarray) -> np.ndarray:
        """``Delta_1 P = 2 Omega D P M^T + P C^T + F[D_t(tau_j) p(tau_j)]`` (spec §2)."""
        b = self.balance
        out = 2 * self.omega * (b.basis.derivative @ b.mass_product(P)) + b.damping_product(P)
        if self.damping is not None:
            p = b.basis.to_samples(P)
            out = out + b.basis.to_coefficients(np.stack([d @ pj for d, pj in zip(self.damping, p)]))
        return out

    def _factor(self, sigma: float):
        """Sparse LUs of the mean-tangent blocks ``K + Kbar + (sigma + i k Omega)(C + Dbar) + (sigma + i k Omega)^2 M``."""
        b, omega = self.balance, self.omega
        stiffness = sp.csc_matrix(b.K + sum(self.stiffness) / len(self.stiffness))
        damping = sp.csc_matrix(b.C + (sum(self.damping) / len(self.damping) if self.damping is not None else 0 * b.C))
        mass = sp.csc_matrix(b.M)
        blocks = []
        for k in range(b.basis.harmonics + 1):
            s = sigma + 1j * k * omega if k else sigma
            a = sp.csc_matrix(stiffness + s * damping + s**2 * mass)
            a.sort_indices()
            blocks.append(spla.splu(a))
        self._blocks[sigma] = blocks

    def precondition(self, R: np.ndarray, sigma: float = 0.0) -> np.ndarray:
        """The block-diagonal mean-tangent inverse of ``Q(sigma)`` applied to coefficients ``R`` ``(m, n)``."""
        if sigma not in self._blocks:
            self._factor(sigma)
        blocks = self._blocks[sigma]
        out = np.empty_like(R)
        out[0] = blocks[0].solve(R[0])
        for k in range(1, self.balance.basis.harmonics + 1):
            z = blocks[k].solve(R[2 * k - 1] - 1j * R[2 * k])
            out[2 * k - 1], out[2 * k] = z.real, -z.imag
        return out

    def apply_shifted(self, Y: np.ndarray, sigma: float) -> np.ndarray:
        """``Q(sigma) Y = (Delta_0 + sigma Delta_1 + sigma^2 Delta_2) Y``."""
        out = self.apply(Y)
        if sigma != 0.0:
            out = out + sigma * self.hill_damping(Y) + sigma**2 * self.balance.mass_product(Y)
        return out

    def solve(self, R: np.ndarray, sigma: float = 0.0, rtol: float = 1e-10, max_iter: int = 200) -> np.ndarray:
        """``Q(sigma)^{-1} R`` (``J_X^{-1} R`` at ``sigma = 0``) by right-preconditioned GMRES to ``rtol``.

        Raises ConvergenceError if GMRES does not reach ``rtol`` in ``max_iter`` products.
        """
        shape, size = R.shape, R.size
        op = spla.LinearOperator(
            (size, size), dtype=float,
            matvec=lambda y: self.apply_shifted(self.precondition(y.reshape(shape), sigma), sigma).ravel())
        y, info = spla.gmres(op, R.ravel(), rtol=rtol, atol=0.0, restart=max_iter, maxiter=1)
        if info != 0:
            raise ConvergenceError(f"harmonic balance: GMRES on Q({sigma:.3g}) did not reach rtol = {rtol:.1e} "
                                   f"in {max_iter} products (near-singular at this shift, or the mean-tangent "
                                   "preconditioner is too weak)")
        return self.precondition(y.reshape(shape), sigma)
