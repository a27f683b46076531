r"""Fixed-step implicit marching of a :class:`MechanicalSystem` through its own force methods.

Marches ``M x'' + C x' + K x + f(x, x') = eps (a_c cos(Omega t) + a_s sin(Omega t))`` with a
Newmark-family scheme (:class:`contcore_dynamics.implicit_schemes.ImplicitScheme`; the balance
of that module's docstring) at ``N`` steps per forcing period, calling
``system.internal_force`` and ``system.internal_force_jacobian``, so a model with a fast
element-level force (a problem package's own ``internal_force``, e.g. the shell's) is marched
at that speed.

Each step (the equations of :class:`~contcore_dynamics.implicit_schemes.ImplicitScheme`, shared
with :mod:`contcore_dynamics.structural_integration`) solves the balance for ``a_{n+1}`` by
modified Newton with the factorised tangent

.. math:: S = (1-\alpha_m) M + (1-\alpha_f)\bigl(h\gamma (C + f_{,v}) + h^2\beta (K + f_{,x})\bigr),

refactored only when the iteration contracts too slowly. Converged when
``max|R| <= tol * max(|M a|, |C v|, |K x|, |f|, |F|)`` (all at the new state).

A run records its *schedule*: the factorisation used and the number of iterations done at
every step. Replaying a schedule from another initial state gives a map that is a smooth
function of the initial state (same operations, no convergence tests), so finite differences
of replayed runs are accurate derivatives of the period map: this is how
:mod:`contcore_dynamics.krylov_shooting` forms monodromy-vector products.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from attrs import frozen
from scipy.sparse.linalg import splu

from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_dynamics.implicit_schemes import ImplicitScheme


@frozen(kw_only=True, eq=False)
class Schedule:
    """What a run did at every step, for replaying it from another initial state.

    Parameters
    ----------
    factors : tuple
        The tangent factorisations (``splu`` objects) made during the run.
    iterations : tuple of int
        Newton corrections done at each step.
    refactor_at : tuple of (int, int, int)
        ``(step, iteration, factor index)``: a refactorisation before that correction.
    """

    factors: tuple
    iterations: tuple
    refactor_at: tuple


def _csr(a):
    return sp.csr_array(a) if sp.issparse(a) else sp.csr_array(np.asarray(a, float))


class StepMarcher:
    """The working state of a fixed-step march of one system at one ``(Omega, eps)``.

    Parameters
    ----------
    system : MechanicalSystem
        Any model; its ``internal_force`` / ``internal_force_jacobian`` are used.
    Omega : float
        Forcing frequency [rad/s]; step ``h = 2 pi / (Omega steps_per_period)``.
    eps : float
        Forcing amplitude factor.
    steps_per_period : int
        ``N``.
    scheme : ImplicitScheme
        Newmark (``alpha_m = alpha_f = 0``) or generalized-alpha coefficients.
    tol : float
        Relative balance tolerance of a step (see the module docstring).
    max_iter : int
        Newton corrections allowed per step.
    max_stale : float
        Refactor when, at the observed contraction rate, more than this many further
        corrections would be needed.
    """

    def __init__(self, system, Omega: float, eps: float, steps_per_period: int, scheme: ImplicitScheme,
                 tol: float = 1e-10, max_iter: int = 40, max_stale: float = 3.0):
        if not (np.isfinite(Omega) and Omega > 0):
            raise ProblemSpecError(f"`Omega` = {Omega} must be a positive frequency [rad/s]")
        if int(steps_per_period) < 2:
            raise ProblemSpecError(f"`steps_per_period` = {steps_per_period} must be >= 2")
        if not isinstance(scheme, ImplicitScheme):
            raise ProblemSpecError(f"`scheme` is {type(scheme).__name__}; expected an ImplicitScheme "
                                   "(contcore_dynamics.newmark() or generalized_alpha())")
        self.system = system
        self.Omega = float(Omega)
        self.eps = float(eps)
        self.N = int(steps_per_period)
        self.h = 2 * np.pi / (self.Omega * self.N)
        self.s = scheme
        self.tol, self.max_iter, self.max_stale = tol, max_iter, max_stale
        self.M, self.C, self.K = (_csr(m) for m in (system.M, system.C, system.K))
        self.mass_lu = splu(sp.csc_matrix(self.M))
        self.factors = []
        self.n_force_calls = 0

    def load(self, step: int) -> np.ndarray:
        """``eps F`` at step ``step`` (phase from the step index, no drift)."""
        return self.system.forcing_at(2 * np.pi * step / self.N, self.eps)

    def balance_terms(self, x, v):
        """``(C v + K x + f(x, v), size)``, size the largest magnitude of the three terms."""
        self.n_force_calls += 1
        cv, kx, f = self.C @ v, self.K @ x, self.system.internal_force(x, v)
        size = max(np.max(np.abs(cv)), np.max(np.abs(kx)), np.max(np.abs(f)))
        return cv + kx + f, float(size)

    def factor(self, x, v) -> int:
        """Factorise the tangent at ``(x, v)``; returns its index in ``self.factors``."""
        fx, fv = self.system.internal_force_jacobian(x, v)
        tangent = self.s.tangent(self.M, self.C + fv, self.K + fx, self.h)
        self.factors.append(splu(sp.csc_matrix(tangent)))
        return len(self.factors) - 1

    def consistent_acceleration(self, x, v, step: int = 0):
        """``a = M^{-1}(F - C v - K x - f)`` and ``g = C v + K x + f - F`` at ``step``."""
        internal, _ = self.balance_terms(x, v)
        g = internal - self.load(step)
        return -self.mass_lu.solve(g), g

    def step(self, k, x, v, a, g, current, replay=None, guess=None):
        """Step ``k -> k + 1``; returns ``(x, v, a, g, current, iterations, refactors)``.

        ``current`` is the index of the factorisation in use. With ``replay = (iterations,
        refactors)`` the step does exactly those corrections with those factorisations.
        ``guess`` is the first iterate of ``a_{n+1}`` (default ``a_n``).
        """
        s, h = self.s, self.h
        xp, vp = s.predict(x, v, a, h)
        old = s.history(self.M @ a, g)
        load = self.load(k + 1)
        a1 = a.copy() if guess is None else guess
        refactors = []
        previous = None
        it = 0
        planned = None if replay is None else dict(replay[1])
        while True:
            x1, v1 = s.correct(xp, vp, a1, h)
            internal, size = self.balance_terms(x1, v1)
            inertia = self.M @ a1
            residual = s.residual(inertia, old, internal - load)
            norm = float(np.max(np.abs(residual)))
            if not np.isfinite(norm):
                raise ConvergenceError(f"step {k + 1}: the balance residual is not finite; the state "
                                       "left the range where the model is valid (reduce the step)")
            if replay is not None:
                if it == replay[0]:
                    return x1, v1, a1, internal - load, current, it, refactors
                if it in planned:
                    current = planned[it]
            else:
                target = self.tol * max(size, float(np.max(np.abs(inertia))), float(np.max(np.abs(load))),
                                        np.finfo(float).tiny)
                if norm <= target:
                    return x1, v1, a1, internal - load, current, it, refactors
                if it == self.max_iter:
                    raise ConvergenceError(
                        f"step {k + 1} of {self.system.name} at Omega = {self.Omega}: Newton left "
                        f"max|R| = {norm:.3e} > {target:.3e} after {it} corrections; raise `tol` or "
                        "use more steps per period")
                if current is None or self._slow(norm, previous, target):
                    current = self.factor(x1, v1)
                    refactors.append((it, current))
            a1 = a1 - self.factors[current].solve(residual)
            previous = norm
            it += 1

    def _slow(self, norm, previous, target) -> bool:
        if previous is None:
            return False
        rate = norm / previous
        return rate >= 1.0 or np.log(target / norm) / np.log(rate) > self.max_stale


def march(marcher: StepMarcher, z0, n_steps: int, save_every: int = 0, schedule: Schedule | None = None,
          restart_each_period: bool = True):
    """March ``n_steps`` from ``z0 = (x_0, x'_0)`` at forcing phase 0.

    Parameters
    ----------
    marcher : StepMarcher
    z0 : (2n,) array
    n_steps : int
    save_every : int
        Keep the state every ``save_every`` steps (0: only the last).
    schedule : Schedule or None
        Replay this schedule (same factorisations and iteration counts) instead of iterating
        to convergence.
    restart_each_period : bool
        Make the acceleration consistent with the equation of motion at every whole period
        (the period map of a state; a long generalized-alpha run carries ``a_N`` instead).

    Returns
    -------
    final : (2n,) array
    saved : (2n, k) array
        States at steps ``0, save_every, 2 save_every, ...`` (empty if ``save_every = 0``).
    schedule : Schedule
    """
    n = marcher.system.n
    z0 = np.asarray(z0, float)
    if z0.shape != (2 * n,) or not np.all(np.isfinite(z0)):
        raise ProblemSpecError(f"`z0` must be a finite state (x, x') of shape ({2 * n},), got {z0.shape}")
    x, v = z0[:n].copy(), z0[n:].copy()
    a, g = marcher.consistent_acceleration(x, v)
    if schedule is not None:
        marcher.factors = list(schedule.factors)
    current = 0 if schedule is not None and schedule.factors else None
    planned = {} if schedule is None else _refactors_by_step(schedule)
    iterations, refactor_at = [], []
    saved = [z0.copy()] if save_every else []
    previous = None
    for k in range(n_steps):
        if restart_each_period and k and k % marcher.N == 0:
            a, g = marcher.consistent_acceleration(x, v, k)
        replay = None if schedule is None else (schedule.iterations[k], planned.get(k, ()))
        # linear extrapolation of the acceleration: an O(h^2) first iterate, one correction fewer
        guess = None if previous is None else 2 * a - previous
        previous = a
        x, v, a, g, current, it, refactors = marcher.step(k, x, v, a, g, current, replay, guess)
        iterations.append(it)
        refactor_at.extend((k, i, f) for i, f in refactors)
        if save_every and (k + 1) % save_every == 0:
            saved.append(np.concatenate([x, v]))
    out = Schedule(factors=tuple(marcher.factors), iterations=tuple(iterations), refactor_at=tuple(refactor_at))
    saved = np.stack(saved, axis=1) if saved else np.zeros((2 * n, 0))
    return np.concatenate([x, v]), saved, out


def _refactors_by_step(schedule: Schedule) -> dict:
    by_step = {}
    for k, it, f in schedule.refactor_at:
        by_step.setdefault(k, []).append((it, f))
    return by_step
