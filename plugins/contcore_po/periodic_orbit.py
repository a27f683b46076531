"""Periodic-orbit problems: a collocation segment closed by periodicity and a phase condition.

Autonomous field ``x' = f(x, p)``: unknowns ``u = (x at the N base points, T, p)``, equations

* collocation ``x' = T f(x, p)`` on ``tau in [0, 1]`` (:mod:`contcore_po.collocation.segment`),
* periodicity ``x(1) - x(0) = 2 pi k`` (``k = 0`` but for rotations: angles that gain
  ``2 pi k_i`` per period, e.g. a driven pendulum going over the top; the field is
  ``2 pi``-periodic in them, so ``x'``, the phase condition and the monodromy are periodic),
* the integral phase condition against the previous accepted point
  (:mod:`contcore_po.phase_condition`, refreshed by the kernel's ``update``),

and continuation parameters ``vf.parameters`` plus the period ``"T"``.  A curve of cycles in
one system parameter is a run with that parameter *and* ``"T"`` active (the period is an
unknown); a run at fixed period frees a second system parameter instead (large fixed
periods approximate homoclinic orbits).

Forced field ``x' = f(t, x, p)``: the period is tied to the forcing frequency,
``T = periods * 2 pi / Omega`` with ``Omega = vf.period_parameter``, the forcing phase fixes
the time origin, and there is no phase condition and no ``"T"`` parameter; ``u = (x, p)``.

At every point the test function ``po.floquet`` (:class:`CollocationOrbit`, collocation's
implementation of the periodic-orbit interface :mod:`contcore_model.periodic_orbit_method`,
with its shared Floquet test) computes the Floquet multipliers by
condensation of the collocation Jacobian (:mod:`contcore_po.floquet`) and records the columns
``n_unstable``, ``multipliers``, ``floquet.trivial_error``, ``floquet.error``
(:func:`multiplier_error`), ``period``, ``coll.err``, and per
state component ``max.<name>`` (``max |x_i|`` over the mesh) and ``ptp.<name>``
(``max x_i - min x_i``).  Its events are PD, SN (a multiplier through +1: fold or branch
point of cycles), NS (classified against neutral saddles) and, when a period threshold is
given, Tinf (``T`` passing it).
"""

from __future__ import annotations

import logging
from typing import Mapping

import attrs
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from attrs import frozen

from contcore.errors import ConvergenceError, ProblemSpecError
from contcore.problem import Problem, ProblemBuilder
from contcore.rebuild import RebuildSpec, resolve
from contcore_po.collocation.condensed_solver import CondensedSolverFactory
from contcore_po.collocation.mesh import Mesh
from contcore_po.collocation.mesh_adaptation import MeshAdaptation, adapted_mesh, error_estimate, transfer
from contcore_po.collocation.segment import CollocationSegment
from contcore_model.cycle_stability import CYCLE_EVENTS, CycleStability
from contcore_model.periodic_orbit_method import PeriodicOrbitMethod
from contcore_model.vector_field import VectorField
from contcore_po.floquet import bordered_multipliers, interval_propagators, periodic_multipliers
from contcore_po.phase_condition import PhaseCondition

PERIOD = "T"
# samples of one period may miss closing by this many turns (a sampled trajectory's drift)
ROTATION_CLOSURE = 0.1
# multipliers of a monodromy matrix of norm ~ max |mu| are computed with absolute errors of
# about eps max |mu| kappa, kappa their condition numbers, which are large for the strongly
# non-normal monodromy of a cycle near a homoclinic orbit; this allows kappa up to 1e3
CONDITION_ALLOWANCE = 1e3
# an orbit solved on ntst_max intervals whose error estimate stays this far above the
# tolerance cannot be resolved by equidistribution: the remesher gives up (the run ends MX)
UNREACHABLE_TOLERANCE_FACTOR = 10.0
log = logging.getLogger(__name__)


