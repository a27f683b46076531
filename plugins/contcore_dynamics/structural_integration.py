r"""Implicit time integration of finite-element :class:`MechanicalSystem` models.

Marches ``M x'' + C x' + K x + f(x, x') = eps (a_c cos(Omega t) + a_s sin(Omega t))`` with a
scheme of :mod:`contcore_dynamics.implicit_schemes` at a fixed number of steps per forcing
period ``T = 2 pi / Omega`` (the paper's shell runs use generalized-alpha with 500 steps per
period, Sect. 5 and Appendix). Each step solves the balance for ``a_{n+1}`` by a modified
Newton method: the sparse LU factorization of the tangent

.. math:: S = (1 - \alpha_m) M + (1 - \alpha_f)\bigl(h\gamma (C + f_{,v}) + h^2\beta (K + f_{,x})\bigr)

is kept across iterations and steps and refactored only when the iteration contracts too
slowly (at the observed rate more than ``max_stale`` further corrections would be needed) or
diverges, so a linear system is factored once per run. The polynomial forces and their
Jacobian are evaluated by :class:`~contcore_dynamics.compiled_forces.CompiledForces` (or by the
system's own methods where a problem package overrides them, :func:`~contcore_dynamics.compiled_forces.forces_of`).

:func:`integrate_with_sensitivities` also propagates the exact derivatives of the discrete
map ``(x_0, x'_0) -> (x_N, x'_N)`` (with the initial acceleration consistent with the
equation of motion) and of its dependence on the step ``h``: the shooting method of
:mod:`contcore_dynamics.shooting` uses them as the monodromy matrix of the discretized flow.
"""

from __future__ import annotations

import logging

import numpy as np
import scipy.sparse as sp
from attrs import frozen
from scipy.sparse.linalg import splu

from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_dynamics.compiled_forces import forces_of
from contcore_dynamics.implicit_schemes import ImplicitScheme, generalized_alpha
from contcore_dynamics.trajectory import Trajectory

logger = logging.getLogger(__name__)


@frozen(kw_only=True)
class NewtonSettings:
    """Settings of the per-step modified Newton iteration.

    Parameters
    ----------
    tol : float
        Converged when ``max|R| <= tol * (largest term of the balance)``. Polynomial forces
        expanded in monomials cancel heavily, so round-off can stall the residual near
        ``1e-11`` relative on stiff FE models; tighten only for small, well-scaled systems.
    max_iter : int
        Iterations allowed per step (the step fails beyond).
    max_stale : float
        Refactor the tangent when, at the observed contraction rate of the corrections, more
        than this many further iterations would be needed.
    """

    tol: float = 1e-8
    max_iter: int = 30
    max_stale: float = 2.0


def _sparse(a):
    return sp.csr_array(a) if sp.issparse(a) else sp.csr_array(np.asarray(a, float))


