r"""Forced periodic orbits of a large FE model by Newmark shooting, continued in ``Omega`` by the kernel.

The unknowns are the scaled state ``s = S^{-1} z`` at forcing phase 0, ``z = (x(0), x'(0))``,
``S = diag(L, L Omega_0)`` (``L`` a length, ``Omega_0`` the start frequency: both blocks in
units of ``L``), and ``Omega``. The zero function is the scaled shooting residual

.. math:: r(s, \Omega) = S^{-1}\bigl(\Phi(S s; \Omega) - S s\bigr) = 0,

``Phi`` the discrete period map (:mod:`contcore_dynamics.period_map`, ``N`` Newmark steps per
period ``2 pi / Omega``). The function is *matrix-free* (:mod:`contcore.krylov`): every
residual is a march with the exact linearisation of its step map
(:func:`~contcore_dynamics.period_tangent.tangent_march`: each step's effective matrix
factorised once, at the step's converged state), and its products ``r' w`` are exact
(:meth:`~contcore_dynamics.period_tangent.PeriodTangent.apply`, the ``Omega`` column
included: one triangular solve per step, no finite-difference step). The preconditioner is
the exact modal inverse of ``Phi_lin' - I`` of the linear model at the current ``Omega``
(:class:`~contcore_dynamics.krylov_shooting.ModalPeriodPreconditioner`). (Measured on the
72-DOF panel at 20 steps, same load: 0.043 s per exact product against 0.137 s per replayed
march of the finite differences used before; a march costs ``N`` factorisations more, and the
last march of an accepted point serves its stability as well.)

Stability: at every point the ``k`` dominant Floquet multipliers of the exact monodromy of the
orbit are computed in the energy coordinates of the linear model, with a residual bound per
multiplier, by a block Krylov-Schur method on blocks of 16 products
(:func:`~contcore_dynamics.floquet_arnoldi.block_dominant_multipliers`, the default; each pair
converged to ``tol`` or until its residual is a tenth of its distance from the unit circle) or
by ARPACK (:func:`~contcore_dynamics.floquet_arnoldi.dominant_multipliers`), starting from the
previous point's dominant eigenvectors. The columns
``floquet_bounds`` (the bounds), ``floquet_margin`` (``min_i ||mu_i| - 1| - bound_i``:
positive where every bound separates its multiplier from the unit circle) and
``floquet_products`` are recorded; ``n_unstable`` counts the multipliers outside the circle
by more than their bound. The test values (PD, SN, NS) are the crossing tests of this
partial spectrum (:func:`~contcore_model.cycle_stability.crossing_tests`: the products of
the shared tests with signs that a multiplier entering or leaving the computed set does not
change), NaN at a point where the eigen-solver did
not converge or a bound does not separate its multiplier from the circle, so the kernel
reports a stability change only between points whose bounds separate it; a located event is
kept only where the eigen-solver converged with every bound below ``bound_tol`` or separating
its multiplier from the circle.
:class:`ShootingModel` implements the periodic-orbit interface
(:class:`~contcore_model.periodic_orbit_method.PeriodicOrbitMethod`) with these multipliers,
and its shared Floquet test gives the PD, SN and NS events. The output amplitudes come from
the same march.
"""

from __future__ import annotations

import attrs
import numpy as np
from attrs import frozen

from contcore.arrays import readonly
from contcore.errors import ProblemSpecError
from contcore.problem import ProblemBuilder, TestResult
from contcore.rebuild import RebuildSpec, resolve
from contcore_dynamics.implicit_schemes import ImplicitScheme, newmark
from contcore_dynamics.floquet_arnoldi import EnergyCoordinates, block_dominant_multipliers, dominant_multipliers
from contcore_dynamics.krylov_shooting import LinearModes, ModalPeriodPreconditioner
from contcore_dynamics.period_map import StepMarcher
from contcore_dynamics.period_tangent import PeriodTangent, tangent_march
from contcore_model.cycle_stability import CycleStability, crossing_tests, on_circle
from contcore_model.periodic_orbit_method import PeriodicOrbitMethod