@frozen(kw_only=True, eq=False)
class OrbitSpec:
    """Everything but the mesh and the solution that defines a periodic-orbit problem.

    Parameters
    ----------
    field : VectorField
        The vector field.
    ncol : int
        Collocation nodes per interval.
    periods : int
        Forced fields: number of forcing periods spanned by the orbit.
    period_threshold : float or None
        Emit ``Tinf`` where the period ``T`` crosses this value.
    adaptation : MeshAdaptation or None
        Mesh adaptation between steps (``None``: fixed mesh).
    unstable_tol : float
        A multiplier counts as unstable if ``|mu| > 1 + unstable_tol``.
    rotations : tuple of int
        Windings ``k_i`` per state component (empty: none): ``x_i(1) = x_i(0) + 2 pi k_i``.
    trivial_tol : float
        While the multipliers' error estimate (:func:`multiplier_error`: the trivial
        multiplier's error ``|M q - q|`` and the rounding noise of multipliers of a
        monodromy matrix of large norm) exceeds this, the multipliers are too inaccurate
        for bifurcation tests: the PD/SN/NS values are NaN, which the kernel skips, and
        events located there are discarded (AUTO's "multiplier inaccurate" safeguard).
    name : str
        Problem name.
    """

    field: VectorField
    ncol: int = 4
    periods: int = 1
    period_threshold: float | None = None
    adaptation: MeshAdaptation | None = None
    unstable_tol: float = 1e-6
    trivial_tol: float = 0.05
    rotations: tuple = attrs.field(default=(), converter=tuple)
    name: str = "po"

    @property
    def jump(self) -> np.ndarray:
        """``x(1) - x(0)``: ``2 pi k_i`` for the rotations, zero for the other components."""
        k = np.zeros(self.field.dim) if not self.rotations else np.asarray(self.rotations, float)
        return 2.0 * np.pi * k


def parameter_vector(field: VectorField, p) -> np.ndarray:
    """``p`` as a float vector in the order of ``field.parameters`` (accepts a mapping)."""
    if isinstance(p, Mapping):
        missing = [n for n in field.parameters if n not in p]
        if missing:
            raise ProblemSpecError(f"`p` lacks values for the parameters {missing} of {field.name!r}")
        p = [p[n] for n in field.parameters]
    p = np.asarray(p, dtype=float).reshape(-1)
    if p.size != field.npar:
        raise ProblemSpecError(
            f"`p` has {p.size} values; {field.name!r} has parameters {field.parameters}"
        )
    return p