class _Marcher:
    """Working state of one integration: operators, factorization and counters."""

    def __init__(self, system, scheme: ImplicitScheme, h: float, newton: NewtonSettings):
        self.system = system
        self.scheme = scheme
        self.h = h
        self.newton = newton
        self.M, self.C, self.K = (_sparse(m) for m in (system.M, system.C, system.K))
        self.linear = not any(t.nnz for t in system.nonlinearity)
        self.forces = None if self.linear else forces_of(system)
        self.lu = None
        self.n_factorizations = 0
        self.n_iterations = 0
        self.max_step_iterations = 0

    def internal(self, x, v):
        """``C v + K x + f(x, v)``."""
        out = self.C @ v + self.K @ x
        return out + self.forces.force(x, v) if not self.linear else out

    def internal_parts(self, x, v):
        """``(C v + K x + f, max |C v|, |K x|, |f|)``: the force and the sizes of its terms."""
        cv, kx = self.C @ v, self.K @ x
        size = max(float(np.max(np.abs(cv))), float(np.max(np.abs(kx))))
        if self.linear:
            return cv + kx, size
        f = self.forces.force(x, v)
        return cv + kx + f, max(size, float(np.max(np.abs(f))))

    def tangents(self, x, v):
        """``(K + f_x, C + f_v)`` at one state."""
        if self.linear:
            return self.K, self.C
        fx, fv = self.forces.jacobian(x, v)
        return self.K + fx, self.C + fv

    def tangent(self, x, v):
        kt, ct = self.tangents(x, v)
        return self.scheme.tangent(self.M, ct, kt, self.h)

    def factor(self, x, v):
        self.lu = splu(sp.csc_matrix(self.tangent(x, v)))
        self.n_factorizations += 1

    def initial_acceleration(self, x, v, load):
        """``a_0 = M^{-1}(F_0 - C v_0 - K x_0 - f(x_0, v_0))``."""
        return splu(sp.csc_matrix(self.M)).solve(load - self.internal(x, v))

    def step(self, x, v, a, g, load_next):
        """One step from ``(x, v, a)`` with ``g = C v + K x + f - F_n``; ``None`` on failure.

        Converged when the balance residual is below ``tol`` times the largest of its terms
        (inertia, damping, stiffness, nonlinear and external forces), a test that stays
        meaningful when the stiffness forces exceed the inertia by orders of magnitude.
        """
        s, h = self.scheme, self.h
        xp, vp = s.predict(x, v, a, h)
        ma_old = s.history(self.M @ a, g)
        load_size = float(np.max(np.abs(load_next)))
        a1 = a.copy()
        previous = None
        fresh = False
        for it in range(1, self.newton.max_iter + 1):
            x1, v1 = s.correct(xp, vp, a1, h)
            force, force_size = self.internal_parts(x1, v1)
            inertia = self.M @ a1
            residual = s.residual(inertia, ma_old, force - load_next)
            size = float(np.max(np.abs(residual)))
            if not np.isfinite(size):
                return None
            target = self.newton.tol * max(force_size, load_size, float(np.max(np.abs(inertia))),
                                           np.finfo(float).tiny)
            if size <= target:
                self.n_iterations += it - 1
                self.max_step_iterations = max(self.max_step_iterations, it - 1)
                return x1, v1, a1, force - load_next
            if self.lu is None or (not fresh and self._slow(size, previous, target)):
                self.factor(x1, v1)
                fresh = True
            else:
                fresh = False
            a1 = a1 - self.lu.solve(residual)
            previous = size
            # a linear balance is solved exactly by one solve with its constant tangent
            if self.linear:
                self.n_iterations += it
                self.max_step_iterations = max(self.max_step_iterations, it)
                x1, v1 = s.correct(xp, vp, a1, h)
                return x1, v1, a1, self.internal(x1, v1) - load_next
        return None

    def _slow(self, size, previous, target) -> bool:
        """Whether to refactor the stale tangent at the current iterate.

        With contraction rate ``q = |R_k| / |R_{k-1}|`` of the residual the iteration needs
        about ``log(target / |R_k|) / log q`` more corrections; refactor when that exceeds
        ``max_stale``, or when the iteration does not contract.
        """
        if previous is None:
            return False
        rate = size / previous if previous > 0 else np.inf
        if rate >= 1.0:
            return True
        return np.log(target / size) / np.log(rate) > self.newton.max_stale


def _solve_columns(lu, rhs, chunk: int = 8) -> np.ndarray:
    """``S^{-1} rhs`` for many columns, in Fortran-ordered blocks of ``chunk`` columns.

    SuperLU's multi-column solve was measured up to ~1000x slower on some block widths
    (e.g. 121 columns of a 60 x 60 tridiagonal factor: 60 ms against 0.2 ms in blocks of 8).
    """
    rhs = np.asarray(rhs)
    out = np.empty_like(rhs)
    for j in range(0, rhs.shape[1], chunk):
        out[:, j : j + chunk] = lu.solve(np.asfortranarray(rhs[:, j : j + chunk]))
    return out


def _check_initial(system, x0, v0):
    x0 = np.asarray(x0, float)
    v0 = np.asarray(v0, float)
    if x0.shape != (system.n,) or v0.shape != (system.n,):
        raise ProblemSpecError(
            f"`x0` {x0.shape} and `v0` {v0.shape} must both have shape ({system.n},) for {system.name}"
        )
    if not (np.all(np.isfinite(x0)) and np.all(np.isfinite(v0))):
        raise ProblemSpecError("`x0` or `v0` contains NaN or inf")
    return x0, v0


def _check_stepping(Omega, steps_per_period, n_steps):
    if not Omega > 0:
        raise ProblemSpecError(f"`Omega` = {Omega} must be > 0 (it fixes the step h = 2 pi / (Omega N))")
    if int(steps_per_period) < 1 or int(n_steps) < 1:
        raise ProblemSpecError(
            f"`steps_per_period` = {steps_per_period} and the number of steps {n_steps} must be >= 1"
        )


