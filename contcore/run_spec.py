"""The fixed specification of a continuation run: what is continued, in what, and where it stops.

A :class:`RunSpec` is everything a run is given and never changes while it runs
(BifurcationKit's ``ContIterable``): the problem, the active parameters, bounds, user values,
stop values, settings, name and provenance.  What changes (points, labels, counters, how the
run ended) is its :class:`~contcore.atlas_state.AtlasState`; the driver that advances one
with the other is :class:`contcore.atlas.Continuation`.  Every inconsistency between the
problem and the request is refused here, before a step is taken.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Mapping

import numpy as np
from attrs import asdict, field, frozen

from contcore.corrector import Corrector, check_corrector, checked_result, takes_reuse
from contcore.errors import ProblemSpecError
from contcore.newton import bordered_newton
from contcore.problem import Problem
from contcore.settings import Settings
from contcore.step_norm import StepNorm, check_weights, parameter_weights


def on_bound(value: float, bound: float, tol: float) -> bool:
    """Whether ``value`` is the bound ``bound`` to the event tolerance ``tol`` (relative to
    ``max(1, |bound|)``): a run's end located on a bound lies within ``event_tol`` of it, on
    either side, and is resumed from there."""
    return abs(float(value) - float(bound)) <= float(tol) * max(1.0, abs(float(bound)))


def _names(active) -> tuple:
    return (active,) if isinstance(active, str) else tuple(active)


def _bounds(bounds) -> Mapping:
    return MappingProxyType({k: (float(v[0]), float(v[1])) for k, v in (bounds or {}).items()})


def _values(values) -> Mapping:
    return MappingProxyType({k: tuple(float(x) for x in np.atleast_1d(v)) for k, v in (values or {}).items()})


def _settings(settings) -> Settings:
    return settings or Settings()


def _parent(parent):
    return tuple(parent) if parent is not None else None


def _tangent(tangent):
    if tangent is None:
        return None
    t = np.array(tangent, dtype=float)
    t.setflags(write=False)
    return t


def _corrector(instance, attribute, value):
    check_corrector(value)


@frozen(kw_only=True, eq=False)
class RunSpec:
    """What a continuation run is asked to do (immutable).

    Parameters
    ----------
    problem : Problem
        What to continue; its ``u0`` is the start guess.
    active : sequence of str
        Active (free) continuation parameters.
    bounds : dict
        ``{name: (low, high)}``: the run ends with an ``EP`` point at a bound.
    uz : dict
        ``{name: values}``: ``UZ`` points where a parameter or output takes one of the values.
    stop : dict
        ``{name: values}``: the run ends with an ``EP`` point where a parameter takes one of
        the values, on either side of the start (AUTO's ``UZSTOP``; unlike ``bounds`` the
        start need not lie between them).
    settings : Settings
        Step sizes, tolerances, directions.
    name : str
        Run name.
    parent : tuple or None
        ``(run, label)`` the run was started from (provenance, branch graph).
    start_tangent : array or None
        Initial direction over ``(u, mu_active)`` (branch switching).
    start_step : float or None
        First step size (defaults to ``settings.h0``).
    extrema : sequence of str
        Active parameters whose extrema along the curve are labelled ``EX`` (where the
        tangent component ``d mu / ds`` changes sign).
    skip_start_events : bool
        The start is a labelled point of another run (a resumed run): a test-function event
        located at the start point itself is not labelled a second time.
    corrector : Corrector
        Newton's method on the bordered system (:mod:`contcore.corrector`; default
        :func:`contcore.newton.bordered_newton`).
    parameter_weights : dict
        ``{name: w}``: the weight ``w >= 0`` of an active parameter in the step norm
        (:mod:`contcore.step_norm`; AUTO's ``THL``), 1 for every parameter not named; e.g.
        ``{"T": 0.0}`` measures the steps of a cycle family without its period.  At least one
        active parameter keeps a weight > 0.
    """

    problem: Problem
    active: tuple = field(converter=_names)
    bounds: Mapping = field(default=None, converter=_bounds)
    uz: Mapping = field(default=None, converter=_values)
    stop: Mapping = field(default=None, converter=_values)
    settings: Settings = field(default=None, converter=_settings)
    name: str = "run"
    parent: tuple | None = field(default=None, converter=_parent)
    start_tangent: np.ndarray | None = field(default=None, converter=_tangent)
    start_step: float | None = None
    extrema: tuple = field(default=(), converter=tuple)
    skip_start_events: bool = field(default=False, converter=bool)
    corrector: Corrector = field(default=bordered_newton, validator=_corrector)
    parameter_weights: Mapping = field(default=None, converter=parameter_weights)

    def __attrs_post_init__(self):
        self._check_problem()

    def _check_problem(self):
        p = self.problem
        names = p.parameters
        for a in self.active:
            if a not in names:
                raise ProblemSpecError(f"unknown active parameter {a!r}; the problem's parameters are {names}")
        for k in self.extrema:
            if k not in self.active:
                raise ProblemSpecError(f"`extrema` names {k!r}, which is not an active parameter {self.active}")
        check_weights(self.parameter_weights, self.active, names)
        for k in self.bounds:
            if k not in names:
                raise ProblemSpecError(f"`bounds` names unknown parameter {k!r}; parameters are {names}")
        for k in self.uz:
            if k not in names and k not in p.output_names:
                raise ProblemSpecError(f"`uz` names unknown parameter {k!r}; parameters are {names}, "
                                       f"outputs {p.output_names}")
        for k in self.stop:
            if k not in names:
                raise ProblemSpecError(f"`stop` names unknown parameter {k!r}; parameters are {names}")
        if p.adapters:
            lost = [f.name for f in p.functions if f.extension and f.remesh is None]
            if lost:
                raise ProblemSpecError(
                    f"problem {p.name!r} adapts its mesh, and the functions {lost} added to it have no "
                    "`remesh` behaviour, so they would be lost at the first remesh; give each "
                    "remesh=lambda problem, data: (indices in problem, data)")
        for k, (lo, hi) in self.bounds.items():
            if not lo < hi:
                raise ProblemSpecError(f"bounds of {k!r} must satisfy low < high, got ({lo}, {hi})")
        free = p.dim + len(self.active) - p.n_equations - len(names)
        if free != 1:
            inactive = [n for n in names if n not in self.active]
            if free >= 1:
                hint = f"fix {free - 1} of the active parameters {self.active}"
            elif inactive:
                hint = (f"free one more of {inactive}" if free == 0
                        else f"free {1 - free} more of {inactive}")
            else:
                hint = "every parameter is already active: remove an equation or add a parameter"
            raise ProblemSpecError(
                f"problem {p.name!r} has {p.dim} unknowns + {len(self.active)} active parameters "
                f"and {p.n_equations} equations + {len(names)} parameter conditions: "
                f"dimension of the solution set is {free}, not 1; {hint}"
            )
        if not len(self.active):
            raise ProblemSpecError("no active parameter given; pass e.g. active=('Omega',)")
        if p.matrix_free and self.settings.detect_bp:
            raise ProblemSpecError(
                f"problem {p.name!r} is matrix-free: branch points are found by the sign of the "
                "bordered determinant, which its Krylov solver does not give; set detect_bp=False "
                "and detect bifurcations with test functions")
        p.check_finite(p.u0)
        values = p.parameter_values(p.u0)
        for k, (lo, hi) in self.bounds.items():
            tol = self.settings.event_tol
            if not (lo <= values[k] <= hi or on_bound(values[k], lo, tol) or on_bound(values[k], hi, tol)):
                raise ProblemSpecError(
                    f"start value {k} = {values[k]:.6g} lies outside the bounds ({lo}, {hi}); "
                    "widen the bounds, start elsewhere, or pass the values as `stop` (AUTO's "
                    "UZSTOP: the run ends where they are crossed, from either side)"
                )

    def step_norm(self, problem) -> StepNorm:
        """The norm the run's steps on ``problem`` (the run's, or its remeshed successor) are
        measured in (:mod:`contcore.step_norm`)."""
        return StepNorm.of(self.parameter_weights, self.active, problem)

    def correct(self, system, x0, row, target, counters, max_iter: int | None = None, reuse: float = 0.0):
        """The run's corrector from ``x0`` on ``row . U = target`` with its tolerance and
        ``max_iter`` iterations (default ``settings.max_newton``); a checked
        :class:`~contcore.newton.NewtonResult`.  ``reuse`` (a caller that does not use the
        result's ``lu``) goes to a corrector that takes it (:mod:`contcore.corrector`, item 6)."""
        extra = {"reuse": reuse} if reuse and takes_reuse(self.corrector) else {}
        result = self.corrector(system, x0, row, target, counters, tol=self.settings.newton_tol,
                                max_iter=self.settings.max_newton if max_iter is None else max_iter, **extra)
        return checked_result(result, self.corrector)

    def settings_record(self, counters) -> dict:
        """The settings as saved in a manifest: fields, bounds, uz, stop, extrema and the work
        ``counters`` (a :class:`~contcore.newton.WorkCounters`)."""
        d = asdict(self.settings)
        d["directions"] = list(d["directions"])
        d["bounds"] = {k: list(v) for k, v in self.bounds.items()}
        d["uz"] = {k: list(v) for k, v in self.uz.items()}
        d["stop"] = {k: list(v) for k, v in self.stop.items()}
        d["extrema"] = list(self.extrema)
        if self.parameter_weights:  # runs without weights keep the manifest they always had
            d["parameter_weights"] = dict(self.parameter_weights)
        d["work"] = counters.as_dict()
        return d