def periodic_orbit(field: VectorField, t, x, p, *, ntst: int = 40, ncol: int = 4,
                   period_threshold: float | None = None, adaptation: MeshAdaptation | None = None,
                   unstable_tol: float = 1e-6, trivial_tol: float = 0.05, rotations=None,
                   name: str = "po") -> Problem:
    """A periodic-orbit problem from one period of a trajectory.

    Parameters
    ----------
    field : VectorField
        Autonomous, or forced with a ``period_parameter``.
    t : (m,) array
        Increasing sample times covering exactly one period, ``t[-1] - t[0] = T``.  For a
        forced field ``T`` must be a whole number of forcing periods ``2 pi / Omega`` and
        ``t[0]`` is the forcing phase origin (use 0).
    x : (dim, m) array
        States at the times ``t`` (interpolated linearly onto the mesh).
    p : sequence or mapping
        Parameter values.
    ntst, ncol : int
        Number of mesh intervals and of Gauss collocation nodes per interval.
    period_threshold : float, optional
        Detect ``Tinf`` where the period crosses this value.
    adaptation : MeshAdaptation, optional
        Adapt the mesh (and ``ntst``) between continuation steps.
    unstable_tol : float
        Tolerance on ``|mu| - 1`` in the count ``n_unstable``.
    trivial_tol : float
        Largest error of the trivial multiplier at which PD/SN/NS are still detected.
    rotations : mapping or sequence of int, optional
        Rotations (AUTO's automatically detected "rotations"): ``{state: k}`` or ``k`` per
        component, the orbit satisfies ``x_i(T) = x_i(0) + 2 pi k_i`` (the field must be
        ``2 pi``-periodic in those components).  The samples must gain ``2 pi k_i``.
    name : str
        Problem name.

    Returns
    -------
    Problem
        See the module docstring for unknowns, parameters, tests and columns.
    """
    t = np.asarray(t, float).reshape(-1)
    x = np.asarray(x, float)
    if x.ndim != 2 or x.shape != (field.dim, t.size) or t.size < 3:
        raise ProblemSpecError(
            f"periodic_orbit: `x` must have shape (dim, len(t)) = ({field.dim}, {t.size}) with "
            f">= 3 samples, got {x.shape}"
        )
    if np.any(np.diff(t) <= 0):
        raise ProblemSpecError("periodic_orbit: `t` must increase strictly")
    pvec = parameter_vector(field, p)
    period = float(t[-1] - t[0])
    periods = 1
    if not field.autonomous:
        forcing = 2.0 * np.pi / pvec[field.parameter_index(field.period_parameter)]
        periods = int(round(period / forcing))
        if periods < 1 or abs(period - periods * forcing) > 1e-6 * period:
            raise ProblemSpecError(
                f"periodic_orbit: the samples span T = {period:.8g}, not a whole number of forcing "
                f"periods 2 pi / {field.period_parameter} = {forcing:.8g}"
            )
    windings = rotation_windings(field, rotations)
    gain = (x[:, -1] - x[:, 0]) / (2.0 * np.pi)
    # a component that drifts by a whole number of turns (its drift is its whole range) is a
    # rotation; closing it as a libration would fail to converge
    drifting = (np.abs(gain * 2.0 * np.pi) >= 0.9 * np.ptp(x, axis=1)) & (np.round(gain) != 0) \
        & (np.abs(gain - np.round(gain)) <= ROTATION_CLOSURE)
    missed = np.flatnonzero((windings != 0) & (np.abs(gain - windings) > ROTATION_CLOSURE)
                            | (windings == 0) & drifting)
    if missed.size:
        names = [field.state_names[i] for i in missed]
        raise ProblemSpecError(
            f"periodic_orbit: over the samples the states {names} gain {np.round(gain[missed], 3)} "
            f"x 2 pi, but the orbit is to close with windings {windings[missed].astype(int)}; for a "
            "rotation pass rotations={state: k}, otherwise give exactly one period")
    spec = OrbitSpec(field=field, ncol=ncol, periods=periods, period_threshold=period_threshold,
                     adaptation=adaptation, unstable_tol=unstable_tol, trivial_tol=trivial_tol,
                     rotations=tuple(windings.astype(int)) if np.any(windings) else (), name=name)
    mesh = Mesh.uniform(ntst, ncol)
    tau = (t - t[0]) / period
    xb = np.stack([np.interp(mesh.base_times, tau, xi) for xi in x], axis=1)
    xb[-1] = xb[0] + spec.jump
    return orbit_problem(spec, mesh, xb, period, pvec)


def rotation_windings(field: VectorField, rotations) -> np.ndarray:
    """Windings ``k`` per state component from ``{state: k}``, a sequence, or ``None``."""
    k = np.zeros(field.dim)
    if rotations is None:
        return k
    if isinstance(rotations, Mapping):
        for key, value in rotations.items():
            if isinstance(key, str):
                if key not in field.state_names:
                    raise ProblemSpecError(
                        f"`rotations` names {key!r}, not a state of {field.name!r} {field.state_names}")
                key = field.state_names.index(key)
            if not 0 <= int(key) < field.dim:
                raise ProblemSpecError(f"`rotations` index {key} outside 0..{field.dim - 1}")
            k[int(key)] = value
    else:
        k = np.asarray(rotations, float).reshape(-1)
        if k.size != field.dim:
            raise ProblemSpecError(f"`rotations` has {k.size} windings, expected one per state ({field.dim})")
    if np.any(k != np.round(k)):
        raise ProblemSpecError(f"`rotations` must be whole numbers of turns, got {k}")
    return k


