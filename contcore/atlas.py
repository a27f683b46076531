"""The 1-D atlas: pseudo-arclength continuation of the solution curve of a problem.

Unknowns of the continuation are ``U = (u, mu_active)``; equations ``F(u) = 0`` and
``g_k(u) - mu_k = 0`` for every parameter (``mu_k`` fixed unless active).  Each step is a
tangent predictor ``U + h t`` followed by a bordered Newton corrector on
``t . (U - U_prev) = h``; events are located on the step by the Illinois method.
"""

from __future__ import annotations

import logging
from typing import Mapping

import attrs
import numpy as np
import scipy.sparse as sp
from attrs import asdict, field, frozen

from contcore.branch import Branch, Point, SpecialPoint, stack_columns
from contcore.errors import ConvergenceError, ProblemSpecError, StartPointError
from contcore.krylov import BorderedKrylovSolver
from contcore.newton import WorkCounters, bordered_newton, determinant_sign, factorize, sparsest_ordering
from contcore.problem import Problem, triplets
from contcore.special_points import PointType

log = logging.getLogger(__name__)

# an event within this relative distance of the last label of its type is that label again
# (events are located to ``event_tol`` in arclength; 1e-6 leaves room for two test functions
# locating one zero from different sides)
REPEAT_TOL = 1e-6


