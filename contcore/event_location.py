"""Events on an accepted step of the atlas, located by the Illinois method in arclength.

On the step from ``U0`` (tangent ``t0``) to ``U1`` every *event function* ``g`` whose sign
differs at the two ends has a zero inside; it is located on the arclength ``s`` of the step,
each trial point corrected back onto the curve on the hyperplane ``t0 . (U - U0) = s``.
Event functions are: a parameter minus a bound, a user value or a stop value (``EP``,
``UZ``); the test functions of the problem (``SN``, ``HB``, ``PD``, ... unless
``Settings.detect_tests`` is off, and terminal ``EP``); the tangent component ``d mu / ds``
of a parameter whose extrema are requested (``EX``); and the sign of the bordered
determinant (``BP``, ``Settings.detect_bp``).
"""

from __future__ import annotations

import attrs
import numpy as np
from attrs import frozen
from scipy.sparse.linalg import SuperLU

from contcore.dense_output import hermite
from contcore.newton import determinant_sign, factorize
from contcore.run_spec import on_bound
from contcore.special_points import PointType


@frozen(kw_only=True)
class Event:
    """A located event: its type, arclength on the step, point, tangent, whether it was
    located and to what width (``source`` names a terminal event's origin).

    ``width`` is the arclength width of the bracket the zero was left in (0 for an exact
    zero, the ends of a bound or a value crossing within the tolerance): the event's stated
    uncertainty along the curve.  ``located`` is true where that bracket is within ten event
    tolerances, or where it is resolved up to a zone in which the test has no value
    (:func:`past_unknown`): then ``width`` is about that zone's width.
    """

    kind: str
    s: float
    U: np.ndarray
    tangent: np.ndarray
    located: bool
    source: str = ""
    width: float = 0.0


def evaluate_tests(problem, u, outputs=True):
    """Test values and the point's columns (test columns and, with ``outputs``, the outputs)."""
    results = problem.test_results(u)
    values = np.concatenate([r.values for r in results]) if results else np.zeros(0)
    columns = {}
    for r in results:
        columns.update(r.columns)
    if outputs:
        columns.update(problem.output_values(u))
    return values, columns


def bp_sign(system, U, tangent, settings, counters, solver=None) -> int:
    """Sign of ``det [H_U; t^T]`` (0 when BP detection is off or the matrix is singular).

    ``solver``: a factorisation of ``A_r = [H_U; r^T]`` (any last row ``r``) whose solution of
    ``A_r y = e_last`` the unit tangent ``t = +-y / |y|`` was made from.  By Cramer's rule
    ``y = c / det A_r`` with ``c`` the cofactors of the last row, which do not depend on that
    row, so ``det [H_U; t^T] = t . c = (t . y) det A_r``: the sign comes without a second
    factorisation (a SuperLU factorisation or a problem solver with ``determinant_sign``,
    :mod:`contcore.linear_solver` point 8).
    """
    if not settings.detect_bp:
        return 0
    superlu = isinstance(solver, SuperLU)
    if superlu or hasattr(solver, "determinant_sign"):
        rhs = np.zeros(U.size)
        rhs[-1] = 1.0
        along = 1 if float(tangent @ solver.solve(rhs)) > 0 else -1
        return along * (determinant_sign(solver) if superlu else solver.determinant_sign())
    counters.jacobians += 1
    if getattr(system.problem.linear_solver, "determinant_signs", False):
        # the problem's own factorisation gives the sign (contcore.linear_solver, point 8)
        solver = system.bordered_solver(U, tangent)
        return 0 if solver is None else solver.determinant_sign()
    lu = factorize(system.bordered_jacobian(U, tangent), counters, system.ordering)
    return 0 if lu is None else determinant_sign(lu)


# chord steps of a trial point's corrector (contcore.newton.bordered_newton): only its solution
# is used, so it may finish on the factorisation of an iterate this close (relative)
TRIAL_REUSE = 1e-6