def rotations_of(metadata: Mapping) -> tuple:
    """The windings saved with a point (``po.rotations``; none for points of older runs)."""
    value = metadata.get("po.rotations")
    return () if value is None else tuple(int(k) for k in np.asarray(value).reshape(-1))


def forced_periodic_orbit(field: VectorField, x_samples, p, *, periods: int = 1, **options) -> Problem:
    """A forced periodic orbit from states sampled uniformly over ``periods`` forcing periods.

    Parameters
    ----------
    field : VectorField
        A forced field (``autonomous=False``) with a ``period_parameter``.
    x_samples : (dim, m) array
        States at ``t_k = k T / m``, ``k = 0 .. m - 1``, ``T = periods * 2 pi / Omega``
        (the end point ``t = T`` is not repeated).
    p : sequence or mapping
        Parameter values (including ``Omega``).
    periods : int
        Forcing periods spanned by the orbit.
    **options
        Passed to :func:`periodic_orbit` (``ntst``, ``ncol``, ``adaptation``, ...).
    """
    if field.autonomous:
        raise ProblemSpecError(
            f"forced_periodic_orbit: {field.name!r} is autonomous; use periodic_orbit with the period free"
        )
    x_samples = np.asarray(x_samples, float)
    if x_samples.ndim != 2 or x_samples.shape[0] != field.dim:
        raise ProblemSpecError(
            f"forced_periodic_orbit: `x_samples` must have shape (dim={field.dim}, m), got {x_samples.shape}"
        )
    pvec = parameter_vector(field, p)
    period = periods * 2.0 * np.pi / pvec[field.parameter_index(field.period_parameter)]
    m = x_samples.shape[1]
    t = np.arange(m + 1) * period / m
    x = np.concatenate([x_samples, x_samples[:, :1]], axis=1)
    return periodic_orbit(field, t, x, pvec, **options)


def orbit_problem(spec: OrbitSpec, mesh: Mesh, x: np.ndarray, period: float, p: np.ndarray,
                  reliable: bool | None = None) -> Problem:
    """Build the periodic-orbit problem on ``mesh`` from base-point states ``x`` (N, dim).

    ``period`` is ignored for forced fields (it follows from ``Omega``).  This is also the
    constructor used after remeshing and by the branch-switching functions.  ``reliable``
    is whether the multipliers were accurate at the last accepted point (``None``: not
    known yet); a remeshed problem carries it on, so a pause of the bifurcation tests is
    reported once, where it begins, and not at every step.
    """
    field = spec.field
    if field.autonomous and PERIOD in field.parameters:
        raise ProblemSpecError(
            f"the vector field {field.name!r} has a parameter named {PERIOD!r}, which is the period "
            "parameter of an autonomous periodic orbit; rename it"
        )
    segment = CollocationSegment(field, mesh, periods=spec.periods)
    b = ProblemBuilder(name=spec.name)
    ix = b.add_unknowns("po.x", x.ravel())
    it = b.add_unknowns("po.T", [period]) if field.autonomous else np.zeros(0, dtype=np.int64)
    ip = b.add_unknowns("po.p", p)
    iall = np.concatenate([ix, it, ip])
    b.add_zero("coll.collocation", lambda v, d: segment.residual(v), iall, dim=segment.n_equations,
               jac=lambda v, d: segment.jacobian(v))
    dim = field.dim
    ends = np.concatenate([ix[:dim], ix[-dim:]])
    periodicity = np.hstack([-np.eye(dim), np.eye(dim)])  # dense: its entries go straight to triplets
    jump = spec.jump
    b.add_zero("po.periodicity", lambda v, d: v[dim:] - v[:dim] - jump, ends, dim=dim,
               jac=lambda v, d: periodicity, linear=True)
    if field.autonomous:
        phase = PhaseCondition.from_orbit(mesh, x)
        b.add_zero("po.phase", lambda v, d: d.residual(v), ix, dim=1,
                   jac=lambda v, d: d.weights.reshape(1, -1), data=phase, linear=True,
                   update=lambda v, d: PhaseCondition.from_orbit(mesh, v.reshape(-1, dim)))
        b.add_parameters((PERIOD,), it)
    b.add_parameters(field.parameters, ip)
    orbit = CollocationOrbit(spec=spec, segment=segment)
    orbit.add_floquet_test(
        b, "po.floquet", iall, data=reliable, update=lambda v, d: _report_reliability(spec, orbit.floquet, v, d))
    if spec.adaptation is not None:
        b.add_adapter(lambda problem, u, tu: _remesh(spec, segment, problem, u, tu),
                      every=spec.adaptation.every)
    b.set_linear_solver(CondensedSolverFactory(segment, "coll.collocation", iall, field.parameters))
    b.set_metadata("coll.mesh", mesh.breaks)
    b.set_metadata("coll.ncol", mesh.ncol)
    b.set_metadata("po.periods", spec.periods)
    b.set_metadata("po.dim", dim)
    b.set_metadata("po.autonomous", field.autonomous)
    if spec.rotations:
        b.set_metadata("po.rotations", np.asarray(spec.rotations, dtype=np.int64))
    if field.rebuild is not None:
        b.set_rebuild("po.orbit", field=field.rebuild.as_json(), **_spec_options(spec))
    return b.build()


