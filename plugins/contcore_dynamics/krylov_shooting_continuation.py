r"""Forced periodic orbits of a large FE model by Newmark shooting, continued in ``Omega`` by the kernel.

The unknowns are the scaled state ``s = S^{-1} z`` at forcing phase 0, ``z = (x(0), x'(0))``,
``S = diag(L, L Omega_0)`` (``L`` a length, ``Omega_0`` the start frequency: both blocks in
units of ``L``), and ``Omega``. The zero function is the scaled shooting residual

.. math:: r(s, \Omega) = S^{-1}\bigl(\Phi(S s; \Omega) - S s\bigr) = 0,

``Phi`` the discrete period map (:mod:`contcore_dynamics.period_map`, ``N`` Newmark steps per
period ``2 pi / Omega``). The function is *matrix-free* (:mod:`contcore.krylov`): its products
``r' w`` are forward differences of the period map replayed with the base run's schedule
(smooth in ``(s, Omega)``), and its preconditioner is the exact modal inverse of
``Phi_lin' - I`` of the linear model at the current ``Omega``
(:class:`~contcore_dynamics.krylov_shooting.ModalPeriodPreconditioner`).

Stability: the Floquet multipliers are the Ritz values of the monodromy on the span ``V_k`` of
the first ``k`` linear modes (displacement and velocity), ``W_k^T Phi' V_k`` with ``W_k`` the
modal coordinates; ``2k`` products per point. The column ``floquet_leak`` records
``|(I - V_k W_k) Phi' V_k| / |Phi' V_k|``, the part of the image outside the subspace: the
Ritz values are the multipliers to about that size. The remaining multipliers lie near the
linear ones, inside the unit disc for a damped model. :class:`ShootingModel` implements the
periodic-orbit interface (:class:`~contcore_model.periodic_orbit_method.PeriodicOrbitMethod`)
with these multipliers, and its shared Floquet test gives the PD, SN and NS events.
"""

from __future__ import annotations

import numpy as np
from attrs import frozen

from contcore.errors import ProblemSpecError
from contcore.problem import ProblemBuilder, TestResult
from contcore_dynamics.implicit_schemes import ImplicitScheme, newmark
from contcore_dynamics.krylov_shooting import LinearModes, ModalPeriodPreconditioner
from contcore_dynamics.period_map import StepMarcher, march
from contcore_model.cycle_stability import CycleStability
from contcore_model.periodic_orbit_method import PeriodicOrbitMethod


@frozen(kw_only=True, eq=False)
class ShootingModel(PeriodicOrbitMethod):
    """What the shooting problem's functions share (the cache of the last march is mutable),
    and matrix-free shooting's side of the periodic-orbit interface.

    Parameters
    ----------
    system : MechanicalSystem
    eps : float
        Forcing amplitude factor, fixed for the run.
    steps_per_period : int
    scheme : ImplicitScheme
    modes : LinearModes
    scale : (2n,) array
        ``diag(S)``.
    n_floquet_modes : int
        ``k`` of the Floquet Ritz subspace.
    fd_step : float
        Relative size of the finite-difference perturbations.
    step_tol : float
        Per-step balance tolerance of the converged marches.
    cache : dict
        The last converged march ``{key: (final, schedule)}`` (one entry).
    """

    system: object
    eps: float
    steps_per_period: int
    scheme: ImplicitScheme
    modes: LinearModes
    scale: np.ndarray
    n_floquet_modes: int
    fd_step: float
    step_tol: float
    cache: dict
    method = "krylov-shooting"

    def multipliers(self, v) -> np.ndarray:
        """The Ritz multipliers on the first ``n_floquet_modes`` modes (:func:`ritz_multipliers`)."""
        return ritz_multipliers(v, self)[0]

    def stability(self, v) -> CycleStability:
        """The Ritz multipliers, with the column ``floquet_leak``."""
        mu, leak = ritz_multipliers(v, self)
        return CycleStability.of(mu, self.unstable_tol, columns={"floquet_leak": leak})

    def period(self, v) -> float:
        """``2 pi / Omega``."""
        return 2 * np.pi / float(v[-1])

    def initial_state(self, v) -> np.ndarray:
        """``(x(0), x'(0)) = S s`` [m, m/s]."""
        return self.scale * v[:-1]

    def marcher(self, Omega: float) -> StepMarcher:
        """A step marcher at ``Omega``."""
        return StepMarcher(self.system, Omega, self.eps, self.steps_per_period, self.scheme, tol=self.step_tol)

    def base(self, v):
        """``(final, schedule)`` of the converged march from ``v = (s, Omega)`` (cached)."""
        key = v.tobytes()
        if key not in self.cache:
            marcher = self.marcher(float(v[-1]))
            final, _, schedule = march(marcher, self.scale * v[:-1], self.steps_per_period)
            self.cache.clear()
            self.cache[key] = (final, schedule)
        return self.cache[key]

    def replayed(self, v, schedule) -> np.ndarray:
        """The period map from ``v`` replaying ``schedule`` (same factors and iteration counts)."""
        final, _, _ = march(self.marcher(float(v[-1])), self.scale * v[:-1], self.steps_per_period,
                            schedule=schedule)
        return final

    def _difference_step(self, v, w):
        """Step perturbing the state and ``Omega`` each by at most ``fd_step`` relative."""
        steps = []
        size_s, size_w = np.linalg.norm(w[:-1]), abs(w[-1])
        if size_s > 0:
            steps.append(max(np.linalg.norm(v[:-1]), 1.0) / size_s)
        if size_w > 0:
            steps.append(abs(v[-1]) / size_w)
        return self.fd_step * min(steps) if steps else None

    def product(self, v, w) -> np.ndarray:
        """``(d/dv) S^{-1} Phi(S s; Omega) w`` by a forward difference of the replayed map."""
        delta = self._difference_step(v, w)
        if delta is None:
            return np.zeros(v.size - 1)
        final, schedule = self.base(v)
        return (self.replayed(v + delta * w, schedule) - final) / (delta * self.scale)


