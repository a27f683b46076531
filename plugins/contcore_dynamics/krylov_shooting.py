r"""Matrix-free Newton-Krylov shooting for forced periodic orbits of large finite-element models.

The orbit's state ``z = (x(0), x'(0))`` at forcing phase 0 solves

.. math:: r(z) = \Phi(z) - z = 0,

``Phi`` the period map of :mod:`contcore_dynamics.period_map` (``N`` Newmark steps per period
``T = 2 pi / Omega``, acceleration consistent at ``t = 0``). Newton's step solves
``(Phi'(z) - I) dz = -r`` by GMRES; the dense ``2n x 2n`` monodromy is never formed:

* monodromy-vector products are one-sided finite differences of the period map replayed with
  the base run's schedule (same factorisations and iteration counts), which makes the
  replayed map smooth in ``z``: ``Phi'(z) p ~ (Phi_s(z + delta p) - Phi_s(z)) / delta``;
* GMRES is right-preconditioned by the exact inverse of ``Phi_lin' - I`` for the linear part
  of the model, computed mode by mode (:class:`ModalPeriodPreconditioner`): the many lightly
  damped non-resonant modes whose multipliers circle the unit disc are then solved in one
  iteration, and GMRES works only on the nonlinear coupling, mostly in the resonant modes;
* all norms are taken in the scaled state ``(x, x' / Omega)`` (both in metres).

Convergence: ``max|r| <= tol * max(|z|, |Phi(z)|)`` in the scaled state, with ``r`` from a
fully converged (not replayed) period march.
"""

from __future__ import annotations

import logging

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from attrs import field, frozen

from contcore.arrays import readonly_float
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore.krylov import gmres
from contcore_dynamics.implicit_schemes import ImplicitScheme, newmark
from contcore_dynamics.period_map import StepMarcher, march
from contcore_dynamics.periodic_maximum import refined_periodic_max

logger = logging.getLogger(__name__)


def _dense(a) -> np.ndarray:
    return a.toarray() if sp.issparse(a) else np.asarray(a, float)


def _one_step_matrices(k, c, h, s: ImplicitScheme) -> np.ndarray:
    """``(m, 3, 3)`` maps ``(q, q', q'')_n -> (q, q', q'')_{n+1}`` of unforced modes ``q'' + c q' + k q = 0``."""
    denom = (1 - s.alpha_m) + (1 - s.alpha_f) * (h * s.gamma * c + h * h * s.beta * k)
    # x_p, v_p as rows acting on (q, q', q'')
    xp = np.stack([np.ones_like(k), np.full_like(k, h), np.full_like(k, h * h * (0.5 - s.beta))], axis=1)
    vp = np.stack([np.zeros_like(k), np.ones_like(k), np.full_like(k, h * (1 - s.gamma))], axis=1)
    previous = np.stack([s.alpha_f * k, s.alpha_f * c, np.full_like(k, s.alpha_m)], axis=1)
    a1 = -((1 - s.alpha_f) * (c[:, None] * vp + k[:, None] * xp) + previous) / denom[:, None]
    x1 = xp + h * h * s.beta * a1
    v1 = vp + h * s.gamma * a1
    return np.stack([x1, v1, a1], axis=1)


@frozen(kw_only=True, eq=False)
class LinearModes:
    r"""Mass-normalised modes of ``(K, M)`` and their modal damping, computed once per model.

    Parameters
    ----------
    modes : (n, n) array
        ``Phi`` (columns), ``K phi_j = omega_j^2 M phi_j``, ``Phi^T M Phi = I``.
    mass_modes : (n, n) array
        ``(M Phi)^T = Phi^{-1}``: modal coordinates of a displacement or velocity.
    stiffness : (n,) array
        ``omega_j^2`` [rad^2/s^2].
    damping : (n,) array
        ``c_j = phi_j^T C phi_j`` [1/s] (exact for Rayleigh damping).
    """

    modes: np.ndarray = field(converter=readonly_float)
    mass_modes: np.ndarray = field(converter=readonly_float)
    stiffness: np.ndarray = field(converter=readonly_float)
    damping: np.ndarray = field(converter=readonly_float)

    @classmethod
    def of(cls, system) -> "LinearModes":
        """Dense generalised eigenproblem of ``(K, M)`` (``n^3``; 1320 DOF: a few seconds)."""
        M = _dense(system.M)
        omega2, phi = sla.eigh(_dense(system.K), M)
        c = np.einsum("ij,ij->j", phi, _dense(system.C) @ phi)
        return cls(modes=phi, mass_modes=(M @ phi).T, stiffness=omega2, damping=c)