def _spec_options(spec: OrbitSpec) -> dict:
    """The :class:`OrbitSpec` fields other than the field and the mesh, as JSON data."""
    adaptation = None if spec.adaptation is None else attrs.asdict(spec.adaptation)
    return {"period_threshold": spec.period_threshold, "adaptation": adaptation,
            "unstable_tol": spec.unstable_tol, "trivial_tol": spec.trivial_tol, "name": spec.name}


def rebuild_orbit(point, base, plugins, *, field, adaptation=None, **options):
    """Rebuilder ``po.orbit``: the periodic-orbit problem at a saved point, on the point's mesh."""
    vf = resolve(plugins, RebuildSpec.from_json(field, "po.orbit"), point)
    adaptation = None if adaptation is None else MeshAdaptation(**adaptation)
    return periodic_orbit_at(vf, point, adaptation=adaptation, **options)


def periodic_orbit_at(field: VectorField, point, **options) -> Problem:
    """The periodic-orbit problem through a labelled point of a ``contcore_po`` run.

    Rebuilds the problem on the point's own mesh (which mesh adaptation may have changed)
    with the phase condition referred to the point's orbit, so it can start any new run,
    e.g. ``study.resume(run, label, problem=lambda pt: periodic_orbit_at(field, pt))`` or a
    fixed-period run from a ``Tinf`` point.

    Parameters
    ----------
    field : VectorField
        The vector field of the run.
    point : SpecialPoint
        A labelled point (``u``, ``coll.*`` and ``po.*`` metadata are used).
    **options
        :class:`OrbitSpec` fields for the new problem (``period_threshold``, ``adaptation``,
        ``unstable_tol``, ``trivial_tol``, ``name``).
    """
    segment = segment_of(field, point.metadata)
    x, period, p = segment.split(np.asarray(point.u, float))
    options.setdefault("rotations", rotations_of(point.metadata))
    spec = OrbitSpec(field=field, ncol=segment.mesh.ncol, periods=segment.periods, **options)
    return orbit_problem(spec, segment.mesh, x, period, p)