class EventLocator:
    """Finds and locates every event of one run's steps.

    Parameters
    ----------
    spec : RunSpec
        The run (bounds, user values, stop values, extrema, settings, corrector).
    counters : WorkCounters
        The run's counters.
    tangent : callable
        ``tangent(system, U, row, strict=True)``: the atlas's unit tangent at ``U``.
    """

    def __init__(self, spec, counters, tangent):
        self.spec = spec
        self.settings = spec.settings
        self.counters = counters
        self.tangent = tangent

    def on_step(self, system, U0, t0, U1, t1, tests0, tests1, bp0, bp1):
        """Every event on the step from ``U0`` to ``U1``, located and sorted by arclength."""
        spec = self.spec
        s_end = float(t0 @ (U1 - U0))
        found = []
        names = system.names
        params0, params1 = system.params(U0), system.params(U1)
        tol = spec.settings.event_tol
        for k, (lo, hi) in spec.bounds.items():
            if not lo <= params1[k] <= hi and (on_bound(params0[k], lo, tol) or on_bound(params0[k], hi, tol)):
                found.append(Event(kind=PointType.EP.value, s=0.0, U=U0, tangent=t0, located=True))
                continue
            for bound in (lo, hi):
                if on_bound(params0[k], bound, tol):
                    continue  # a start on the bound (to the event tolerance) going inside crosses nothing
                if (params0[k] - bound) * (params1[k] - bound) < 0 or (params1[k] == bound != params0[k]):
                    j = names.index(k)
                    g = lambda U, j=j, b=bound: system.problem.monitor_values(system.split(U)[0])[j] - b
                    found.append(self.locate(system, U0, t0, U1, None, s_end, g, PointType.EP.value))
        for k, vals in spec.uz.items():
            if k in names:
                j = names.index(k)
                value = lambda U, j=j: system.problem.monitor_values(system.split(U)[0])[j]
            else:  # an output (amplitude, norm) recorded by the problem
                value = lambda U, k=k: system.problem.output_values(system.split(U)[0])[k]
            v0, v1 = value(U0), value(U1)
            for val in vals:
                if (v0 - val) * (v1 - val) < 0:
                    g = lambda U, v=val, value=value: value(U) - v
                    found.append(self.locate(system, U0, t0, U1, None, s_end, g, PointType.UZ.value))
        for k, vals in spec.stop.items():
            j = names.index(k)
            for val in vals:
                if (params0[k] - val) * (params1[k] - val) < 0:
                    g = lambda U, j=j, v=val: system.problem.monitor_values(system.split(U)[0])[j] - v
                    ev = self.locate(system, U0, t0, U1, None, s_end, g, PointType.EP.value)
                    found.append(attrs.evolve(ev, source=f"stop value {k} = {val:g}"))
        sources = [t.name for t in system.problem.tests for _ in t.events]
        for j, kind in enumerate(system.problem.events):
            if not self.settings.detect_tests and kind != PointType.EP.value:
                continue
            a, b = tests0[j], tests1[j]
            if np.isfinite(a) and np.isfinite(b) and a * b < 0:
                g = lambda U, j=j: evaluate_tests(system.problem, system.split(U)[0], outputs=False)[0][j]
                ev = self.locate(system, U0, t0, U1, t1, s_end, g, kind, ga=a, gb=b)
                found.append(attrs.evolve(ev, source=f"terminal event of test {sources[j]!r}")
                             if kind == PointType.EP.value else ev)
        for k in spec.extrema:
            j = system.problem.dim + spec.active.index(k)
            # where the parameter moves by less than the corrector's tolerance over the step
            # (a crawl at hmin past a singular point), the sign of d mu / ds is noise
            moved = max(abs(t0[j]), abs(t1[j])) * abs(s_end)
            resolved = moved > self.settings.newton_tol * (1.0 + abs(params1[k]))
            if t0[j] * t1[j] < 0 and resolved:
                g = lambda U, j=j: self.tangent(system, U, t0)[j]
                found.append(self.locate(system, U0, t0, U1, t1, s_end, g, PointType.EX.value, ga=t0[j], gb=t1[j]))
        if bp0 and bp1 and bp0 != bp1:
            g = lambda U: float(bp_sign(system, U, t0, self.settings, self.counters))
            found.append(self.locate(system, U0, t0, U1, t1, s_end, g, PointType.BP.value, ga=bp0, gb=bp1))
        found = [self.along_step(ev, t0, t1, s_end) for ev in found]
        found.sort(key=lambda ev: ev.s)
        return found

    def along_step(self, ev, t0, t1, s_end):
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

    def point_at(self, system, U0, t0, s, guess=None):
        """The curve point on the hyperplane ``t0 . (U - U0) = s`` (``None`` if not found),
        corrected from ``guess`` (default the tangent's ``U0 + s t0``)."""
        res = self.spec.correct(system, U0 + s * t0 if guess is None else guess, t0, t0 @ U0 + s,
                                self.counters, reuse=TRIAL_REUSE)
        return res.x if res.converged else None

    def locate(self, system, U0, t0, U1, t1, s_end, g, kind, ga=None, gb=None) -> Event:
        """Illinois (modified regula falsi) on the arclength ``s`` of the step.

        With the end tangent ``t1`` every trial point is corrected from the step's cubic
        Hermite predictor (:func:`step_predictor`), ``O(s_end^4)`` from the curve instead of the
        tangent's ``O(s^2)``: the corrector starts close to its solution (the events of test
        functions, branch points and extrema).  ``t1 = None`` corrects from ``U0 + s t0``: the
        crossings of bounds, user and stop values, whose event function is a parameter or an
        output, nearly linear over the step, are located from it as before, to the same
        rounding (a run's end lands exactly on its bound where it did).

        ``U1`` is the step's accepted end, on ``t0 . (U - U0) = s_end`` by definition of
        ``s_end``: it brackets the event as it is (correcting it again from ``U0 + s_end t0``
        can fail where the step's corrector just converged, and the event would have no end).

        The bracket ``[a, b]`` always has finite values of opposite signs at its ends.  A
        trial point whose value is not finite (a test paused there, e.g. a Floquet test whose
        multipliers are not accurate enough near a fold of cycles, or not separated by their
        error bounds from the unit circle right at the zero) tells nothing of the side of the
        zero: it is kept as *unknown*.  While unknown points lie inside the bracket, the
        secant trial is taken where it falls in a gap between them and the bracket's ends
        (:func:`in_gap`: the zero predicted beside a zone, e.g. one away from it), and the
        next trial is chosen by :func:`past_unknown` where it falls in the zone (a search for
        the zone's edges); once a finite value drops the unknown points from the bracket the
        Illinois steps go on as before.
        Where the test is not finite around its zero the bracket cannot shrink below that
        zone: the search ends once both gaps between the zone and the bracket's ends are
        within the tolerance or within a fraction of the zone's width (:func:`past_unknown`),
        and the event is then located to the bracket's width, which it records
        (:attr:`Event.width`); a bracket that ends otherwise (the trials spent, a corrector
        failing) is located only if within ten tolerances, and returned unlocated else.
        """
        a, b = 0.0, s_end
        predict = (lambda s: U0 + s * t0) if t1 is None else step_predictor(U0, t0, U1, t1, s_end)
        ga = g(U0) if ga is None else ga
        gb = g(U1) if gb is None else gb
        Ua, Ub = U0, U1
        side = 0
        tol = self.settings.event_tol * (1 + abs(s_end))
        unknown = []  # arclengths inside the bracket where g is not finite
        resolved = False  # the bracket is resolved up to where the test has no value
        for _ in range(60):
            if abs(b - a) <= tol:
                break
            lo, hi = min(a, b), max(a, b)
            unknown = [u for u in unknown if lo < u < hi]
            c = b - gb * (b - a) / (gb - ga) if gb != ga else 0.5 * (a + b)
            if unknown and not in_gap(c, lo, hi, unknown, tol):
                c = past_unknown(lo, hi, unknown, tol)
                if c is None:
                    resolved = True
                    break
            elif not lo < c < hi:
                c = 0.5 * (a + b)
            Uc = self.point_at(system, U0, t0, c, predict(c))
            if Uc is None:  # exactly singular at c (e.g. a branch point): bisect instead
                c = 0.5 * (a + b) if c != 0.5 * (a + b) else a + 0.25 * (b - a)
                Uc = self.point_at(system, U0, t0, c, predict(c))
            if Uc is None:
                break
            gc = g(Uc)
            if not np.isfinite(gc):
                unknown.append(c)
                side = 0
                continue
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
        located = resolved or abs(b - a) <= 10 * tol
        U = Ub if abs(gb) <= abs(ga) else Ua
        s = b if U is Ub else a
        tangent = self.tangent(system, U, t0, strict=False)
        if tangent is None:  # exactly at a branch point: the step's secant is the limit tangent
            tangent = (U1 - U0) / np.linalg.norm(U1 - U0)
        if tangent @ t0 < 0:
            tangent = -tangent
        return Event(kind=kind, s=float(s), U=U, tangent=tangent, located=bool(located), width=float(abs(b - a)))

    @staticmethod
    def classify(system, ev):
        """The label of ``ev``: its kind, or what the problem's test makes of it (``None``: no
        label, the point is recorded only)."""
        if ev.kind in (PointType.UZ.value, PointType.BP.value, PointType.EX.value):
            return ev.kind
        u = ev.U[: system.problem.dim]
        for test in system.problem.tests:
            if ev.kind in test.events and test.classify is not None:
                return test.classify(u[test.idx], test.data, ev.kind)
        return ev.kind


