"""The 1-D atlas: pseudo-arclength continuation of the solution curve of a problem.

Unknowns of the continuation are ``U = (u, mu_active)``; equations ``F(u) = 0`` and
``g_k(u) - mu_k = 0`` for every parameter (``mu_k`` fixed unless active), the
:class:`~contcore.extended_system.ExtendedSystem`.  Each step is a tangent predictor
``U + h t`` followed by a corrector (:mod:`contcore.corrector`) on ``t . (U - U_prev) = h``
(``(W t) . (U - U_prev) = h`` with weights of the active parameters in the step norm,
:mod:`contcore.step_norm`); events are located on the step (:mod:`contcore.event_location`);
the step size follows :mod:`contcore.step_control`.

A run is three things: its fixed :class:`~contcore.run_spec.RunSpec`, its mutable
:class:`~contcore.atlas_state.AtlasState`, and the :class:`~contcore.branch.Branch` it
builds (:meth:`Continuation.branch`).  :class:`Continuation` is the driver that advances
the state, an iterator of accepted points.
"""

from __future__ import annotations

import logging

import attrs
import numpy as np

from contcore.adapter import checked_adaptation
from contcore.atlas_state import AtlasState, status_of
from contcore.branch import Branch
from contcore.chord_check import chord_check
from contcore.dense_output import branch_slopes
from contcore.errors import ConvergenceError, ProblemSpecError, StartPointError
from contcore.event_location import EventLocator, bp_sign, evaluate_tests
from contcore.extended_system import ExtendedSystem
from contcore.newton import sparsest_ordering
from contcore.parameters import described
from contcore.run_spec import RunSpec
from contcore.special_points import PointType
from contcore.step_control import closes, fold_guard_resolution, generic_row, next_step, turns_twice

log = logging.getLogger(__name__)