def segment_of(field: VectorField, metadata: Mapping) -> CollocationSegment:
    """The collocation segment of a saved point, from its ``coll.*`` / ``po.*`` metadata."""
    try:
        breaks = np.asarray(metadata["coll.mesh"], float)
        ncol = int(metadata["coll.ncol"])
        periods = int(metadata["po.periods"])
    except KeyError as err:
        raise ProblemSpecError(
            f"the point carries no periodic-orbit metadata ({err.args[0]!r} missing); "
            "pass a point of a run built by contcore_po"
        ) from None
    return CollocationSegment(field, Mesh(breaks, Mesh.uniform(1, ncol).basis), periods=periods)


def multipliers_at(segment: CollocationSegment, v: np.ndarray):
    """:class:`~contcore_po.floquet.FloquetMultipliers` of the orbit ``v = (x, [T], p)``.

    From the condensed blocks of the collocation Jacobian (the transfer matrices of the
    intervals, never multiplied out; :func:`~contcore_po.floquet.periodic_multipliers`).
    """
    x, period, p = segment.split(v)
    dim, mesh = segment.dim, segment.mesh
    state = segment.state_blocks(v)
    condensed = -interval_propagators(state, dim)[:, -dim:, :]  # C_S^{-1} C_0: one stacked solve
    flows = bordered = None
    if segment.field.autonomous:
        xm = x[:-1 : mesh.ncol]  # mesh points 0 .. ntst - 1
        flows = segment.field.rhs(xm.T, p, period * mesh.breaks[:-1]).T
        bordered = lambda: bordered_multipliers(  # noqa: E731
            state, segment.jacobian_blocks(v)[1][:, :, 0], PhaseCondition.from_orbit(mesh, x).weights.reshape(-1, dim))
    return periodic_multipliers(condensed, None, flows, bordered=bordered)


def multiplier_error(floquet) -> float:
    """Error estimate of the nontrivial multipliers of ``floquet``.

    The larger of the trivial multiplier's error ``|M q - q|`` (the discretisation error;
    NaN for forced orbits, then ignored) and the rounding noise ``CONDITION_ALLOWANCE eps
    max |mu|`` of eigenvalues of a matrix of that norm: near a homoclinic orbit the
    multipliers reach 1e12-1e16 and the small ones are noise, whatever the mesh.
    """
    mu = np.abs(floquet.multipliers)
    noise = CONDITION_ALLOWANCE * np.finfo(float).eps * (float(np.max(mu)) if mu.size else 0.0)
    trivial = floquet.trivial_error
    if not np.isfinite(noise):
        return float("inf")
    return noise if np.isnan(trivial) else max(float(trivial), noise)


class _LatestMultipliers:
    """:func:`multipliers_at` of the orbit asked for last.

    The test function at a point, the update at that point once it is accepted and the
    classification of an event located at it ask for the multipliers of the same ``v`` one
    after the other: one computation instead of up to three (a tenth of AUTO's tor demo).
    """

    def __init__(self, segment: CollocationSegment):
        self._segment, self._key, self._floquet = segment, None, None

    def __call__(self, v: np.ndarray):
        key = np.asarray(v, float).tobytes()
        if key != self._key:
            self._floquet, self._key = multipliers_at(self._segment, v), key
        return self._floquet