#: an undecided zone up to this many event tolerances wide is probed at a distance of its own
#: width past its edges (wider ones at the geometric mean of its width and the gap)
NARROW_ZONE = 2.0

#: the bracket is resolved up to an undecided zone when both gaps between it and the bracket's
#: ends are within this fraction of the zone's width (or within the tolerance): the zero is
#: then known to within at most ``1 + 2 ZONE_RESOLUTION`` times the zone's width
ZONE_RESOLUTION = 0.25


def in_gap(c, lo, hi, unknown, tol) -> bool:
    """Whether ``c`` lies more than ``tol / 2`` inside one of the gaps between the bracket's
    ends ``lo``, ``hi`` and the span of the ``unknown`` trial points."""
    ul, uh = min(unknown), max(unknown)
    margin = 0.5 * tol
    return lo + margin < c < ul - margin or uh + margin < c < hi - margin


def past_unknown(lo, hi, unknown, tol):
    """The next trial of the bracket ``(lo, hi)`` with trial points ``unknown`` inside it where
    the event function has no value, or ``None`` when both gaps between them and the
    bracket's ends are within ``max(tol, ZONE_RESOLUTION * width)``, ``width`` the span of the
    unknown points (nothing left to learn that the zone does not hide).

    A test guarded by error bounds (Floquet multipliers that must be separated from the unit
    circle) has no value exactly around its zero, in a zone about as wide as its bounds: the
    secant steps aim at the zero and land in it.  Inside that zone the test cannot tell the
    zero's side, so the zero is known no better than the zone's width, however many trials
    are spent; and the zone need not be an interval (bounds that vary from trial to trial, as
    ARPACK's do, leave finite values and NaN alternating in it: the shell's second fold by
    shooting, issue 19, where bisecting toward such a zone down to the tolerance spent all
    60 trials).  So its edges are resolved only to a fraction of its width.

    The trial is past the edge of the unknown span on the side of the wider gap ``g``, at a
    distance ``d``, at most ``g / 2``.  While the span is at most :data:`NARROW_ZONE`
    tolerances wide, ``d`` is its width (``tol / 2`` for one point), doubling with every
    unknown trial: a zone narrower than ``tol`` costs two trials and leaves a bracket within
    ``tol``, one of a few tolerances a few more.  Past that width ``d = sqrt(width g)``, a
    bisection in the logarithm of the distance: whether the zone's true edge is near its
    known span or near the bracket's end, about ``log2 log2 (g / width)`` trials find it
    (a plain bisection of the gap takes ``log2 (g / width)``, 20-odd trials of a march and a
    spectrum each on the shell).  A finite value past the zone's far side (a zone away from
    the zero) drops the unknown points from the bracket, and the secant steps resume.
    """
    ul, uh = min(unknown), max(unknown)
    gaps = (ul - lo, hi - uh)
    width = uh - ul
    if max(gaps) <= max(tol, ZONE_RESOLUTION * width):
        return None
    gap = max(gaps)
    d = max(0.5 * tol, width) if width <= NARROW_ZONE * tol else np.sqrt(width * gap)
    d = min(d, 0.5 * gap)
    return uh + d if gaps[1] >= gaps[0] else ul - d


def step_predictor(U0, t0, U1, t1, s_end):
    r"""``s -> U(s)``: the cubic Hermite interpolant of a step on its hyperplanes.

    With ``sigma = t0 . (U - U0)`` (the step's arclength coordinate, ``s_end`` at ``U1``) the
    curve is ``U(sigma)`` with ``U'(0) = t0`` and ``U'(s_end) = t1 / (t0 . t1)``; the cubic
    Hermite interpolant of these end values and slopes is ``O(s_end^4)`` from the curve (de
    Boor, *A Practical Guide to Splines*, ch. IV) and lies on the hyperplane ``t0 . (U - U0) = s``
    exactly (``sigma`` itself is interpolated without error).  Where the tangents turn by more
    than 60 degrees over the step (accepted at ``hmin``) the straight ``U0 + s t0`` is used.
    """
    along = float(t0 @ t1)
    if along <= 0.5 or s_end == 0.0:
        return lambda s: U0 + s * t0
    m1 = t1 / along

    return lambda s: hermite(U0, t0, U1, m1, s_end, s / s_end)