def _loads(system, eps, Omega, t0, steps_per_period, n_steps):
    """``eps F`` at every step; the phase is computed from the step index to avoid drift."""
    phase = Omega * t0 + 2 * np.pi * np.arange(n_steps + 1) / steps_per_period
    return system.forcing_at(phase, eps)


def integrate_mechanical(
    system,
    x0,
    v0,
    *,
    Omega: float,
    n_periods: float,
    steps_per_period: int = 500,
    eps: float | None = None,
    scheme: ImplicitScheme | None = None,
    save_every: int = 1,
    t0: float = 0.0,
    newton: NewtonSettings = NewtonSettings(),
) -> Trajectory:
    """Integrate a mechanical system over ``n_periods`` forcing periods with a fixed step.

    Parameters
    ----------
    system : MechanicalSystem
        Sparse or dense ``M, C, K``; polynomial nonlinearity.
    x0, v0 : (n,) arrays
        Initial displacement and velocity; the initial acceleration is made consistent with
        the equation of motion.
    Omega : float
        Forcing frequency (rad per time unit); step ``h = 2 pi / (Omega steps_per_period)``.
    n_periods : float
        Forcing periods to integrate (``round(n_periods * steps_per_period)`` steps).
    steps_per_period : int
        Steps per forcing period.
    eps : float or None
        Forcing amplitude (default ``system.eps``).
    scheme : ImplicitScheme or None
        Default :func:`generalized_alpha` with ``rho_inf = 0.9``.
    save_every : int
        Keep every ``save_every``-th step (``steps_per_period`` gives the stroboscopic map).
    t0 : float
        Initial time.
    newton : NewtonSettings
        Per-step iteration settings.

    Returns
    -------
    Trajectory
        ``state = (x, x')``, ``acceleration``, ``n_dof``; ``success`` is False, with the
        steps done so far, if a step's Newton iteration failed.
    """
    scheme = generalized_alpha(0.9) if scheme is None else scheme
    x, v = _check_initial(system, x0, v0)
    n_steps = int(round(n_periods * steps_per_period))
    _check_stepping(Omega, steps_per_period, n_steps)
    if int(save_every) < 1:
        raise ProblemSpecError(f"`save_every` = {save_every} must be >= 1")
    eps = system.eps if eps is None else float(eps)
    h = 2 * np.pi / (Omega * steps_per_period)
    loads = _loads(system, eps, Omega, t0, steps_per_period, n_steps)
    marcher = _Marcher(system, scheme, h, newton)
    a = marcher.initial_acceleration(x, v, loads[:, 0])
    g = marcher.internal(x, v) - loads[:, 0]
    saved = [0]
    states, accelerations = [np.concatenate([x, v])], [a]
    success, message = True, f"{n_steps} steps of {scheme.name}"
    done = 0
    for k in range(1, n_steps + 1):
        out = marcher.step(x, v, a, g, loads[:, k])
        if out is None:
            success = False
            message = (f"Newton did not converge in step {k} (t = {t0 + k * h:.6g}) within "
                       f"{newton.max_iter} iterations; reduce the step or check the model")
            logger.warning(message)
            break
        x, v, a, g = out
        done = k
        if k % save_every == 0:
            saved.append(k)
            states.append(np.concatenate([x, v]))
            accelerations.append(a)
    return Trajectory(
        t=t0 + h * np.asarray(saved, float),
        state=np.stack(states, axis=1),
        acceleration=np.stack(accelerations, axis=1),
        n_dof=system.n,
        names=tuple(f"x{i}" for i in range(system.n)) + tuple(f"v{i}" for i in range(system.n)),
        success=success,
        message=message,
        stats={
            "n_steps": done,
            "n_factorizations": marcher.n_factorizations,
            "n_newton_iterations": marcher.n_iterations,
            "max_step_iterations": marcher.max_step_iterations,
        },
    )


@frozen(kw_only=True, eq=False)
class DiscreteFlow:
    r"""The discrete flow ``phi: (x_0, x'_0) -> (x_N, x'_N)`` and its derivatives.

    Parameters
    ----------
    final : (2n,) array
        ``(x_N, x'_N)``.
    jacobian : (2n, 2n) array
        ``d(x_N, x'_N) / d(x_0, x'_0)`` (the monodromy matrix when ``N`` steps span a period).
    step_derivative : (2n,) array
        ``d(x_N, x'_N) / dh`` at fixed forcing phases per step.
    h : float
        The step.
    """

    final: np.ndarray
    jacobian: np.ndarray
    step_derivative: np.ndarray
    h: float