@frozen(kw_only=True, eq=False)
class CollocationOrbit(PeriodicOrbitMethod):
    """Collocation's side of the periodic-orbit interface (:mod:`contcore_model.periodic_orbit_method`).

    The multipliers are :func:`multipliers_at`; the Floquet test pauses (NaN values, located
    events discarded) where their error estimate (:func:`multiplier_error`) exceeds
    ``spec.trivial_tol``, records the columns of the module docstring, and adds ``Tinf``
    when ``spec.period_threshold`` is set. A zero of SN where the collocation Jacobian is
    singular (:func:`is_branch_point`) is a BP.

    Parameters
    ----------
    spec : OrbitSpec
    segment : CollocationSegment
    """

    spec: OrbitSpec
    segment: CollocationSegment
    floquet: "_LatestMultipliers" = attrs.field(init=False, repr=False)
    method = "collocation"

    def __attrs_post_init__(self):
        object.__setattr__(self, "floquet", _LatestMultipliers(self.segment))

    @property
    def events(self) -> tuple:
        """PD, SN, NS, and Tinf when a period threshold is given."""
        return CYCLE_EVENTS + (("Tinf",) if self.spec.period_threshold is not None else ())

    @property
    def unstable_tol(self) -> float:
        """``spec.unstable_tol``."""
        return self.spec.unstable_tol

    def multipliers(self, v: np.ndarray) -> np.ndarray:
        """:func:`multipliers_at` of the orbit ``v = (x, [T], p)``."""
        return self.floquet(v).multipliers

    def period(self, v: np.ndarray) -> float:
        """``T`` (from ``Omega`` for a forced orbit)."""
        return self.segment.period(v)

    def initial_state(self, v: np.ndarray) -> np.ndarray:
        """The state at the first base point, ``tau = 0``."""
        return self.segment.split(v)[0][0].copy()

    def stability(self, v: np.ndarray) -> CycleStability:
        """The multipliers, their reliability and the columns of the module docstring."""
        spec, segment = self.spec, self.segment
        x, period, _ = segment.split(v)
        floquet = self.floquet(v)
        error = multiplier_error(floquet)
        columns = {
            "floquet.trivial_error": floquet.trivial_error,
            "floquet.error": error,
            "period": period,
            "coll.err": float(np.max(error_estimate(segment.mesh, x))),
        }
        for k, state in enumerate(segment.field.state_names):
            columns[f"max.{state}"] = float(np.max(np.abs(x[:, k])))
            columns[f"ptp.{state}"] = float(np.max(x[:, k]) - np.min(x[:, k]))
        extra = (period - spec.period_threshold,) if spec.period_threshold is not None else ()
        return CycleStability(multipliers=floquet.multipliers, n_unstable=floquet.count_unstable(spec.unstable_tol),
                              reliable=bool(error <= spec.trivial_tol), columns=columns, extra_values=extra)

    def classify(self, v: np.ndarray, event: str) -> str | None:
        """The shared classification, after a reliability check at the located point; SN at
        a singular collocation Jacobian is a BP."""
        if event not in CYCLE_EVENTS:
            return event
        floquet = self.floquet(v)
        # the end points of the step had accurate multipliers; a located point between
        # them may not (the trivial error is not monotone along the curve)
        reliable = bool(multiplier_error(floquet) <= self.spec.trivial_tol)
        stability = CycleStability(multipliers=floquet.multipliers,
                                   n_unstable=floquet.count_unstable(self.spec.unstable_tol), reliable=reliable)
        kind = stability.classify(event)
        if kind == "SN" and is_branch_point(self.segment, v):
            return "BP"
        return kind


def _report_reliability(spec: OrbitSpec, floquet_of, v: np.ndarray, before: bool | None) -> bool:
    """Test data update at an accepted point: log where the multipliers become unreliable
    (the tests pause) or reliable again, once per change."""
    error = multiplier_error(floquet_of(v))
    reliable = bool(error <= spec.trivial_tol)
    if not reliable and before is not False:
        log.warning("po %s: multiplier error estimate %.3g > trivial_tol = %.3g (trivial multiplier "
                    "or rounding at |mu| up to %.3g); PD/SN/NS detection paused until it falls "
                    "(refine the mesh; near a homoclinic orbit it does not)", spec.name, error,
                    spec.trivial_tol, float(np.max(np.abs(floquet_of(v).multipliers))))
    elif reliable and before is False:
        log.info("po %s: multipliers accurate again (error estimate %.3g); PD/SN/NS detection "
                 "resumed", spec.name, error)
    return reliable


