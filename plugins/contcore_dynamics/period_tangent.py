r"""The exact linearisation of the discrete period map along a stored orbit, as a matrix-free operator.

One period of ``N`` Newmark-family steps (:mod:`contcore_dynamics.implicit_schemes`) maps the
state ``z = (x_0, x'_0)`` (acceleration made consistent, ``a_0 = -M^{-1} g_0``) to
``Phi(z) = (x_N, x'_N)``. Differentiating step ``n``'s balance at its converged ``a_{n+1}``
(the equations of :func:`contcore_dynamics.structural_integration.integrate_with_sensitivities`),

.. math::

    S_{n+1}\,\delta a_{n+1} &= -(1-\alpha_f)\bigl[K_{n+1}\,\delta x^p + C_{n+1}\,\delta v^p\bigr]
        - \alpha_m M\,\delta a_n - \alpha_f\bigl[K_n\,\delta x_n + C_n\,\delta v_n\bigr]
        - (1-\alpha_f)\bigl[K_{n+1}\partial_h x_{n+1} + C_{n+1}\partial_h v_{n+1}\bigr]\delta h, \\
    \delta x^p &= \delta x_n + h\,\delta v_n + h^2(\tfrac12-\beta)\,\delta a_n, \qquad
    \delta v^p = \delta v_n + h(1-\gamma)\,\delta a_n, \\
    \delta x_{n+1} &= \delta x^p + h^2\beta\,\delta a_{n+1}, \qquad
    \delta v_{n+1} = \delta v^p + h\gamma\,\delta a_{n+1},

with ``K_j = K + f_{,x}``, ``C_j = C + f_{,v}`` at the converged state of step ``j``,
``S_j = (1-alpha_m) M + (1-alpha_f)(h gamma C_j + h^2 beta K_j)`` the effective matrix of the
step's corrector *at the converged state* and ``delta a_0 = -M^{-1}(K_0 delta x_0 + C_0
delta v_0)``. The forcing phases per step do not depend on ``Omega``, so
``d Phi / d Omega = (d Phi / d h)(-h / Omega)``.

:func:`tangent_march` marches one period and factorises every ``S_{n+1}`` once, at the step's
converged state; that factorisation is also the next step's Newton matrix (it is ``O(h)`` away
from the next tangent), so a march costs ``N`` factorisations and few corrections. The
:class:`PeriodTangent` it returns keeps the factorisations and the tangents ``K_j, C_j``, and
applies ``Phi'(z)`` (and the ``Omega`` column) to a vector or a block of columns with one
triangular solve per step: the products are those of the exactly solved discrete map to
round-off (the march itself solves each step to its balance tolerance), with no
finite-difference step. Memory: ``N`` sparse LU factors and ``2N`` sparse tangents (the
1320-DOF shell at ``N = 200``: about 0.7 GB).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from attrs import frozen
from scipy.sparse.linalg import splu

from contcore.errors import ProblemSpecError
from contcore_dynamics.period_map import StepMarcher


@frozen(kw_only=True, eq=False)
class PeriodTangent:
    """``Phi'(z)`` and ``d Phi / d Omega`` of one period march (module docstring).

    Parameters
    ----------
    marcher : StepMarcher
        The march's operators, step ``h`` and scheme.
    final : (2n,) array
        ``Phi(z) = (x_N, x'_N)``.
    states : (2n, N + 1) array
        ``(x_j, x'_j)`` at every step.
    accelerations : (n, N + 1) array
        ``a_j`` at every step.
    stiffness : tuple of sparse arrays
        ``K_j = K + f_{,x}`` at the converged state of step ``j = 0..N``.
    damping : tuple of sparse arrays
        ``C_j = C + f_{,v}``.
    factors : tuple
        ``splu`` of ``S_j`` for ``j = 1..N``.
    n_corrections : int
        Newton corrections of the march.
    """

    marcher: StepMarcher
    final: np.ndarray
    states: np.ndarray
    accelerations: np.ndarray
    stiffness: tuple
    damping: tuple
    factors: tuple
    n_corrections: int

    @property
    def n(self) -> int:
        """Degrees of freedom."""
        return self.marcher.system.n

    def apply(self, P: np.ndarray, omega: np.ndarray | float | None = None) -> np.ndarray:
        """``Phi'(z) P + (d Phi / d Omega) omega`` for ``P`` of shape ``(2n,)`` or ``(2n, m)``.

        ``omega`` (a scalar, or ``(m,)`` for a block) weighs the ``Omega`` column; ``None``
        leaves it out. Returns the shape of ``P``.
        """
        P = np.asarray(P, float)
        vector = P.ndim == 1
        block = P.reshape(P.shape[0], -1)
        n, m = self.n, block.shape[1]
        if block.shape[0] != 2 * n:
            raise ProblemSpecError(f"`P` has {P.shape[0]} rows; the period map's state has {2 * n}")
        weights = None if omega is None else np.broadcast_to(np.asarray(omega, float), (m,))
        out = self._propagate(block, weights)
        return out[:, 0] if vector else out

    def _propagate(self, block, weights):
        mk, s, h = self.marcher, self.marcher.s, self.marcher.h
        n = self.n
        dx, dv = block[:n].copy(), block[n:].copy()
        da = -self._mass_solve(self.stiffness[0] @ dx + self.damping[0] @ dv)
        x, a = self.states, self.accelerations
        cf, cm = 1.0 - s.alpha_f, s.alpha_m
        for k in range(self.marcher.N):
            k0, c0, k1, c1 = self.stiffness[k], self.damping[k], self.stiffness[k + 1], self.damping[k + 1]
            dxp = dx + h * dv + h * h * (0.5 - s.beta) * da
            dvp = dv + h * (1 - s.gamma) * da
            rhs = cf * (k1 @ dxp + c1 @ dvp)
            if cm:
                rhs += cm * (mk.M @ da)
            if s.alpha_f:
                rhs += s.alpha_f * (k0 @ dx + c0 @ dv)
            if weights is not None:
                # d/dh of x_{n+1}, v_{n+1} at fixed accelerations, times dh/dOmega = -h/Omega
                dxh = x[n:, k] + 2 * h * (0.5 - s.beta) * a[:, k] + 2 * h * s.beta * a[:, k + 1]
                dvh = (1 - s.gamma) * a[:, k] + s.gamma * a[:, k + 1]
                dh = weights * (-h / mk.Omega)
                rhs += cf * np.outer(k1 @ dxh + c1 @ dvh, dh)
                dxp = dxp + np.outer(dxh, dh)
                dvp = dvp + np.outer(dvh, dh)
            da = -_solve(self.factors[k], rhs)
            dx = dxp + h * h * s.beta * da
            dv = dvp + h * s.gamma * da
        return np.vstack([dx, dv])

    def _mass_solve(self, rhs):
        return _solve(self.marcher.mass_lu, rhs)

    def dense(self, chunk: int = 64) -> np.ndarray:
        """The ``(2n, 2n)`` monodromy matrix, ``chunk`` columns at a time."""
        size = 2 * self.n
        out = np.empty((size, size))
        for j in range(0, size, chunk):
            out[:, j : j + chunk] = self._propagate(np.eye(size)[:, j : j + chunk], None)
        return out


def _solve(lu, rhs):
    # SuperLU's multi-column solve is fast only on Fortran-ordered blocks
    # (contcore_dynamics.structural_integration._solve_columns)
    return lu.solve(np.asfortranarray(rhs))


def _tangents(marcher: StepMarcher, x, v):
    fx, fv = marcher.system.internal_force_jacobian(x, v)
    kt = sp.csr_array(marcher.K + fx)
    # a model without velocity-dependent forces keeps its damping matrix (no copy per step)
    moving = fv.nnz if sp.issparse(fv) else np.any(fv)
    ct = sp.csr_array(marcher.C + fv) if moving else marcher.C
    return kt, ct


def tangent_march(marcher: StepMarcher, z0) -> PeriodTangent:
    """March one period from ``z0 = (x_0, x'_0)``, factorising each step's effective matrix once.

    Each step's corrector starts from the factorisation of the previous step's converged
    state (refactoring only if the iteration contracts too slowly, as in
    :meth:`~contcore_dynamics.period_map.StepMarcher.step`); after convergence ``S`` is
    factorised at the new state and kept (module docstring).
    """
    n, N = marcher.system.n, marcher.N
    z0 = np.asarray(z0, float)
    if z0.shape != (2 * n,) or not np.all(np.isfinite(z0)):
        raise ProblemSpecError(f"`z0` must be a finite state (x, x') of shape ({2 * n},), got {z0.shape}")
    x, v = z0[:n].copy(), z0[n:].copy()
    a, g = marcher.consistent_acceleration(x, v)
    marcher.factors = []
    kt, ct = _tangents(marcher, x, v)
    stiffness, damping, factors = [kt], [ct], []
    current = _factor(marcher, kt, ct)
    states, accelerations = [z0.copy()], [a]
    previous, corrections = None, 0
    for k in range(N):
        guess = None if previous is None else 2 * a - previous
        previous = a
        x, v, a, g, _, it, _ = marcher.step(k, x, v, a, g, current, None, guess)
        corrections += it
        kt, ct = _tangents(marcher, x, v)
        stiffness.append(kt)
        damping.append(ct)
        current = _factor(marcher, kt, ct)
        factors.append(marcher.factors[current])
        states.append(np.concatenate([x, v]))
        accelerations.append(a)
    # only the exact factorisations are kept; stale ones made inside a step are dropped
    marcher.factors = []
    states = np.stack(states, axis=1)
    return PeriodTangent(marcher=marcher, final=states[:, -1].copy(), states=states,
                         accelerations=np.stack(accelerations, axis=1), stiffness=tuple(stiffness),
                         damping=tuple(damping), factors=tuple(factors), n_corrections=corrections)


#: SuperLU in its symmetric mode: a minimum-degree order of ``S + S^T`` and diagonal pivots
#: unless one falls below 0.01 of its column (threshold pivoting, as MA57's default). Still an
#: LU of ``S`` itself, for any ``S``; on the shell's (symmetric) effective matrix it fills
#: 162 k entries in 53 ms against COLAMD's 212 k in 90 ms, and solves in 1.7 ms against 2.7 ms.
_LU_OPTIONS = dict(permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.01, options=dict(SymmetricMode=True))


def _factor(marcher: StepMarcher, kt, ct) -> int:
    tangent = marcher.s.tangent(marcher.M, ct, kt, marcher.h)
    marcher.factors.append(splu(sp.csc_matrix(tangent), **_LU_OPTIONS))
    return len(marcher.factors) - 1