@frozen(kw_only=True)
class FloquetSettings:
    """How :func:`~contcore_dynamics.floquet_arnoldi.dominant_multipliers` runs at every point.

    Parameters
    ----------
    k : int
        Dominant multipliers computed (complex pairs count twice; at most ``2n``; one more
        where the ``k``-th is complex and its conjugate would be cut off).
    ncv : int
        Basis size: the block method's ``max_dim``, or ARPACK's Arnoldi basis (from ``2n`` on,
        the dense exact monodromy is diagonalised; 60 is enough for ARPACK on the shell).
    tol : float
        Relative accuracy of the Ritz values (ARPACK's ``tol``; the block method's relative
        residual).
    maxiter : int
        ARPACK's implicit restarts allowed (the block method: ``maxiter * block`` product
        columns, i.e. ``maxiter`` blocks: 1600 columns by default, against 68-184 a point on the
        shell's window; with ``maxiter * ncv``, 19200 columns, one trial point at the shell's
        second fold spent over 8 min of CPU in a spectrum that did not converge, issue 19).
    bound_tol : float
        A located event is kept only where every bound is below this.
    method : {"block", "arpack"}
        :func:`~contcore_dynamics.floquet_arnoldi.block_dominant_multipliers` (products on
        blocks of ``block`` columns: measured 3x cheaper per column on the shell) or
        :func:`~contcore_dynamics.floquet_arnoldi.dominant_multipliers` (ARPACK, one column
        per product).
    block : int
        Columns per product of the block method.
    separation : float
        The block method also accepts a multiplier whose residual is below this fraction of
        its distance from the unit circle (``separation`` of
        :func:`~contcore_dynamics.floquet_arnoldi.block_dominant_multipliers`).
    """

    k: int = 12
    ncv: int = 192
    tol: float = 1e-8
    maxiter: int = 100
    bound_tol: float = 1e-6
    method: str = attrs.field(default="block", validator=attrs.validators.in_(("block", "arpack")))
    block: int = 16
    separation: float = 0.1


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
    floquet : FloquetSettings
        How the dominant multipliers are computed.
    step_tol : float
        Per-step balance tolerance of the converged marches.
    cache : dict
        The last march and its exact linearisation (``key``, ``tangent``).
    spectra : dict
        The last point's states and spectrum (``key``, ``states``, ``spectrum``).
    """

    system: object
    eps: float
    steps_per_period: int
    scheme: ImplicitScheme
    modes: LinearModes
    scale: np.ndarray
    floquet: FloquetSettings
    step_tol: float
    cache: dict
    spectra: dict
    method = "krylov-shooting"

    def multipliers(self, v) -> np.ndarray:
        """The dominant multipliers of the exact monodromy (:meth:`spectrum`)."""
        return self.spectrum(v)[1].multipliers

    def spectrum(self, v) -> tuple:
        """``(states, FloquetSpectrum)`` of the orbit ``v`` (cached for one point): the states
        ``(x_j, x'_j)`` at every step and the dominant multipliers."""
        key = v.tobytes()
        if self.spectra.get("key") != key:
            tangent = self.linearisation(v)
            f = self.floquet
            # the eigen-solver starts from the last orbit's dominant eigenvectors: measured 40-50 %
            # fewer products than a random start one continuation step further (shell panel)
            last = self.spectra.get("spectrum")
            coordinates = EnergyCoordinates.of(self.modes)
            if f.method == "block":
                spectrum = block_dominant_multipliers(tangent.apply, coordinates, f.k, block=f.block, max_dim=f.ncv,
                                                      tol=f.tol, separation=f.separation,
                                                      max_products=f.maxiter * f.block,
                                                      start=None if last is None else last.start_block())
            else:
                spectrum = dominant_multipliers(tangent.apply, coordinates, f.k, ncv=f.ncv, tol=f.tol,
                                                maxiter=f.maxiter, v0=None if last is None else last.start_vector())
            self.spectra.update(key=key, states=tangent.states, spectrum=spectrum)
        return self.spectra["states"], self.spectra["spectrum"]

    def stability(self, v) -> CycleStability:
        """The dominant multipliers with their bounds (module docstring)."""
        spectrum = self.spectrum(v)[1]
        margin = float(np.min(spectrum.margins)) if spectrum.multipliers.size else np.nan
        return CycleStability(multipliers=spectrum.multipliers, n_unstable=spectrum.n_unstable,
                              reliable=spectrum.separated, tests=crossing_tests(spectrum.multipliers),
                              columns={"floquet_bounds": spectrum.bounds, "floquet_margin": margin,
                                       "floquet_products": spectrum.n_products})

    def classify(self, v, event: str) -> str | None:
        """A located event is kept where the eigen-solver converged, every multiplier's bound
        is below ``bound_tol`` or separates it from the unit circle (the block method's
        ``separation`` leaves the multipliers far from the circle less accurate), and a
        multiplier of the event's kind is on the circle
        (:func:`~contcore_model.cycle_stability.on_circle`: a crossing, not a neutral saddle or
        a sign change across the cut of the computed multipliers)."""
        spectrum = self.spectrum(v)[1]
        if not spectrum.converged or not np.all((spectrum.bounds <= self.floquet.bound_tol) | (spectrum.margins > 0)):
            return None
        return event if on_circle(spectrum.multipliers, event) else None

    def period(self, v) -> float:
        """``2 pi / Omega``."""
        return 2 * np.pi / float(v[-1])

    def initial_state(self, v) -> np.ndarray:
        """``(x(0), x'(0)) = S s`` [m, m/s]."""
        return self.scale * v[:-1]

    def marcher(self, Omega: float) -> StepMarcher:
        """A step marcher at ``Omega``."""
        return StepMarcher(self.system, Omega, self.eps, self.steps_per_period, self.scheme, tol=self.step_tol)

    def linearisation(self, v) -> PeriodTangent:
        """The period march from ``v = (s, Omega)`` with its exact linearisation (cached for one ``v``)."""
        key = v.tobytes()
        if self.cache.get("key") != key:
            # drop the old factorisations before making new ones (about 0.7 GB for the shell)
            self.cache.clear()
            self.cache.update(key=key, tangent=tangent_march(self.marcher(float(v[-1])), self.scale * v[:-1]))
        return self.cache["tangent"]

    def product(self, v, w) -> np.ndarray:
        """``(d/dv) S^{-1} Phi(S s; Omega) w``: the exact product, the ``Omega`` column included."""
        return self.linearisation(v).apply(self.scale * w[:-1], w[-1]) / self.scale


def _residual(v, model: ShootingModel):
    return model.linearisation(v).final / model.scale - v[:-1]


def _jvp(v, w, model: ShootingModel):
    return model.product(v, w) - w[:-1]


def _preconditioner(v, model: ShootingModel):
    inverse = ModalPeriodPreconditioner.build(model.system, float(v[-1]), model.steps_per_period,
                                              model.scheme, modes=model.modes)
    D = model.scale
    return np.arange(D.size), lambda r: inverse.solve(D * r) / D


def _amplitudes(v, model: ShootingModel):
    """``max_t |output|`` over the steps of the period (a column per output), from the stability march."""
    states = model.spectrum(v)[0]
    n = model.system.n
    columns = {f"amp.{name}": float(np.max(np.abs(model.system.output_weights(name) @ states[:n])))
               for name in model.system.outputs}
    return TestResult(values=np.zeros(0), columns=columns)


def krylov_shooting_problem(system, z0, Omega: float, eps: float | None = None, *, steps_per_period: int = 200,
                           scheme: ImplicitScheme | None = None, length: float | None = None,
                           floquet: FloquetSettings | None = None, step_tol: float = 1e-11,
                           modes: LinearModes | None = None, name: str = "shooting",
                           source: RebuildSpec | None = None):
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
    floquet : FloquetSettings or None
        How the dominant multipliers and their bounds are computed at every point (default
        :class:`FloquetSettings`: 12 multipliers, a 60-vector Arnoldi basis).
    step_tol : float
        Per-step balance tolerance of the marches.
    modes : LinearModes or None
        Precomputed modes (default: computed here, a dense eigenproblem).
    source : RebuildSpec or None
        How to re-create ``system`` from JSON data (a registered system source); with it the
        problem carries the rebuild spec ``dynamics.krylov-shooting`` and its runs can be
        resumed from any label (:func:`rebuild_krylov_shooting`).

    The unknowns are ``shooting.s`` (the scaled state) and ``shooting.Omega``; output
    amplitudes ``amp.<output>`` are recorded at every point. Run with ``detect_bp=False``.
    """
    z0 = np.asarray(z0, float).reshape(-1)
    n = system.n
    if z0.shape != (2 * n,) or not np.all(np.isfinite(z0)):
        raise ProblemSpecError(f"`z0` must be a finite state (x, x') of shape ({2 * n},), got {z0.shape}")
    floquet = FloquetSettings() if floquet is None else floquet
    if not 1 <= floquet.k < floquet.ncv:
        raise ProblemSpecError(f"Floquet settings k = {floquet.k}, ncv = {floquet.ncv} must satisfy "
                               "1 <= k < ncv (an Arnoldi basis larger than the multipliers wanted)")
    if floquet.method == "block" and floquet.ncv < min(floquet.k + 2 * floquet.block, 2 * n):
        raise ProblemSpecError(f"Floquet settings ncv = {floquet.ncv} cannot hold the block method's k = {floquet.k} "
                               f"kept vectors and two blocks of {floquet.block}: use ncv >= "
                               f"{floquet.k + 2 * floquet.block} or a smaller block")
    L = float(length) if length else (float(np.max(np.abs(z0[:n]))) or 1e-3)
    scale = np.concatenate([np.full(n, L), np.full(n, L * float(Omega))])
    model = ShootingModel(system=system, eps=system.eps if eps is None else float(eps),
                          steps_per_period=int(steps_per_period), scheme=scheme or newmark(),
                          modes=modes or LinearModes.of(system), scale=scale,
                          floquet=floquet, step_tol=step_tol, cache={}, spectra={})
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
    if source is not None:
        # the scaling is that of the start frequency: a rebuilt problem must keep it
        b.set_rebuild("dynamics.krylov-shooting", system=source.as_json(), eps=model.eps, start_omega=float(Omega),
                      length=L, steps_per_period=model.steps_per_period, scheme=attrs.asdict(model.scheme),
                      floquet=attrs.asdict(floquet), step_tol=step_tol, name=name)
    return b.build()


def rebuild_krylov_shooting(point, base, plugins, *, system, start_omega, length, scheme, floquet, **options):
    """Rebuilder ``dynamics.krylov-shooting``: the shooting problem at a saved point.

    The unknowns are scaled by ``S = diag(L, L Omega_0)`` of the run's start frequency
    ``Omega_0`` (``start_omega``), so the problem is built at ``Omega_0`` and starts at the
    point's own unknowns ``(s, Omega)``.
    """
    source = RebuildSpec.from_json(system, "dynamics.krylov-shooting")
    model = resolve(plugins, source, point)
    n = model.n
    u = np.asarray(point.u, float)
    scale = np.concatenate([np.full(n, float(length)), np.full(n, float(length) * float(start_omega))])
    problem = krylov_shooting_problem(model, u[:-1] * scale, float(start_omega), length=float(length),
                                      scheme=ImplicitScheme(**scheme), floquet=FloquetSettings(**floquet),
                                      source=source, **options)
    return attrs.evolve(problem, u0=readonly(u))


def initial_state(branch, index: int, problem) -> np.ndarray:
    """``(x(0), x'(0))`` [m, m/s] of point ``index`` of a branch of this problem."""
    s = problem.slices["shooting.s"]
    return branch.solutions[index][s] * problem.metadata["shooting.scale"]