def zero_jacobian(segment: CollocationSegment, v: np.ndarray) -> sp.csr_matrix:
    """Jacobian of collocation, periodicity and (autonomous) phase condition w.r.t. ``(x, [T], p)``.

    The phase condition is taken against the orbit ``v`` itself, which removes the
    time-shift null vector exactly as the run's condition against the previous point does.
    """
    dim, n = segment.dim, segment.n_states
    rows = [segment.jacobian(v)]
    ends = sp.lil_matrix((dim, segment.n_unknowns))
    ends[:, :dim] = -np.eye(dim)
    ends[:, n - dim : n] = np.eye(dim)
    rows.append(ends.tocsr())
    if segment.field.autonomous:
        x = segment.split(v)[0]
        weights = PhaseCondition.from_orbit(segment.mesh, x).weights
        rows.append(sp.csr_matrix(np.concatenate([weights, np.zeros(segment.n_unknowns - n)])[None, :]))
    return sp.csr_matrix(sp.vstack(rows))


def is_branch_point(segment: CollocationSegment, v: np.ndarray, rel_tol: float = 1e-3) -> bool:
    """True if the zero problem loses row rank with all parameters free: a branch point.

    At a fold of cycles ``[F_x  F_T  F_p]`` keeps full row rank (``F_p`` leaves the range of
    ``F_x``), at a branch point it does not.  Rank loss is judged scale-free: the smallest
    singular value against the second smallest, ``sigma_1 < rel_tol sigma_2``, both from
    shift-invert Lanczos on ``J J^T``.  (Against ``||J||`` the test mistook the folds of
    stiff models, whose small singular values are all small, for branch points.)
    """
    jac = zero_jacobian(segment, v)
    gram = sp.csc_matrix(jac @ jac.T)
    try:
        lu = spla.splu(gram, permc_spec="MMD_AT_PLUS_A")
    except RuntimeError:  # exactly singular
        return True
    inverse = spla.LinearOperator(gram.shape, matvec=lu.solve, dtype=float)
    mu = spla.eigsh(inverse, k=2, which="LM", return_eigenvectors=False,
                    v0=np.random.default_rng(0).standard_normal(gram.shape[0]))
    small, second = np.sort(1.0 / np.abs(mu))
    return bool(np.sqrt(small) < rel_tol * np.sqrt(second))


def _remesh(spec: OrbitSpec, segment: CollocationSegment, problem: Problem, u: np.ndarray, tu: np.ndarray):
    """Kernel adapter: equidistribute the mesh, transfer ``u`` and its tangent, rebuild."""
    mesh = segment.mesh
    n = segment.n_states
    x = u[:n].reshape(-1, segment.dim)
    fixed = spec.adaptation.ntst_min == spec.adaptation.ntst_max
    # with ntst_min = ntst_max the mesh is only redistributed (AUTO's IAD at a fixed NTST): the
    # user chose the number of intervals, so an error above tol is no reason to stop
    if mesh.ntst >= spec.adaptation.ntst_max and not fixed:
        err = float(np.max(error_estimate(mesh, x)))
        if err > UNREACHABLE_TOLERANCE_FACTOR * spec.adaptation.tol:
            raise ConvergenceError(
                f"mesh cannot be adapted: error estimate {err:.2e} on ntst_max = "
                f"{spec.adaptation.ntst_max} intervals exceeds tol = {spec.adaptation.tol:.1e}; "
                "raise ntst_max or ncol"
            )
    new = adapted_mesh(mesh, x, spec.adaptation)
    if new is None:
        return None
    # the orbit and its tangent in one evaluation of the piecewise polynomials
    both = transfer(mesh, new, np.concatenate([x, tu[:n].reshape(-1, segment.dim)], axis=1))
    x_new, tx_new = both[:, : segment.dim], both[:, segment.dim :]
    rest, trest = u[n:], tu[n:]
    period = float(rest[0]) if spec.field.autonomous else 0.0
    p = rest[segment.n_period :]
    floquet_test = next(t for t in problem.tests if t.name == "po.floquet")
    new_problem = orbit_problem(spec, new, x_new, period, p, reliable=floquet_test.data)
    return new_problem, np.concatenate([x_new.ravel(), rest]), np.concatenate([tx_new.ravel(), trest])

