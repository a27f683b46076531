r"""Attractor bifurcation diagrams: brute-force sweeps of a parameter.

At each parameter value the field is integrated, the transient is discarded and the
extrema of an observable along the attractor are recorded (paper Figs. ``bif-chaos-ex1..3``:
1, 2, 4, 8 distinct maxima for period-1/2/4/8 cycles, a continuum for chaos). Two modes:

* ``follow=True``: each initial state starts a chain through the values in increasing and
  in decreasing order, every value starting from the attractor reached at the previous
  one -- so coexisting attractors (hysteresis) show up as different chains;
* ``follow=False``: every (initial state, value) pair is integrated independently.

Chains (or single runs) are independent jobs, sent through any
``concurrent.futures.Executor`` (:mod:`contcore_dynamics.executors`); the results do not
depend on the executor.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly_float
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_dynamics.executors import run_batch
from contcore_dynamics.ode_integration import check_state
from contcore_dynamics.poincare import event_section

DIRECTIONS = ("up", "down")


@frozen(kw_only=True, eq=False)
class AttractorSample:
    """The attractor found at one parameter value.

    Parameters
    ----------
    value : float
        Parameter value.
    points : (k,) array
        The observable at its extrema along the attractor (after the transient).
    final_state : (dim,) array
        Where the run ended (the next value of a chain starts here).
    n_distinct : int
        Number of distinct points (within ``rtol`` of their size): 1, 2, 4... for period-1,
        -2, -4 cycles; about ``k`` for chaos or quasi-periodicity.
    success : bool
        False if the integration failed (``points`` is then empty).
    """

    value: float
    points: np.ndarray = field(converter=readonly_float)
    final_state: np.ndarray = field(converter=readonly_float)
    n_distinct: int
    success: bool = True


@frozen(kw_only=True, eq=False)
class AttractorBranch:
    """One chain of a sweep (or a single independent run when ``direction == "none"``).

    Parameters
    ----------
    start : (dim,) array
        The initial state it started from.
    direction : str
        ``"up"``, ``"down"`` or ``"none"``.
    samples : tuple of AttractorSample
        In the order they were computed.
    """

    start: np.ndarray = field(converter=readonly_float)
    direction: str
    samples: tuple = field(converter=tuple)


@frozen(kw_only=True, eq=False)
class AttractorDiagram:
    """All chains of a sweep over ``parameter``.

    Parameters
    ----------
    parameter : str
        The swept parameter.
    values : (n,) array
        Its values, increasing.
    branches : tuple of AttractorBranch
        The chains.
    """

    parameter: str
    values: np.ndarray = field(converter=readonly_float)
    branches: tuple = field(converter=tuple)

    def scatter(self) -> tuple[np.ndarray, np.ndarray]:
        """``(parameter values, points)`` of every recorded extremum, for a scatter plot."""
        xs, ys = [], []
        for branch in self.branches:
            for sample in branch.samples:
                xs.append(np.full(sample.points.shape, sample.value))
                ys.append(sample.points)
        return np.concatenate(xs), np.concatenate(ys)


@frozen(kw_only=True, eq=False)
class SweepSettings:
    """What every run of a sweep does (picklable: sent with each job).

    Parameters
    ----------
    field : VectorField
        The field (picklable: module-level functions or attrs methods).
    p : (npar,) array
        Parameter values; the swept one is overwritten.
    parameter_index : int
        Position of the swept parameter in ``p``.
    observable : Observable
        Whose extrema are recorded.
    n_transient, n_record : float
        Transient and recorded durations, in forcing periods of the field at each value
        (``2 pi / Omega``), or in time units if the field has no ``period_parameter``.
    kind : str
        ``"maximum"`` or ``"minimum"``.
    rtol, atol, max_step : float
        Integrator settings (see :func:`contcore_dynamics.poincare.event_section`).
    distinct_rtol : float
        Relative tolerance for counting distinct points.
    """

    field: object
    p: np.ndarray = field(converter=readonly_float)
    parameter_index: int
    observable: object
    n_transient: float
    n_record: float
    kind: str = "maximum"
    rtol: float = 1e-9
    atol: float = 1e-11
    max_step: float = np.inf
    distinct_rtol: float = 1e-4

    def time_unit(self, p) -> float:
        fld = self.field
        if fld.period_parameter is None:
            return 1.0
        return 2 * np.pi / float(p[fld.parameter_index(fld.period_parameter)])


@frozen(kw_only=True, eq=False)
class ChainJob:
    """One job: run ``settings`` at ``values`` in order, starting from ``start``."""

    settings: SweepSettings
    values: np.ndarray = field(converter=readonly_float)
    start: np.ndarray = field(converter=readonly_float)
    direction: str
    follow: bool


def count_distinct(points: np.ndarray, rtol: float) -> int:
    """Number of clusters of ``points`` separated by more than ``rtol`` times their size."""
    if points.size == 0:
        return 0
    ordered = np.sort(points)
    tol = rtol * max(float(np.max(np.abs(ordered))), np.finfo(float).tiny)
    return int(1 + np.count_nonzero(np.diff(ordered) > tol))


def sample_attractor(settings: SweepSettings, value: float, x0) -> AttractorSample:
    """Integrate at one parameter value from ``x0`` and record the extrema after the transient."""
    p = np.array(settings.p)
    p[settings.parameter_index] = value
    unit = settings.time_unit(p)
    try:
        section = event_section(
            settings.field, x0, p, settings.observable, t_record=settings.n_record * unit,
            t_transient=settings.n_transient * unit, kind=settings.kind, rtol=settings.rtol,
            atol=settings.atol, max_step=settings.max_step,
        )
    except ConvergenceError:
        return AttractorSample(value=value, points=np.zeros(0), final_state=np.asarray(x0, float),
                               n_distinct=0, success=False)
    return AttractorSample(value=value, points=section.values, final_state=section.final_state,
                           n_distinct=count_distinct(section.values, settings.distinct_rtol))


def run_chain(job: ChainJob) -> AttractorBranch:
    """The samples of one job (module level, so it can be sent to worker processes)."""
    samples = []
    state = job.start
    for value in job.values:
        sample = sample_attractor(job.settings, float(value), state if job.follow else job.start)
        samples.append(sample)
        if sample.success:
            state = sample.final_state
    return AttractorBranch(start=job.start, direction=job.direction, samples=samples)


def attractor_diagram(
    field_, p, parameter: str, values, initial_states, observable, *, n_transient: float,
    n_record: float, follow: bool = True, directions=DIRECTIONS, executor=None,
    kind: str = "maximum", rtol: float = 1e-9, atol: float = 1e-11, max_step: float = np.inf,
    distinct_rtol: float = 1e-4,
) -> AttractorDiagram:
    """Sweep ``parameter`` over ``values`` and record the attractors' extrema.

    Parameters
    ----------
    field_ : VectorField
        The (reduced) model; must pickle for process or dask executors.
    p : (npar,) array
        Parameter values (the swept one is overwritten).
    parameter : str
        Name of the swept parameter.
    values : (n,) array
        Parameter values (sorted increasing here).
    initial_states : sequence of (dim,) arrays
        Starts given by the user (a chain per start and direction when following).
    observable : Observable
        Whose extrema are recorded (e.g. ``Re z1``).
    n_transient, n_record : float
        Durations per value in forcing periods (see :class:`SweepSettings`).
    follow : bool
        Continue each attractor from the previous value (True) or restart every value from
        the initial states (False).
    directions : tuple of str
        Sweep directions for ``follow=True``: ``"up"``, ``"down"`` or both.
    executor : concurrent.futures.Executor or None
        Where the chains run (``None``: serially here).
    kind, rtol, atol, max_step, distinct_rtol :
        See :class:`SweepSettings`.
    """
    values = np.sort(np.asarray(values, float))
    if values.ndim != 1 or values.size < 1:
        raise ProblemSpecError(f"`values` must be a non-empty 1-D array, got shape {values.shape}")
    starts = [check_state(field_, x0, p)[0] for x0 in initial_states]
    if not starts:
        raise ProblemSpecError("`initial_states` is empty; give at least one initial state")
    unknown = set(directions) - set(DIRECTIONS)
    if follow and (unknown or not directions):
        raise ProblemSpecError(f"`directions` = {directions} must be a non-empty subset of {DIRECTIONS}")
    if not (n_transient >= 0 and n_record > 0):
        raise ProblemSpecError(f"`n_transient` = {n_transient} must be >= 0 and `n_record` = {n_record} > 0")
    if not field_.autonomous and not (float(n_transient).is_integer() and float(n_record).is_integer()):
        # a chain restarts each value at t = 0, so each run must end at forcing phase 0
        raise ProblemSpecError(
            f"`n_transient` = {n_transient} and `n_record` = {n_record} must be whole numbers of "
            f"forcing periods for the forced field {field_.name}"
        )
    settings = SweepSettings(
        field=field_, p=np.asarray(p, float), parameter_index=field_.parameter_index(parameter),
        observable=observable, n_transient=n_transient, n_record=n_record, kind=kind, rtol=rtol,
        atol=atol, max_step=max_step, distinct_rtol=distinct_rtol,
    )
    if follow:
        jobs = [ChainJob(settings=settings, values=values if d == "up" else values[::-1], start=x0,
                         direction=d, follow=True) for x0 in starts for d in directions]
    else:
        jobs = [ChainJob(settings=settings, values=[v], start=x0, direction="none", follow=False)
                for x0 in starts for v in values]
    return AttractorDiagram(parameter=parameter, values=values,
                            branches=run_batch(run_chain, jobs, executor))