@frozen(kw_only=True, eq=False)
class ModalPeriodPreconditioner:
    r"""``(Phi_lin' - I)^{-1}`` of the linear, modally damped part of a model, mode by mode.

    With mass-normalised modes ``K phi_j = omega_j^2 M phi_j`` and modal damping
    ``c_j = phi_j^T C phi_j`` (exact for Rayleigh damping; off-diagonal modal damping is
    ignored, which only weakens the preconditioner), each mode's discrete period map is the
    ``N``-th power of its one-step scheme matrix on ``(q, q', q'')`` started with the
    consistent ``q'' = -c q' - k q``; its ``2 x 2`` block on ``(q, q')`` minus ``I`` is inverted.

    Parameters
    ----------
    modes : (n, n) array
        Mass-normalised mode shapes ``Phi`` (columns).
    mass_modes : (n, n) array
        ``(M Phi)^T = Phi^{-1}``: modal coordinates of a displacement or velocity.
    inverse_blocks : (n, 2, 2) array
        ``(B_j - I)^{-1}`` per mode, ``B_j`` the mode's period map on ``(q, q')``.
    """

    modes: np.ndarray = field(converter=readonly_float)
    mass_modes: np.ndarray = field(converter=readonly_float)
    inverse_blocks: np.ndarray = field(converter=readonly_float)

    @classmethod
    def build(cls, system, Omega: float, steps_per_period: int, scheme: ImplicitScheme,
              modes: LinearModes | None = None):
        """At ``Omega``; pass ``modes`` (:meth:`LinearModes.of`) to skip the eigenproblem."""
        modes = LinearModes.of(system) if modes is None else modes
        return cls(modes=modes.modes, mass_modes=modes.mass_modes,
                   inverse_blocks=np.linalg.inv(modal_period_maps(modes, Omega, steps_per_period, scheme)
                                                - np.eye(2)))

    def solve(self, r: np.ndarray) -> np.ndarray:
        """``(Phi_lin' - I)^{-1} r`` for ``r = (r_x, r_v)`` of length ``2 n``."""
        n = self.modes.shape[0]
        q = np.stack([self.mass_modes @ r[:n], self.mass_modes @ r[n:]], axis=1)
        s = np.einsum("jab,jb->ja", self.inverse_blocks, q)
        return np.concatenate([self.modes @ s[:, 0], self.modes @ s[:, 1]])


def modal_period_maps(modes: LinearModes, Omega: float, steps_per_period: int,
                      scheme: ImplicitScheme) -> np.ndarray:
    """``(n, 2, 2)``: each unforced mode's discrete period map ``B_j`` on ``(q, q')``."""
    omega2, c = modes.stiffness, modes.damping
    h = 2 * np.pi / (Omega * steps_per_period)
    step = _one_step_matrices(omega2, c, h, scheme)
    period = np.linalg.matrix_power(step, int(steps_per_period))
    start = np.zeros((omega2.size, 3, 2))
    start[:, 0, 0] = start[:, 1, 1] = 1.0
    start[:, 2, 0], start[:, 2, 1] = -omega2, -c
    return (period @ start)[:, :2, :]


@frozen(kw_only=True, eq=False)
class KrylovOrbit:
    """A forced periodic orbit of the full model found by Newton-Krylov shooting.

    Parameters
    ----------
    initial_state : (2n,) array
        ``(x(0), x'(0))`` at forcing phase 0.
    Omega, eps : float
    steps_per_period : int
    outputs : dict
        ``{name: (N + 1,) array}``: each output over one period at the steps.
    residual_history : tuple of float
        Scaled relative residual ``max|r| / max(|z|, |Phi(z)|)`` at every Newton iterate.
    krylov_iterations : tuple of int
        GMRES iterations (monodromy-vector products) of every Newton step.
    n_period_marches : int
        Period integrations done in all (residuals, products and the final one).
    """

    initial_state: np.ndarray = field(converter=readonly_float)
    Omega: float
    eps: float
    steps_per_period: int
    outputs: dict
    residual_history: tuple
    krylov_iterations: tuple
    n_period_marches: int

    def amplitude(self, output: str) -> float:
        """``max_t |output(t)|`` over the period, parabola-refined at the largest sample."""
        if output not in self.outputs:
            raise ProblemSpecError(f"unknown output {output!r}; this orbit has {sorted(self.outputs)}")
        return refined_periodic_max(self.outputs[output][:-1])


class _Newton:
    """Residuals and preconditioned monodromy products at one ``(Omega, eps)``."""

    def __init__(self, system, Omega, eps, steps_per_period, scheme, step_tol, fd_step):
        self.marcher = StepMarcher(system, Omega, eps, steps_per_period, scheme, tol=step_tol)
        self.preconditioner = ModalPeriodPreconditioner.build(system, Omega, steps_per_period, scheme)
        n = system.n
        self.scale = np.concatenate([np.ones(n), np.full(n, 1.0 / Omega)])
        self.fd_step = fd_step
        self.n_marches = 0

    def residual(self, z):
        """``(r, final, schedule)`` by a converged march."""
        self.marcher.factors = []
        final, _, schedule = march(self.marcher, z, self.marcher.N)
        self.n_marches += 1
        return final - z, final, schedule

    def product(self, z, final, schedule, p):
        """``(Phi'(z) - I) p`` by a finite difference of the replayed map."""
        size = np.linalg.norm(self.scale * p)
        if size == 0.0:
            return np.zeros_like(p)
        reference = max(np.linalg.norm(self.scale * z), np.linalg.norm(self.scale * final), np.finfo(float).tiny)
        delta = self.fd_step * reference / size
        shifted, _, _ = march(self.marcher, z + delta * p, self.marcher.N, schedule=schedule)
        self.n_marches += 1
        return (shifted - final) / delta - p