def integrate_with_sensitivities(
    system,
    x0,
    v0,
    *,
    Omega: float,
    steps_per_period: int,
    n_steps: int | None = None,
    eps: float | None = None,
    scheme: ImplicitScheme | None = None,
    t0: float = 0.0,
    newton: NewtonSettings = NewtonSettings(),
) -> DiscreteFlow:
    r"""March ``n_steps`` (default one period) and differentiate the discrete map exactly.

    Differentiating the balance of step ``n`` at the converged ``a_{n+1}`` gives

    .. math::

        S\,\delta a_{n+1} = -\bigl[(1-\alpha_f)K_{n+1} + \alpha_f K_n\bigr]\delta x_n
          - \bigl[(1-\alpha_f)(h K_{n+1} + C_{n+1}) + \alpha_f C_n\bigr]\delta v_n \\
          - \bigl[\alpha_m M + (1-\alpha_f)(h^2(\tfrac12-\beta) K_{n+1}
          + h(1-\gamma) C_{n+1})\bigr]\delta a_n
          - (1-\alpha_f)\bigl[K_{n+1} \partial_h x_{n+1} + C_{n+1} \partial_h v_{n+1}\bigr]\delta h,

    with ``K_j = K + f_x``, ``C_j = C + f_v`` at step ``j`` and ``S`` the exact tangent at
    the converged state; ``delta a_0 = -M^{-1}(K_0 delta x_0 + C_0 delta v_0)``.

    Raises
    ------
    ConvergenceError
        If a step's Newton iteration fails.
    """
    scheme = generalized_alpha(0.9) if scheme is None else scheme
    s = scheme
    x, v = _check_initial(system, x0, v0)
    n_steps = int(steps_per_period) if n_steps is None else int(n_steps)
    _check_stepping(Omega, steps_per_period, n_steps)
    eps = system.eps if eps is None else float(eps)
    h = 2 * np.pi / (Omega * steps_per_period)
    loads = _loads(system, eps, Omega, t0, steps_per_period, n_steps)
    marcher = _Marcher(system, scheme, h, newton)
    n = system.n
    a = marcher.initial_acceleration(x, v, loads[:, 0])
    g = marcher.internal(x, v) - loads[:, 0]
    # sensitivity columns: 2n initial-state directions, then the step h
    dx = np.zeros((n, 2 * n + 1))
    dv = np.zeros((n, 2 * n + 1))
    dx[:, :n] = np.eye(n)
    dv[:, n : 2 * n] = np.eye(n)
    k0, c0 = marcher.tangents(x, v)
    da = -_solve_columns(splu(sp.csc_matrix(marcher.M)), k0 @ dx + c0 @ dv)
    for k in range(1, n_steps + 1):
        out = marcher.step(x, v, a, g, loads[:, k])
        if out is None:
            raise ConvergenceError(
                f"Newton did not converge in step {k} of the sensitivity run of {system.name}; "
                "reduce the step (more steps per period) or check the initial guess"
            )
        x1, v1, a1, g = out
        k1, c1 = marcher.tangents(x1, v1)
        exact = splu(sp.csc_matrix(marcher.tangent(x1, v1)))
        dxh = v + 2 * h * (0.5 - s.beta) * a + 2 * h * s.beta * a1
        dvh = (1 - s.gamma) * a + s.gamma * a1
        rhs = ((1 - s.alpha_f) * k1 + s.alpha_f * k0) @ dx
        rhs = rhs + ((1 - s.alpha_f) * (h * k1 + c1) + s.alpha_f * c0) @ dv
        rhs = rhs + (s.alpha_m * marcher.M + (1 - s.alpha_f) * (h * h * (0.5 - s.beta) * k1 + h * (1 - s.gamma) * c1)) @ da
        rhs[:, -1] += (1 - s.alpha_f) * (k1 @ dxh + c1 @ dvh)
        da1 = -_solve_columns(exact, rhs)
        dx_new = dx + h * dv + h * h * ((0.5 - s.beta) * da + s.beta * da1)
        dv_new = dv + h * ((1 - s.gamma) * da + s.gamma * da1)
        dx_new[:, -1] += dxh
        dv_new[:, -1] += dvh
        dx, dv, da = dx_new, dv_new, da1
        x, v, a, k0, c0 = x1, v1, a1, k1, c1
    jac = np.vstack([dx, dv])
    return DiscreteFlow(final=np.concatenate([x, v]), jacobian=jac[:, :-1],
                        step_derivative=jac[:, -1], h=h)