def _positive(instance, attribute, value):
    """A finite real number > 0 (NaN, inf, strings and booleans are refused)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not np.isfinite(value) or value <= 0:
        raise ProblemSpecError(f"Settings: `{attribute.name}` = {value!r} must be a finite number > 0")


def _integer_at_least(low: int):
    def check(instance, attribute, value):
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < low:
            raise ProblemSpecError(f"Settings: `{attribute.name}` = {value!r} must be an integer >= {low}")
    return check


def _boolean(instance, attribute, value):
    if not isinstance(value, (bool, np.bool_)):
        raise ProblemSpecError(f"Settings: `{attribute.name}` = {value!r} must be True or False")


def _as_tuple(value):
    try:
        return tuple(value)
    except TypeError:
        raise ProblemSpecError(f"`directions` must be a tuple of +1/-1, got {value!r}") from None


@frozen(kw_only=True)
class Settings:
    """Options of a continuation run.

    Parameters
    ----------
    h0, hmin, hmax : float
        Initial, minimal and maximal arclength step ``ds``.
    max_steps : int
        Maximal number of steps in each direction.
    directions : tuple of int
        ``(1, -1)`` runs both ways from the start point, ``(1,)`` or ``(-1,)`` one way;
        ``+1`` increases the first active parameter (or follows ``start_tangent``).
    newton_tol : float
        Corrector tolerance on the Newton update.
    max_newton : int
        Corrector iterations per step.
    max_angle : float
        Largest accepted angle (radians) between consecutive tangents.
    event_tol : float
        Arclength tolerance of event location.
    detect_bp : bool
        Locate branch points (sign of ``det [H_U; t^T]``).
    close_loops : bool
        End the run when the curve returns to its start point.
    krylov_rtol : float
        Relative residual of the GMRES solves of matrix-free problems (corrector and tangent).
    max_krylov : int
        Jacobian-vector products allowed per GMRES solve.
    guard_folds : bool
        Refuse (halve) a step across which the first active parameter probably turns twice:
        two folds inside one step leave no sign change of any fold test, and the pair would
        be lost.  The check (:func:`turns_twice`) is the cubic Hermite interpolant of that
        parameter through the step's ends and tangents, whose slope changes sign twice.
    """

    h0: float = field(default=1e-2, validator=_positive)
    hmin: float = field(default=1e-8, validator=_positive)
    hmax: float = field(default=1e-1, validator=_positive)
    max_steps: int = field(default=500, validator=_integer_at_least(0))
    directions: tuple = field(default=(1, -1), converter=_as_tuple)
    newton_tol: float = field(default=1e-10, validator=_positive)
    max_newton: int = field(default=10, validator=_integer_at_least(1))
    max_angle: float = field(default=0.3, validator=_positive)
    event_tol: float = field(default=1e-9, validator=_positive)
    detect_bp: bool = field(default=False, validator=_boolean)
    close_loops: bool = field(default=True, validator=_boolean)
    krylov_rtol: float = field(default=1e-8, validator=_positive)
    max_krylov: int = field(default=60, validator=_integer_at_least(1))
    guard_folds: bool = field(default=True, validator=_boolean)

    def __attrs_post_init__(self):
        if not self.hmin <= self.h0 <= self.hmax:
            raise ProblemSpecError(
                f"step sizes must satisfy hmin <= h0 <= hmax; got hmin={self.hmin}, "
                f"h0={self.h0}, hmax={self.hmax}"
            )
        if not self.directions or any(d not in (1, -1) for d in self.directions):
            raise ProblemSpecError(f"`directions` must be a tuple of +1/-1, got {self.directions}")


class ExtendedSystem:
    """The continuation system over ``U = (u, mu_active)`` for one problem."""

    def __init__(self, problem: Problem, active: tuple, values: Mapping[str, float], counters,
                 ordering: str = "COLAMD", krylov: tuple = (1e-8, 60)):
        self.problem = problem
        self.ordering = ordering
        self.krylov = krylov
        self.active = active
        self.names = problem.parameters
        self.values = np.array([values[n] for n in self.names], dtype=float)
        self.active_pos = np.array([self.names.index(a) for a in active], dtype=np.int64)
        self.counters = counters

    @property
    def dim(self) -> int:
        return self.problem.dim + len(self.active)

    def split(self, U):
        return U[: self.problem.dim], U[self.problem.dim :]

    def mu(self, U) -> np.ndarray:
        mu = self.values.copy()
        mu[self.active_pos] = U[self.problem.dim :]
        return mu

    def residual(self, U) -> np.ndarray:
        u, _ = self.split(U)
        return np.concatenate([self.problem.residual(u), self.problem.monitor_values(u) - self.mu(U)])

    def jacobian(self, U, res=None) -> sp.csr_array:
        u, _ = self.split(U)
        n_eq = self.problem.n_equations
        f_res = None if res is None else res[:n_eq]
        fu = self.problem.jacobian(u, f_res)
        gu = self.problem.monitor_jacobian(u)
        sel = sp.csr_array(
            (-np.ones(len(self.active)), (self.active_pos, np.arange(len(self.active)))),
            shape=(len(self.names), len(self.active)),
        )
        top = sp.hstack([fu, sp.csr_array((n_eq, len(self.active)))])
        return sp.csr_array(sp.vstack([top, sp.hstack([gu, sel])]))

    def bordered_jacobian(self, U, row, res=None) -> sp.csc_matrix:
        """``[[H_U], [row^T]]`` from COO triplets on the problem's cached pattern (no stacking)."""
        rows, cols, vals = self.bordered_triplets(U, row, res)
        shape = (self.problem.n_equations + len(self.names) + 1, U.size)
        return self.problem.assembly.csc(rows, cols, vals, shape)

    def bordered_triplets(self, U, row, res=None, skip=()):
        """COO triplets of ``[[H_U], [row^T]]`` without the rows of the zero functions in ``skip``.

        Rows keep their numbers in the full matrix (a problem's own linear solver assembles
        what it does not treat itself, :mod:`contcore.linear_solver`).
        """
        u, _ = self.split(U)
        problem = self.problem
        n_eq, n_par, dim = problem.n_equations, len(self.names), problem.dim
        if skip:
            parts, offset = [], 0
            for f in problem.zeros:
                if not any(f is g for g in skip):
                    f_res = None if res is None else res[offset : offset + f.dim]
                    parts.append(triplets((f,), u, f_res, row_offset=offset))
                offset += f.dim
            r1, c1, v1 = (np.concatenate([p[k] for p in parts]) if parts else np.zeros(0)
                          for k in range(3))
        else:
            r1, c1, v1 = triplets(problem.zeros, u, None if res is None else res[:n_eq])
        r2, c2, v2 = triplets(problem.monitors, u, None, row_offset=n_eq)
        n_act = len(self.active)
        r3 = n_eq + self.active_pos
        c3 = dim + np.arange(n_act)
        last = n_eq + n_par
        r4 = np.full(U.size, last)
        c4 = np.arange(U.size)
        rows = np.concatenate([r1, r2, r3, r4]).astype(np.int64)
        cols = np.concatenate([c1, c2, c3, c4]).astype(np.int64)
        vals = np.concatenate([v1, v2, -np.ones(n_act), row])
        return rows, cols, vals

    def bordered_solver(self, U, row, res=None):
        """Something with ``solve(rhs)`` for ``[[H_U], [row^T]]``: its sparse LU (``None`` if
        exactly singular), the problem's own solver (:mod:`contcore.linear_solver`) or, for a
        matrix-free problem, a preconditioned GMRES solver."""
        if self.problem.matrix_free:
            return BorderedKrylovSolver(self, U, row, res, *self.krylov)
        if self.problem.linear_solver is not None:
            self.counters.factorizations += 1
            return self.problem.linear_solver(self, U, row, res)
        return factorize(self.bordered_jacobian(U, row, res), self.counters, self.ordering)

    def params(self, U) -> dict:
        return dict(zip(self.names, self.problem.monitor_values(self.split(U)[0]).tolist()))


@frozen(kw_only=True)
class _Event:
    kind: str
    s: float
    U: np.ndarray
    tangent: np.ndarray
    located: bool
    source: str = ""