def _check_guess(system, z0, Omega, steps_per_period):
    z0 = np.asarray(z0, float)
    if z0.shape != (2 * system.n,) or not np.all(np.isfinite(z0)):
        raise ProblemSpecError(
            f"`z0` must be a finite state (x, x') of shape ({2 * system.n},), got shape {z0.shape}; "
            "e.g. rom.periodic_orbit(...).initial_state"
        )
    if not (np.isfinite(Omega) and Omega > 0):
        raise ProblemSpecError(f"`Omega` = {Omega} must be a positive frequency [rad/s]")
    if int(steps_per_period) < 2:
        raise ProblemSpecError(f"`steps_per_period` = {steps_per_period} must be >= 2")
    return z0


def shoot_krylov(system, z0, Omega: float, eps: float | None = None, *, steps_per_period: int = 500,
                 scheme: ImplicitScheme | None = None, tol: float = 1e-8, max_newton: int = 10,
                 krylov_rtol: float = 1e-3, max_krylov: int = 40, step_tol: float = 1e-11,
                 fd_step: float = 1e-7) -> KrylovOrbit:
    """Periodic orbit of ``system`` at ``(Omega, eps)`` from the guess ``z0`` (see the module docstring).

    Parameters
    ----------
    system : MechanicalSystem
        Any model (its own force methods are used; sparse matrices recommended).
    z0 : (2n,) array
        Guess of ``(x(0), x'(0))``, e.g. ``rom.periodic_orbit(x, Omega).initial_state``.
    Omega : float
        Forcing frequency [rad/s].
    eps : float or None
        Forcing amplitude factor (default ``system.eps``).
    steps_per_period : int
        ``N`` (the paper's reference: Newmark, 200).
    scheme : ImplicitScheme or None
        Default Newmark's average-acceleration rule.
    tol : float
        Converged when ``max|r| <= tol * max(|z|, |Phi(z)|)`` (scaled state ``(x, x'/Omega)``).
    max_newton : int
        Newton steps allowed.
    krylov_rtol : float
        GMRES stops when the linearised residual has dropped by this factor (inexact Newton).
    max_krylov : int
        GMRES iterations allowed per Newton step (no restart).
    step_tol : float
        Per-step balance tolerance of the converged marches.
    fd_step : float
        Relative size of the finite-difference perturbation of the monodromy products.

    Raises
    ------
    ConvergenceError
        With the residual history, if the residual is not below ``tol`` after ``max_newton`` steps.
    """
    z = _check_guess(system, z0, Omega, steps_per_period).copy()
    eps = system.eps if eps is None else float(eps)
    scheme = newmark() if scheme is None else scheme
    newton = _Newton(system, Omega, eps, int(steps_per_period), scheme, step_tol, fd_step)
    D = newton.scale
    history, krylov = [], []
    for _ in range(max_newton + 1):
        r, final, schedule = newton.residual(z)
        size = max(np.max(np.abs(D * z)), np.max(np.abs(D * final)), np.finfo(float).tiny)
        history.append(float(np.max(np.abs(D * r)) / size))
        logger.info("shooting at Omega = %.6g: residual %.3e", Omega, history[-1])
        if history[-1] <= tol:
            return _orbit(system, newton, z, eps, history, krylov)
        if len(krylov) == max_newton:
            break
        def matvec(y, z=z, final=final, schedule=schedule):
            p = newton.preconditioner.solve(y / D)
            return D * newton.product(z, final, schedule, p)

        y, iterations, _ = gmres(matvec, -D * r, krylov_rtol, max_krylov)
        krylov.append(iterations)
        z = z + newton.preconditioner.solve(y / D)
    raise ConvergenceError(
        f"Newton-Krylov shooting of {system.name} at Omega = {Omega}, eps = {eps} did not converge in "
        f"{max_newton} steps (relative residuals {['%.2e' % h for h in history]}); start closer "
        "(an SSM prediction of higher order, or a converged neighbour) or allow more Krylov iterations",
        tuple(history),
    )


def _orbit(system, newton, z, eps, history, krylov) -> KrylovOrbit:
    newton.marcher.factors = []
    _, saved, _ = march(newton.marcher, z, newton.marcher.N, save_every=1)
    n = system.n
    outputs = {name: readonly_float(system.output_weights(name) @ saved[:n]) for name in system.outputs}
    return KrylovOrbit(initial_state=z, Omega=newton.marcher.Omega, eps=eps,
                       steps_per_period=newton.marcher.N, outputs=outputs, residual_history=tuple(history),
                       krylov_iterations=tuple(krylov), n_period_marches=newton.n_marches + 1)