def _residual(v, model: ShootingModel):
    final, _ = model.base(v)
    return final / model.scale - v[:-1]


def _jvp(v, w, model: ShootingModel):
    return model.product(v, w) - w[:-1]


def _preconditioner(v, model: ShootingModel):
    inverse = ModalPeriodPreconditioner.build(model.system, float(v[-1]), model.steps_per_period,
                                              model.scheme, modes=model.modes)
    D = model.scale
    return np.arange(D.size), lambda r: inverse.solve(D * r) / D


def ritz_multipliers(v, model: ShootingModel):
    """Floquet multipliers on the first ``k`` modes and the leak (module docstring)."""
    n, k = model.system.n, model.n_floquet_modes
    phi, left = model.modes.modes[:, :k], model.modes.mass_modes[:k]
    D = model.scale
    basis = np.zeros((2 * n, 2 * k))
    basis[:n, :k], basis[n:, k:] = phi, phi
    image = np.column_stack([model.product(v, np.append(col / D, 0.0)) * D for col in basis.T])
    coordinates = np.vstack([left @ image[:n], left @ image[n:]])
    outside = image - basis @ coordinates
    leak = float(np.linalg.norm(outside) / max(np.linalg.norm(image), np.finfo(float).tiny))
    return np.linalg.eigvals(coordinates), leak


def _amplitudes(v, model: ShootingModel):
    """``max_t |output|`` over the steps of the period (a column per output)."""
    marcher = model.marcher(float(v[-1]))
    _, saved, _ = march(marcher, model.scale * v[:-1], model.steps_per_period, save_every=1)
    n = model.system.n
    columns = {f"amp.{name}": float(np.max(np.abs(model.system.output_weights(name) @ saved[:n])))
               for name in model.system.outputs}
    return TestResult(values=np.zeros(0), columns=columns)


def krylov_shooting_problem(system, z0, Omega: float, eps: float | None = None, *, steps_per_period: int = 200,
                           scheme: ImplicitScheme | None = None, length: float | None = None,
                           n_floquet_modes: int = 4, fd_step: float = 1e-7, step_tol: float = 1e-11,
                           modes: LinearModes | None = None, name: str = "shooting"):
    """Continuation problem of forced periodic orbits of ``system`` by matrix-free Newmark shooting.

    Parameters
    ----------
    system : MechanicalSystem
        Any model with sparse ``M, C, K`` (its own force methods are used).
    z0 : (2n,) array
        Guess of ``(x(0), x'(0))`` [m, m/s] at forcing phase 0, e.g. a converged
        :func:`~contcore_dynamics.krylov_shooting.shoot_krylov` orbit.
    Omega : float
        Start frequency [rad/s]; the continuation parameter ``"Omega"``.
    eps : float or None
        Forcing amplitude factor (default ``system.eps``), fixed.
    steps_per_period : int
        ``N`` (the paper's reference: 200).
    scheme : ImplicitScheme or None
        Default Newmark's average acceleration.
    length : float or None
        ``L`` [m] of the scaling (default the largest displacement of ``z0``, or 1 mm).
    n_floquet_modes : int
        ``k`` of the Floquet Ritz subspace (``2k`` products per point).
    fd_step, step_tol : float
        Finite-difference size and per-step balance tolerance.
    modes : LinearModes or None
        Precomputed modes (default: computed here, a dense eigenproblem).

    The unknowns are ``shooting.s`` (the scaled state) and ``shooting.Omega``; output
    amplitudes ``amp.<output>`` are recorded at every point. Run with ``detect_bp=False``.
    """
    z0 = np.asarray(z0, float).reshape(-1)
    n = system.n
    if z0.shape != (2 * n,) or not np.all(np.isfinite(z0)):
        raise ProblemSpecError(f"`z0` must be a finite state (x, x') of shape ({2 * n},), got {z0.shape}")
    if not 1 <= int(n_floquet_modes) <= n:
        raise ProblemSpecError(f"`n_floquet_modes` = {n_floquet_modes} must lie in [1, {n}]")
    L = float(length) if length else (float(np.max(np.abs(z0[:n]))) or 1e-3)
    scale = np.concatenate([np.full(n, L), np.full(n, L * float(Omega))])
    model = ShootingModel(system=system, eps=system.eps if eps is None else float(eps),
                          steps_per_period=int(steps_per_period), scheme=scheme or newmark(),
                          modes=modes or LinearModes.of(system), scale=scale,
                          n_floquet_modes=int(n_floquet_modes), fd_step=fd_step, step_tol=step_tol, cache={})
    b = ProblemBuilder(name=name)
    i_s = b.add_unknowns("shooting.s", z0 / scale)
    i_w = b.add_unknowns("shooting.Omega", [Omega])
    iv = np.concatenate([i_s, i_w])
    b.add_zero("shooting.residual", _residual, iv, dim=2 * n, data=model, jvp=_jvp,
               preconditioner=_preconditioner)
    b.add_parameters(("Omega",), i_w)
    model.add_floquet_test(b, "shooting.floquet", iv, data=model)
    b.add_test("shooting.amplitudes", _amplitudes, iv, events=(), data=model)
    b.set_metadata("shooting.scale", scale)
    return b.build()


def initial_state(branch, index: int, problem) -> np.ndarray:
    """``(x(0), x'(0))`` [m, m/s] of point ``index`` of a branch of this problem."""
    s = problem.slices["shooting.s"]
    return branch.solutions[index][s] * problem.metadata["shooting.scale"]