class Continuation:
    """A continuation run, usable as an iterator of accepted :class:`~contcore.branch.Point` objects.

    The arguments are those of :class:`~contcore.run_spec.RunSpec` (``problem``, ``active``,
    ``bounds``, ``uz``, ``stop``, ``settings``, ``name``, ``parent``, ``start_tangent``,
    ``start_step``, ``extrema``, ``skip_start_events``, ``corrector``, ``parameter_weights``);
    they are checked against the problem before anything is computed.

    Attributes
    ----------
    spec : RunSpec
        What the run was asked to do (fixed).
    state : AtlasState
        Points, labels, counters and how the run ended so far.
    special_points : sequence of SpecialPoint
        Read-only view of the labels found so far (``state.special_points``).
    """

    def __init__(self, problem, active, bounds=None, uz=None, settings=None, name="run",
                 parent=None, start_tangent=None, start_step=None, extrema=(), stop=None,
                 skip_start_events=False, corrector=None, parameter_weights=None):
        extra = {} if corrector is None else {"corrector": corrector}
        self.spec = RunSpec(problem=problem, active=active, bounds=bounds, uz=uz, stop=stop,
                            settings=settings, name=name, parent=parent, start_tangent=start_tangent,
                            start_step=start_step, extrema=extrema, skip_start_events=skip_start_events,
                            parameter_weights=parameter_weights, **extra)
        self.state = AtlasState()
        self._locator = EventLocator(self.spec, self.state.counters, self._tangent)

    # -- the run's specification and state, read-only -------------------------------------
    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def problem(self):
        """The problem the run started from."""
        return self.spec.problem

    @property
    def settings(self):
        return self.spec.settings

    @property
    def active(self) -> tuple:
        return self.spec.active

    @property
    def parent(self):
        return self.spec.parent

    @property
    def bounds(self):
        return self.spec.bounds

    @property
    def counters(self):
        return self.state.counters

    @property
    def status(self) -> str:
        return self.state.status

    @property
    def ends(self) -> tuple:
        return tuple(self.state.ends)

    @property
    def message(self) -> str:
        return self.state.message

    @property
    def special_points(self):
        return self.state.special_points

    # -- set-up ------------------------------------------------------------------------
    def _system(self, problem, values) -> ExtendedSystem:
        s = self.spec.settings
        return ExtendedSystem(problem, self.spec.active, values, self.state.counters, self.state.ordering,
                              (s.krylov_rtol, s.max_krylov))

    def _start(self):
        spec, s = self.spec, self.spec.settings
        problem = spec.problem
        values = problem.parameter_values(problem.u0)
        U0 = np.concatenate([problem.u0, [values[a] for a in spec.active]])
        if not problem.matrix_free and problem.linear_solver is None:
            probe = ExtendedSystem(problem, spec.active, values, self.state.counters)
            self.state.ordering = sparsest_ordering(probe.bordered_jacobian(U0, np.ones(U0.size)))
        system = self._system(problem, values)
        if spec.start_tangent is not None:
            if spec.start_tangent.shape != U0.shape:
                raise ProblemSpecError(
                    f"`start_tangent` has length {spec.start_tangent.size}, expected {U0.size} "
                    "(unknowns followed by active parameters)"
                )
            row = spec.start_tangent / np.linalg.norm(spec.start_tangent)
        else:
            row = np.zeros_like(U0)
            row[problem.dim] = 1.0
        res = spec.correct(system, U0, row, row @ U0, self.state.counters, max_iter=max(s.max_newton, 20))
        if not res.converged and spec.start_tangent is None:
            # the start lies at (or just past) a fold of the first active parameter, where
            # its hyperplane is tangent to the curve or misses it: any hyperplane through
            # U0 that the curve crosses transversally fixes the point as well
            row = generic_row(U0.size)
            res = spec.correct(system, U0, row, row @ U0, self.state.counters, max_iter=max(s.max_newton, 20))
        if not res.converged:
            raise StartPointError(
                f"the start point of run {spec.name!r} did not converge ({res.message}); "
                f"residual norms {', '.join(f'{h:.2e}' for h in res.history)}. Improve the initial "
                "guess or check the equations",
                history=res.history,
            )
        U = res.x
        tangent = self._tangent(system, U, row, strict=False)
        if tangent is None:
            tangent = self._tangent(system, U, generic_row(U.size))
        if spec.start_tangent is None and tangent[problem.dim] < 0:
            tangent = -tangent
        if spec.start_tangent is not None and tangent @ row < 0:
            tangent = -tangent
        unit = self._norm(system).unit(tangent)
        if unit is None:
            raise StartPointError(
                f"run {spec.name!r}: the tangent at the start point lies along parameters of weight 0 in "
                f"`parameter_weights` {dict(spec.parameter_weights)}; give them a weight > 0")
        return system, U, unit

    def _tangent(self, system, U, row, strict=True):
        """Unit null vector of ``H_U`` with ``row . t = 1`` (then normalised).

        At an exactly singular point (a located branch point) ``None`` is returned unless
        ``strict``, in which case the start point is reported as not regular.
        """
        tangent = system.tangent(U, row)
        if tangent is None and strict:
            raise StartPointError(
                f"run {self.spec.name!r}: the Jacobian at the start point has a null space of "
                "dimension > 1 (a branch point?); start elsewhere or use "
                "contcore.switching.switch_at_branch_point"
            )
        return tangent

    def _norm(self, system):
        """The step norm on ``system``'s unknowns (:mod:`contcore.step_norm`)."""
        return self.spec.step_norm(system.problem)

    # -- bookkeeping --------------------------------------------------------------------
    def _record(self, direction, system, U, tangent, step, tests, columns, arclength, scale=1.0):
        # the derivatives along the branch that its dense output interpolates with
        # (contcore.dense_output); ``scale``: the arclength unit of a step after a mesh adaptation
        columns = {**columns, **branch_slopes(system.problem, self.spec.active, U, tangent, columns, scale)}
        return self.state.add_point(direction, U[: system.problem.dim], tangent, system.params(U), columns,
                                    arclength, step, tests)

    def _label_point(self, kind, point, system, uncertainty=float("nan")):
        return self.state.label(kind, point, system.problem.metadata, self.spec.name, uncertainty)

    def _bp_sign(self, system, U, tangent, solver=None):
        return bp_sign(system, U, tangent, self.spec.settings, self.state.counters, solver)

    # -- the iterator ---------------------------------------------------------------------
    def __iter__(self):
        try:
            yield from self._iterate()
        except Exception as exc:
            # an error in a test function, monitor, adapter or vector field ends the run as
            # failed (never "ok"), its accepted points kept; the caller sees the exception
            self.error(exc)
            raise
        self.state.status = status_of(self.state.ends)

    def _iterate(self):
        system0, U0, t0 = self._start()
        problem0 = system0.problem.updated(U0[: system0.problem.dim])
        system0 = self._system(problem0, system0.params(U0))
        tests0, columns0 = evaluate_tests(problem0, U0[: problem0.dim])
        bp0 = self._bp_sign(system0, U0, t0)
        start = self._record(1, system0, U0, t0, 0.0, tests0, columns0, 0.0)
        self._label_point(PointType.EP, start, system0)
        self.state.current = (1, system0)
        yield start
        closed = False
        for direction in self.spec.settings.directions:
            if closed:
                break
            # the bordered determinant is linear in its last row: reversing the tangent flips it
            closed = yield from self._sweep(direction, system0, U0, direction * t0, tests0, direction * bp0)

    def _sweep(self, direction, system, U, tangent, tests, bp_sign_):
        spec, s, state = self.spec, self.spec.settings, self.state
        state.current = (direction, system)
        h = spec.start_step or s.h0
        arclength = 0.0
        U_start, t_start = U.copy(), tangent.copy()
        for step in range(1, s.max_steps + 1):
            try:
                system, U, tangent, scale = self._adapt(system, U, tangent, step)
            except ConvergenceError as exc:
                return self._fail(direction, system, U, tangent, h, f"adaptation failed: {exc}")
            accepted = None
            norm = self._norm(system)
            row = norm.row(tangent)  # the arclength condition's row, ``W t``
            while accepted is None:
                U_pred = U + h * tangent
                res = spec.correct(system, U_pred, row, row @ U + h, state.counters)
                if res.converged:
                    # from the last corrector factorisation, or made at the solution when that is
                    # of an earlier iterate (a corrector's chord steps)
                    t_new, solver = system.step_tangent(res, row, s.newton_tol, sign=s.detect_bp)
                    t_new = norm.unit(t_new)
                    if t_new is None:
                        return self._fail(direction, system, U, tangent, h,
                                          "the tangent lies along parameters of weight 0 in `parameter_weights` "
                                          f"{dict(spec.parameter_weights)}")
                    if norm.inner(t_new, tangent) < 0:
                        t_new = -t_new
                    angle = float(np.arccos(np.clip(norm.inner(t_new, tangent), -1.0, 1.0)))
                    j = system.problem.dim
                    hidden_folds = s.guard_folds and turns_twice(
                        U, tangent, res.x, t_new, j,
                        resolution=fold_guard_resolution(s.newton_tol, h, U[j], res.x[j]),
                        chord=norm.norm(res.x - U) if norm.weighted else None)
                    if h <= s.hmin:
                        accepted = (res, t_new, solver)
                        break
                    if angle > s.max_angle:
                        reason = f"angle between tangents {angle:.3f} > max_angle"
                    elif hidden_folds:
                        reason = "the first active parameter turns twice inside the step"
                    else:
                        # the ends look fine: look inside the step (contcore.chord_check)
                        reason = chord_check(lambda *a: spec.correct(*a, state.counters), system, norm, U,
                                             tangent, res.x, t_new, s, state.counters) if s.chord_probes else None
                        if not reason:
                            accepted = (res, t_new, solver)
                            break
                else:
                    reason = res.message
                if h <= s.hmin:
                    return self._fail(direction, system, U, tangent, h, reason)
                h = max(0.5 * h, s.hmin)
            res, t_new, solver = accepted
            U_new = res.x
            u_new = U_new[: system.problem.dim]
            tests_new, columns_new = evaluate_tests(system.problem, u_new)
            bp_new = self._bp_sign(system, U_new, t_new, solver)  # t_new's factorisation
            events = self._events(system, U, tangent, U_new, t_new, tests, tests_new, bp_sign_, bp_new, row)
            if step == 1 and spec.skip_start_events:
                at_start = 10 * s.event_tol * (1 + abs(float(row @ (U_new - U))))
                events = [ev for ev in events if ev.kind == PointType.EP.value or ev.s > at_start]
            arc0 = arclength
            stop = None
            on_step = {}
            for ev in events:
                tests_ev, columns_ev = evaluate_tests(system.problem, ev.U[: system.problem.dim])
                if ev.kind == PointType.EP.value and ev.s == 0.0:  # the start point is on a bound
                    self._label_point(PointType.EP, state.last_point(direction), system)
                    stop = "the run leaves the parameter bounds at its start point"
                    state.ends.append("bound")
                    break
                if ev.kind == PointType.EP.value:
                    pt = self._record(direction, system, ev.U, ev.tangent, h, tests_ev, columns_ev, arc0 + ev.s,
                                      scale)
                    self._label_point(PointType.EP, pt, system)
                    stop = (f"{ev.source} at {described(pt.params)}" if ev.source
                            else f"parameter bound reached at {described(pt.params)}")
                    state.ends.append("terminal-event" if ev.source else "bound")
                    break
                cls = self._locator.classify(system, ev)
                if cls is not None:
                    cls = str(cls)
                    # one zero located twice on this step, once only roughly (a corrector
                    # near a branch point is ill-conditioned), or already labelled
                    if (cls in on_step and not (ev.located and on_step[cls])) \
                            or state.located_before(cls, ev.U[: system.problem.dim]):
                        continue
                    on_step[cls] = ev.located
                if not ev.located:
                    log.warning("run %s: %s event kept at s = %.6g of a step of length %.6g, not located to "
                                "event_tol (the corrector or the test function failed inside the step)",
                                spec.name, cls or ev.kind, ev.s, float(row @ (U_new - U)))
                pt = self._record(direction, system, ev.U, ev.tangent, h, tests_ev, columns_ev, arc0 + ev.s,
                                  scale)
                scale = 1.0  # the step's later points share its arclength unit
                if cls is not None:
                    self._label_point(cls, pt, system, ev.width)
                yield pt
            if stop:
                state.say(f"direction {direction:+d}: {stop}")
                return False
            arclength += float(row @ (U_new - U))
            pt = self._record(direction, system, U_new, t_new, h, tests_new, columns_new, arclength, scale)
            problem = system.problem.updated(u_new)
            system = self._system(problem, system.params(U_new))
            state.current = (direction, system)
            yield pt
            # a loop closes in the Euclidean distance, which no weight 0 can blind to a parameter
            if s.close_loops and step >= 3 and closes(U, U_new, U_start, t_start,
                                                      float(np.linalg.norm(U_new - U)) if norm.weighted else h):
                self._label_point(PointType.EP, pt, system)
                state.say("closed loop: the curve returned to its start point")
                state.ends.append("closed-loop")
                return True
            U, tangent, tests, bp_sign_ = U_new, t_new, tests_new, bp_new
            h = next_step(h, res.iterations, s)
        if s.max_steps > 0:  # max_steps = 0 keeps only the start point, labelled already
            self._label_point(PointType.EP, state.sweep(direction)[-1], system)
        state.say(f"maximum number of steps ({s.max_steps}) reached in direction {direction:+d}")
        state.ends.append("max-steps")
        return False

    def _events(self, system, U, tangent, U_new, t_new, tests, tests_new, bp0, bp1, row):
        """The located events of the step ``U -> U_new`` (:class:`EventLocator`), their ``s`` and
        tangents in the run's step norm.

        The locator parametrises the step by the hyperplanes normal to its Euclidean unit
        tangent, any family transversal to the step serving; with weights the events it finds
        are brought back to the run's measure: ``s = (W t) . (U_ev - U)`` on the step's
        arclength condition and the tangent scaled to ``||t||_W = 1``.
        """
        norm = self._norm(system)
        events = self._locator.on_step(system, U, norm.euclidean(tangent), U_new, norm.euclidean(t_new),
                                       tests, tests_new, bp0, bp1)
        if not norm.weighted:
            return events
        out = []
        for ev in events:
            t_ev = norm.unit(ev.tangent)
            # an event whose tangent is all but along parameters of weight 0 records the step's
            # (the run goes on from the step's end, whose own tangent :meth:`_sweep` checks)
            out.append(attrs.evolve(ev, s=float(row @ (ev.U - U)), tangent=tangent if t_ev is None else t_ev))
        out.sort(key=lambda ev: ev.s)
        return out

    def _adapt(self, system, U, tangent, step):
        """``(system, U, tangent, scale)`` after the problem's adapters: ``scale`` is the length
        of the tangent moved onto the new mesh before it is normalised (the new arclength unit
        relative to the old, :mod:`contcore.dense_output`), 1 where nothing adapted."""
        problem = system.problem
        for adapter in problem.adapters:
            if step % adapter.every:
                continue
            u, mu = system.split(U)
            t_u, t_mu = tangent[: problem.dim], tangent[problem.dim :]
            out = checked_adaptation(adapter.fn(problem, u, t_u), adapter.fn, problem)
            if out is None:
                continue
            problem, u, t_u = out
            # the adapter rebuilt the base problem: re-create the functions added to it
            problem = problem.carrying(system.problem)
            new = self._system(problem, system.params(U))
            U = np.concatenate([u, mu])
            tangent = np.concatenate([t_u, t_mu])
            scale = self._norm(new).norm(tangent)
            return new, U, tangent / scale, scale
        return system, U, tangent, 1.0

    def _fail(self, direction, system, U, tangent, h, reason):
        state = self.state
        last = state.last_point(direction)
        self._label_point(PointType.MX, last, system)
        state.status = "failed"
        state.ends.append("adaptation" if reason.startswith("adaptation") else "corrector")
        what = (f"corrector failed in direction {direction:+d} at step size {h:.2e} <= hmin ({reason})"
                if not reason.startswith("adaptation") else f"direction {direction:+d}: {reason}")
        state.say(f"{what} near {described(last.params)}")
        log.warning("run %s: %s", self.spec.name, state.message)
        return False

    # -- results ----------------------------------------------------------------------
    def points(self) -> list:
        """Accepted points ordered along the curve (:meth:`AtlasState.ordered`)."""
        return self.state.ordered(self.spec.settings.directions)

    def branch(self) -> Branch:
        """The run's :class:`Branch` so far (also after an interruption)."""
        return self.state.branch(self.spec, self.settings_record())

    def settings_record(self) -> dict:
        """The settings as saved in a manifest: fields, bounds, uz and the work counters."""
        return self.spec.settings_record(self.state.counters)

    def interrupted(self, reason: str, signal: str = "SIGINT") -> None:
        """Mark the run as stopped by ``signal`` (``"SIGINT"``, ``"SIGTERM"``) and label its
        last accepted point (EP) for resuming."""
        self.state.ends.append(signal)
        self.state.status = status_of(self.state.ends)
        self.state.say(reason)
        self._label_last()

    def error(self, exc: BaseException) -> None:
        """Mark the run as failed by the exception ``exc`` (user code, storage) and label its
        last accepted point (MX) so that it can be resumed from there."""
        self.state.ends.append("error")
        self.state.status = "failed"
        self.state.say(f"stopped by {type(exc).__name__}: {exc}")
        self._label_last(PointType.MX)

    def _label_last(self, kind=PointType.EP):
        if self.state.current is None:
            return
        direction, system = self.state.current
        last = self.state.last_point(direction)
        if not self.state.last_is_labelled(last):
            self._label_point(kind, last, system)


def continuation(problem, active, **kwargs) -> Branch:
    """Run a continuation to its end and return the :class:`Branch` (see :class:`Continuation`)."""
    run = Continuation(problem, active, **kwargs)
    for _ in run:
        pass
    return run.branch()