class Continuation:
    """A continuation run, usable as an iterator of accepted :class:`Point` objects.

    Parameters
    ----------
    problem : Problem
        What to continue; its ``u0`` is the start guess.
    active : sequence of str
        Active (free) continuation parameters.
    bounds : dict
        ``{name: (low, high)}``: the run ends with an ``EP`` point at a bound.
    uz : dict
        ``{name: values}``: ``UZ`` points where a parameter takes one of the values.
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
        tangent component ``d mu / ds`` changes sign, e.g. ``d eps / d Omega = 0`` on a
        two-parameter curve: isola births and simple bifurcations).
    """

    def __init__(self, problem, active, bounds=None, uz=None, settings=None, name="run",
                 parent=None, start_tangent=None, start_step=None, extrema=(), stop=None):
        self.settings = settings or Settings()
        self.name = name
        self.parent = tuple(parent) if parent is not None else None
        self.problem0 = problem
        self.active = tuple(active) if not isinstance(active, str) else (active,)
        self.bounds = {k: (float(v[0]), float(v[1])) for k, v in (bounds or {}).items()}
        self.uz = {k: tuple(float(x) for x in np.atleast_1d(v)) for k, v in (uz or {}).items()}
        self.stop = {k: tuple(float(x) for x in np.atleast_1d(v)) for k, v in (stop or {}).items()}
        self.start_tangent = None if start_tangent is None else np.asarray(start_tangent, float)
        self.start_step = start_step
        self.extrema = tuple(extrema)
        self.counters = WorkCounters()
        self._current = None  # (direction, system) of the sweep in progress
        self.ordering = "COLAMD"
        self.status = "running"
        self.ends: list = []  # how the run ended, one keyword per event (see END_STATUS)
        self.message = ""
        self._points = {d: [] for d in (1, -1)}
        self._specials: list = []
        self._label = 0
        self._check_problem()

    # -- set-up ------------------------------------------------------------------------
    def _check_problem(self):
        p = self.problem0
        names = p.parameters
        for a in self.active:
            if a not in names:
                raise ProblemSpecError(f"unknown active parameter {a!r}; the problem's parameters are {names}")
        for k in self.extrema:
            if k not in self.active:
                raise ProblemSpecError(f"`extrema` names {k!r}, which is not an active parameter {self.active}")
        for label, mapping in (("bounds", self.bounds), ("uz", self.uz), ("stop", self.stop)):
            for k in mapping:
                if k not in names:
                    raise ProblemSpecError(f"`{label}` names unknown parameter {k!r}; parameters are {names}")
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
            if not lo <= values[k] <= hi:
                raise ProblemSpecError(
                    f"start value {k} = {values[k]:.6g} lies outside the bounds ({lo}, {hi}); "
                    "widen the bounds, start elsewhere, or pass the values as `stop` (AUTO's "
                    "UZSTOP: the run ends where they are crossed, from either side)"
                )

    def _system(self, problem, values) -> ExtendedSystem:
        return ExtendedSystem(problem, self.active, values, self.counters, self.ordering,
                              (self.settings.krylov_rtol, self.settings.max_krylov))

    def _start(self):
        problem = self.problem0
        values = problem.parameter_values(problem.u0)
        U0 = np.concatenate([problem.u0, [values[a] for a in self.active]])
        if not problem.matrix_free and problem.linear_solver is None:
            probe = ExtendedSystem(problem, self.active, values, self.counters)
            self.ordering = sparsest_ordering(probe.bordered_jacobian(U0, np.ones(U0.size)))
        system = self._system(problem, values)
        if self.start_tangent is not None:
            if self.start_tangent.shape != U0.shape:
                raise ProblemSpecError(
                    f"`start_tangent` has length {self.start_tangent.size}, expected {U0.size} "
                    "(unknowns followed by active parameters)"
                )
            row = self.start_tangent / np.linalg.norm(self.start_tangent)
        else:
            row = np.zeros_like(U0)
            row[problem.dim] = 1.0
        res = bordered_newton(system, U0, row, row @ U0, self.counters,
                              tol=self.settings.newton_tol, max_iter=max(self.settings.max_newton, 20))
        if not res.converged and self.start_tangent is None:
            # the start lies at (or just past) a fold of the first active parameter, where
            # its hyperplane is tangent to the curve or misses it: any hyperplane through
            # U0 that the curve crosses transversally fixes the point as well
            row = _generic_row(U0.size)
            res = bordered_newton(system, U0, row, row @ U0, self.counters,
                                  tol=self.settings.newton_tol, max_iter=max(self.settings.max_newton, 20))
        if not res.converged:
            raise StartPointError(
                f"the start point of run {self.name!r} did not converge ({res.message}); "
                f"residual norms {', '.join(f'{h:.2e}' for h in res.history)}. Improve the initial "
                "guess or check the equations",
                history=res.history,
            )
        U = res.x
        tangent = self._tangent(system, U, row, strict=False)
        if tangent is None:
            tangent = self._tangent(system, U, _generic_row(U.size))
        if self.start_tangent is None and tangent[problem.dim] < 0:
            tangent = -tangent
        if self.start_tangent is not None and tangent @ row < 0:
            tangent = -tangent
        return system, U, tangent

    def _tangent(self, system, U, row, strict=True):
        """Unit null vector of ``H_U`` with ``row . t = 1`` (then normalised).

        At an exactly singular point (a located branch point) ``None`` is returned unless
        ``strict``, in which case the start point is reported as not regular.
        """
        self.counters.jacobians += 1
        lu = system.bordered_solver(U, row)
        if lu is None:
            if not strict:
                return None
            raise StartPointError(
                f"run {self.name!r}: the Jacobian at the start point has a null space of "
                "dimension > 1 (a branch point?); start elsewhere or use "
                "contcore.switching.switch_at_branch_point"
            )
        return _unit_null_vector(lu, U.size)

    # -- bookkeeping --------------------------------------------------------------------
    def _record(self, direction, system, U, tangent, step, tests, columns, arclength):
        point = Point(index=len(self._points[direction]), u=U[: system.problem.dim], tangent=tangent,
                      params=system.params(U), columns=columns, direction=direction,
                      arclength=arclength, step=step, tests=tests)
        self._points[direction].append(point)
        return point

    def _label_point(self, kind, point, system):
        self._label += 1
        sp_ = SpecialPoint(label=self._label, kind=str(kind), index=point.index, u=point.u,
                           tangent=point.tangent, params=point.params, columns=point.columns,
                           metadata=dict(system.problem.metadata), direction=point.direction,
                           step=point.step)
        self._specials.append(sp_)
        log.info("run %s: %s%d at %s", self.name, kind, self._label, point.params)
        return sp_

    def _located_before(self, kind, u) -> bool:
        """Whether the last label of type ``kind`` lies at ``u`` already (to ``REPEAT_TOL``).

        Two test functions with a common zero (the determinant test and a plugin's BP test)
        locate one point twice on a step, and a run crawling at ``hmin`` past a singular
        point sees a tangent component flip sign on every step: the point is labelled once.
        """
        for sp_ in reversed(self._specials):
            if sp_.kind != kind:
                continue
            if sp_.u.shape != u.shape:
                return False
            scale = 1.0 + float(np.linalg.norm(u))
            return float(np.linalg.norm(sp_.u - u)) <= REPEAT_TOL * scale
        return False

    def _evaluate_tests(self, problem, u):
        results = problem.test_results(u)
        values = np.concatenate([r.values for r in results]) if results else np.zeros(0)
        columns = {}
        for r in results:
            columns.update(r.columns)
        return values, columns

    # -- the iterator ---------------------------------------------------------------------
    def __iter__(self):
        try:
            yield from self._iterate()
        except Exception as exc:
            # an error in a test function, monitor, adapter or vector field ends the run as
            # failed (never "ok"), its accepted points kept; the caller sees the exception
            self.error(exc)
            raise
        self.status = _status(self.ends)

    def _iterate(self):
        system0, U0, t0 = self._start()
        problem0 = system0.problem.updated(U0[: system0.problem.dim])
        system0 = self._system(problem0, system0.params(U0))
        tests0, columns0 = self._evaluate_tests(problem0, U0[: problem0.dim])
        bp0 = self._bp_sign(system0, U0, t0)
        start = self._record(1, system0, U0, t0, 0.0, tests0, columns0, 0.0)
        self._label_point(PointType.EP, start, system0)
        self._current = (1, system0)
        yield start
        closed = False
        for direction in self.settings.directions:
            if closed:
                break
            # the bordered determinant is linear in its last row: reversing the tangent flips it
            closed = yield from self._sweep(direction, system0, U0, direction * t0, tests0, direction * bp0)

    def _sweep(self, direction, system, U, tangent, tests, bp_sign):
        s = self.settings
        self._current = (direction, system)
        h = self.start_step or s.h0
        arclength = 0.0
        U_start, t_start = U.copy(), tangent.copy()
        for step in range(1, s.max_steps + 1):
            try:
                system, U, tangent = self._adapt(system, U, tangent, step)
            except ConvergenceError as exc:
                return self._fail(direction, system, U, tangent, h, f"adaptation failed: {exc}")
            accepted = None
            while accepted is None:
                U_pred = U + h * tangent
                res = bordered_newton(system, U_pred, tangent, tangent @ U + h, self.counters,
                                      tol=s.newton_tol, max_iter=s.max_newton)
                if res.converged:
                    # the last corrector factorisation is within newton_tol of the solution
                    t_new = _unit_null_vector(res.lu, res.x.size)
                    if t_new @ tangent < 0:
                        t_new = -t_new
                    angle = float(np.arccos(np.clip(t_new @ tangent, -1.0, 1.0)))
                    hidden_folds = s.guard_folds and turns_twice(U, tangent, res.x, t_new, system.problem.dim)
                    if (angle <= s.max_angle and not hidden_folds) or h <= s.hmin:
                        accepted = (res, t_new)
                        break
                    reason = (f"angle between tangents {angle:.3f} > max_angle" if angle > s.max_angle
                              else "the first active parameter turns twice inside the step")
                else:
                    reason = res.message
                if h <= s.hmin:
                    return self._fail(direction, system, U, tangent, h, reason)
                h = max(0.5 * h, s.hmin)
            res, t_new = accepted
            U_new = res.x
            u_new = U_new[: system.problem.dim]
            tests_new, columns_new = self._evaluate_tests(system.problem, u_new)
            bp_new = self._bp_sign(system, U_new, t_new)
            events = self._events(system, U, tangent, U_new, t_new, tests, tests_new, bp_sign, bp_new)
            arc0 = arclength
            stop = None
            on_step = {}
            for ev in events:
                tests_ev, columns_ev = self._evaluate_tests(system.problem, ev.U[: system.problem.dim])
                if ev.kind == PointType.EP.value and ev.s == 0.0:  # the start point is on a bound
                    self._label_point(PointType.EP, self._last_point(direction), system)
                    stop = "the run leaves the parameter bounds at its start point"
                    self.ends.append("bound")
                    break
                if ev.kind == PointType.EP.value:
                    pt = self._record(direction, system, ev.U, ev.tangent, h, tests_ev, columns_ev, arc0 + ev.s)
                    self._label_point(PointType.EP, pt, system)
                    stop = (f"{ev.source} at {pt.params}" if ev.source
                            else f"parameter bound reached at {pt.params}")
                    self.ends.append("terminal-event" if ev.source else "bound")
                    break
                cls = self._classify(system, ev)
                if cls is not None:
                    cls = str(cls)
                    # one zero located twice on this step, once only roughly (a corrector
                    # near a branch point is ill-conditioned), or already labelled
                    if (cls in on_step and not (ev.located and on_step[cls])) \
                            or self._located_before(cls, ev.U[: system.problem.dim]):
                        continue
                    on_step[cls] = ev.located
                pt = self._record(direction, system, ev.U, ev.tangent, h, tests_ev, columns_ev, arc0 + ev.s)
                if cls is not None:
                    self._label_point(cls, pt, system)
                yield pt
            if stop:
                self.message = self._join(f"direction {direction:+d}: {stop}")
                return False
            arclength += float(tangent @ (U_new - U))
            pt = self._record(direction, system, U_new, t_new, h, tests_new, columns_new, arclength)
            problem = system.problem.updated(u_new)
            system = self._system(problem, system.params(U_new))
            self._current = (direction, system)
            yield pt
            if s.close_loops and step >= 3 and self._closes(U, U_new, U_start, t_start, h):
                self._label_point(PointType.EP, pt, system)
                self.message = self._join("closed loop: the curve returned to its start point")
                self.ends.append("closed-loop")
                return True
            U, tangent, tests, bp_sign = U_new, t_new, tests_new, bp_new
            h = self._next_step(h, res.iterations)
        last = self._points[direction][-1]
        self._label_point(PointType.EP, last, system)
        self.message = self._join(f"maximum number of steps ({s.max_steps}) reached in direction {direction:+d}")
        self.ends.append("max-steps")
        return False

    def _adapt(self, system, U, tangent, step):
        problem = system.problem
        for adapter in problem.adapters:
            if step % adapter.every:
                continue
            u, mu = system.split(U)
            t_u, t_mu = tangent[: problem.dim], tangent[problem.dim :]
            out = adapter.fn(problem, u, t_u)
            if out is None:
                continue
            problem, u, t_u = out
            new = self._system(problem, system.params(U))
            U = np.concatenate([u, mu])
            tangent = np.concatenate([t_u, t_mu])
            tangent = tangent / np.linalg.norm(tangent)
            return new, U, tangent
        return system, U, tangent

    def _next_step(self, h, iterations):
        s = self.settings
        factor = 1.6 if iterations <= 2 else 1.2 if iterations == 3 else 1.0 if iterations <= 5 else 0.6
        return float(np.clip(h * factor, s.hmin, s.hmax))

    def _closes(self, U_prev, U_new, U_start, t_start, h):
        if U_new.shape != U_start.shape or U_prev.shape != U_start.shape:
            return False
        seg = U_new - U_prev
        lam = np.clip((U_start - U_prev) @ seg / max(seg @ seg, 1e-300), 0.0, 1.0)
        dist = np.linalg.norm(U_prev + lam * seg - U_start)
        return dist < 0.25 * h and lam < 1.0 and (seg @ t_start) > 0

    def _last_point(self, direction):
        return self._points[direction][-1] if self._points[direction] else self._points[1][0]

    def _fail(self, direction, system, U, tangent, h, reason):
        last = self._last_point(direction)
        self._label_point(PointType.MX, last, system)
        self.status = "failed"
        self.ends.append("adaptation" if reason.startswith("adaptation") else "corrector")
        what = (f"corrector failed in direction {direction:+d} at step size {h:.2e} <= hmin ({reason})"
                if not reason.startswith("adaptation") else f"direction {direction:+d}: {reason}")
        self.message = self._join(f"{what} near {last.params}")
        log.warning("run %s: %s", self.name, self.message)
        return False

    def _join(self, text):
        return text if not self.message else self.message + "; " + text

    def _bp_sign(self, system, U, tangent):
        if not self.settings.detect_bp:
            return 0
        lu = factorize(system.bordered_jacobian(U, tangent), self.counters, system.ordering)
        self.counters.jacobians += 1
        return 0 if lu is None else determinant_sign(lu)

    # -- events -----------------------------------------------------------------------
    def _events(self, system, U0, t0, U1, t1, tests0, tests1, bp0, bp1):
        """Every event on the step from ``U0`` to ``U1``, located and sorted by arclength."""
        s_end = float(t0 @ (U1 - U0))
        found = []
        names = system.names
        params0, params1 = system.params(U0), system.params(U1)
        for k, (lo, hi) in self.bounds.items():
            if not lo <= params1[k] <= hi and params0[k] in (lo, hi):
                found.append(_Event(kind=PointType.EP.value, s=0.0, U=U0, tangent=t0, located=True))
                continue
            for bound in (lo, hi):
                if (params0[k] - bound) * (params1[k] - bound) < 0 or (params1[k] == bound != params0[k]):
                    j = names.index(k)
                    g = lambda U, j=j, b=bound: system.problem.monitor_values(system.split(U)[0])[j] - b
                    found.append(self._locate(system, U0, t0, s_end, g, PointType.EP.value))
        for kind, values in ((PointType.UZ.value, self.uz), (PointType.EP.value, self.stop)):
            for k, vals in values.items():
                j = names.index(k)
                for val in vals:
                    if (params0[k] - val) * (params1[k] - val) < 0:
                        g = lambda U, j=j, v=val: system.problem.monitor_values(system.split(U)[0])[j] - v
                        ev = self._locate(system, U0, t0, s_end, g, kind)
                        found.append(ev if kind == PointType.UZ.value
                                     else attrs.evolve(ev, source=f"stop value {k} = {val:g}"))
        sources = [t.name for t in system.problem.tests for _ in t.events]
        for j, kind in enumerate(system.problem.events):
            a, b = tests0[j], tests1[j]
            if np.isfinite(a) and np.isfinite(b) and a * b < 0:
                g = lambda U, j=j: self._evaluate_tests(system.problem, system.split(U)[0])[0][j]
                ev = self._locate(system, U0, t0, s_end, g, kind, ga=a, gb=b)
                found.append(attrs.evolve(ev, source=f"terminal event of test {sources[j]!r}")
                             if kind == PointType.EP.value else ev)
        for k in self.extrema:
            j = system.problem.dim + self.active.index(k)
            # where the parameter moves by less than the corrector's tolerance over the step
            # (a crawl at hmin past a singular point), the sign of d mu / ds is noise
            moved = max(abs(t0[j]), abs(t1[j])) * abs(s_end)
            resolved = moved > self.settings.newton_tol * (1.0 + abs(params1[k]))
            if t0[j] * t1[j] < 0 and resolved:
                g = lambda U, j=j: self._tangent(system, U, t0)[j]
                found.append(self._locate(system, U0, t0, s_end, g, PointType.EX.value, ga=t0[j], gb=t1[j]))
        if bp0 and bp1 and bp0 != bp1:
            g = lambda U: float(self._bp_sign(system, U, t0))
            found.append(self._locate(system, U0, t0, s_end, g, PointType.BP.value, ga=bp0, gb=bp1))
        found = [self._along_step(ev, t0, t1, s_end) for ev in found]
        found.sort(key=lambda ev: ev.s)
        return found

    def _along_step(self, ev, t0, t1, s_end):
        """The event with a tangent of the curve being followed.

        At a branch point ``[H_U; t0^T]`` is singular with the *other* branch's direction
        as its null vector, so the tangent solved there points along the crossing branch.
        The curve's own tangent at the event is close to the tangents at the step's ends
        (the step was accepted with their angle below ``max_angle``); when the solved one is
        not, their interpolation is recorded instead (branch switching relies on it).
        """
        theta = ev.s / s_end if s_end else 0.0
        ref = (1.0 - theta) * t0 + theta * t1
        ref = ref / np.linalg.norm(ref)
        if float(ev.tangent @ ref) >= np.cos(self.settings.max_angle):
            return ev
        return attrs.evolve(ev, tangent=ref)

    def _point_at(self, system, U0, t0, s):
        res = bordered_newton(system, U0 + s * t0, t0, t0 @ U0 + s, self.counters,
                              tol=self.settings.newton_tol, max_iter=self.settings.max_newton)
        return res.x if res.converged else None

    def _locate(self, system, U0, t0, s_end, g, kind, ga=None, gb=None):
        """Illinois (modified regula falsi) on the arclength ``s`` of the step."""
        a, b = 0.0, s_end
        ga = g(U0) if ga is None else ga
        U1 = self._point_at(system, U0, t0, s_end)
        gb = g(U1) if gb is None else gb
        Ua, Ub = U0, U1
        side = 0
        for _ in range(60):
            if abs(b - a) <= self.settings.event_tol * (1 + abs(s_end)):
                break
            c = b - gb * (b - a) / (gb - ga) if gb != ga else 0.5 * (a + b)
            if not min(a, b) < c < max(a, b):
                c = 0.5 * (a + b)
            Uc = self._point_at(system, U0, t0, c)
            if Uc is None:  # exactly singular at c (e.g. a branch point): bisect instead
                c = 0.5 * (a + b) if c != 0.5 * (a + b) else a + 0.25 * (b - a)
                Uc = self._point_at(system, U0, t0, c)
            if Uc is None:
                break
            gc = g(Uc)
            if gc == 0:
                a = b = c
                Ua = Ub = Uc
                break
            if gc * gb < 0:
                a, ga, Ua = b, gb, Ub
                side = 0
            else:
                ga = ga * 0.5 if side == 1 else ga
                side = 1
            b, gb, Ub = c, gc, Uc
        located = abs(b - a) <= 10 * self.settings.event_tol * (1 + abs(s_end))
        U = Ub if abs(gb) <= abs(ga) else Ua
        s = b if U is Ub else a
        tangent = self._tangent(system, U, t0, strict=False)
        if tangent is None:  # exactly at a branch point: the step's secant is the limit tangent
            secant = U1 - U0 if U1 is not None else t0
            tangent = secant / np.linalg.norm(secant)
        if tangent @ t0 < 0:
            tangent = -tangent
        return _Event(kind=kind, s=float(s), U=U, tangent=tangent, located=bool(located))

    def _classify(self, system, ev):
        if ev.kind in (PointType.UZ.value, PointType.BP.value, PointType.EX.value):
            return ev.kind
        u = ev.U[: system.problem.dim]
        for test in system.problem.tests:
            if ev.kind in test.events and test.classify is not None:
                return test.classify(u[test.idx], test.data, ev.kind)
        return ev.kind

    # -- results ----------------------------------------------------------------------
    def points(self) -> list:
        """Accepted points ordered along the curve.

        A run in both directions: the backward sweep reversed, then the start and the
        forward sweep.  A run in direction ``-1`` only: the start, then the points in the
        order they were computed (AUTO's order; ``columns[-1]`` is where the run ended).
        """
        if 1 not in self.settings.directions:
            return self._points[1] + self._points[-1]
        return self._points[-1][::-1] + self._points[1]

    def branch(self) -> Branch:
        """The run's :class:`Branch` so far (also after an interruption)."""
        n_back, n_forward = len(self._points[-1]), len(self._points[1])
        ordered = self.points()
        backward_only = 1 not in self.settings.directions

        def position(sp_):
            if backward_only:
                return n_forward + sp_.index if sp_.direction == -1 else sp_.index
            return n_back - 1 - sp_.index if sp_.direction == -1 else n_back + sp_.index

        specials = tuple(
            SpecialPoint(label=sp_.label, kind=sp_.kind, index=position(sp_), u=sp_.u,
                         tangent=sp_.tangent, params=sp_.params, columns=sp_.columns,
                         metadata=sp_.metadata, direction=sp_.direction, step=sp_.step)
            for sp_ in self._specials
        )
        return Branch(name=self.name, problem=self.problem0.name, active=self.active,
                      columns=point_columns(ordered), solutions=tuple(p.u for p in ordered),
                      special_points=specials, status=self.status,
                      message=self.message or "finished", parent=self.parent,
                      settings=self.settings_record(), ends=tuple(self.ends))

    def settings_record(self) -> dict:
        """The settings as saved in a manifest: fields, bounds, uz and the work counters."""
        return _settings_dict(self)

    def interrupted(self, reason: str, signal: str = "SIGINT") -> None:
        """Mark the run as stopped by ``signal`` (``"SIGINT"``, ``"SIGTERM"``) and label its
        last accepted point (EP) for resuming."""
        self.ends.append(signal)
        self.status = _status(self.ends)
        self.message = self._join(reason)
        self._label_last()

    def error(self, exc: BaseException) -> None:
        """Mark the run as failed by the exception ``exc`` (user code, storage) and label its
        last accepted point (MX) so that it can be resumed from there."""
        self.ends.append("error")
        self.status = "failed"
        self.message = self._join(f"stopped by {type(exc).__name__}: {exc}")
        self._label_last(PointType.MX)

    def _label_last(self, kind=PointType.EP):
        if self._current is None:
            return
        direction, system = self._current
        last = self._last_point(direction)
        if not self._specials or self._specials[-1].index != last.index \
                or self._specials[-1].direction != last.direction:
            self._label_point(kind, last, system)


#: run status from the keywords of :attr:`Continuation.ends`: any failure makes it "failed",
#: else a run cut short (step limit, signal) is "stopped"; bounds, terminal events and closed
#: loops end a run "ok"
END_STATUS = {"bound": "ok", "terminal-event": "ok", "closed-loop": "ok", "max-steps": "stopped",
              "SIGINT": "stopped", "SIGTERM": "stopped", "corrector": "failed",
              "adaptation": "failed", "error": "failed"}


def _status(ends) -> str:
    found = {END_STATUS[e] for e in ends}
    return next((s for s in ("failed", "stopped") if s in found), "ok")

def point_columns(points) -> dict:
    """Per-point columns of ``points`` (in that order): parameters, signed ``arclength``,
    ``direction``, ``step`` and the test columns (ragged vectors padded with NaN)."""
    columns = {}
    if points:
        for name in points[0].params:
            columns[name] = np.array([p.params[name] for p in points])
        columns["arclength"] = np.array([p.direction * p.arclength for p in points])
        columns["direction"] = np.array([p.direction for p in points])
        columns["step"] = np.array([p.step for p in points])
        columns.update(stack_columns([dict(p.columns) for p in points]))
    return columns


def turns_twice(U0, t0, U1, t1, j: int) -> bool:
    r"""Whether component ``j`` probably has two turning points between two curve points.

    With the chord length ``h = ||U1 - U0||`` and ``tau = s / h``, the cubic Hermite
    interpolant of ``U_j`` through the ends and their unit tangents has the slope

    .. math:: g(\tau) = d_0 + (6m - 4d_0 - 2d_1)\tau + 3(d_0 + d_1 - 2m)\tau^2,
              \qquad d_k = t_{k,j}, \quad m = (U_{1,j} - U_{0,j}) / h .

    If ``d_0, d_1`` have the same sign (no single fold, which the tests see) but ``g`` takes
    the other sign at its extremum inside ``(0, 1)``, the step probably holds a pair of folds:
    for ``d_0 = d_1 = d`` that is a net change ``m < d / 3``, a third of what the tangents
    predict.  Halving such steps costs a few steps near a fold pair; far from one ``m ~ d``.
    """
    d0, d1 = float(t0[j]), float(t1[j])
    h = float(np.linalg.norm(U1 - U0))
    if h == 0.0 or d0 * d1 <= 0.0:
        return False
    m = (float(U1[j]) - float(U0[j])) / h
    b = 6.0 * m - 4.0 * d0 - 2.0 * d1
    c = 3.0 * (d0 + d1 - 2.0 * m)
    if c == 0.0:
        return False
    tau = -b / (2.0 * c)
    return 0.0 < tau < 1.0 and (d0 + b * tau + c * tau * tau) * d0 < 0.0


def _generic_row(size: int) -> np.ndarray:
    """A fixed pseudo-random unit row: transversal to any given curve with probability one."""
    row = np.random.default_rng(12345).standard_normal(size)
    return row / np.linalg.norm(row)


def _unit_null_vector(lu, size: int) -> np.ndarray:
    """Solve ``[H_U; row^T] t = e_last`` with a factorised bordered matrix; normalise."""
    rhs = np.zeros(size)
    rhs[-1] = 1.0
    t = lu.solve(rhs)
    return t / np.linalg.norm(t)


def _settings_dict(run: Continuation) -> dict:
    d = asdict(run.settings)
    d["directions"] = list(d["directions"])
    d["bounds"] = {k: list(v) for k, v in run.bounds.items()}
    d["uz"] = {k: list(v) for k, v in run.uz.items()}
    d["stop"] = {k: list(v) for k, v in run.stop.items()}
    d["work"] = run.counters.as_dict()
    return d


def continuation(problem, active, **kwargs) -> Branch:
    """Run a continuation to its end and return the :class:`Branch` (see :class:`Continuation`)."""
    run = Continuation(problem, active, **kwargs)
    for _ in run:
        pass
    return run.branch()
