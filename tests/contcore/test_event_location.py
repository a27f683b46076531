"""Event location inside an accepted step (contcore/event_location.py)."""

import attrs
import numpy as np
import pytest

from contcore.atlas import Continuation
from contcore.event_location import EventLocator
from contcore.settings import Settings
from contcore_model.vector_field import VectorField
from contcore_po import periodic_orbit


def _vdp(x, p):
    return np.array([x[1], p[0] * (1 - x[0] ** 2) * x[1] - x[0]])


def test_an_event_keeps_the_steps_ends_where_the_corrector_fails_inside_the_step():
    """Beam ``tinf`` (issue 20): a test changed sign over a collocation step, the corrector
    failed to re-converge inside it, and the locator asked the condensed solver for a tangent
    at no point (``'NoneType' object has no attribute 'size'``).  The step's accepted end
    brackets the event whatever the corrector does inside; the event is kept there, unlocated."""
    t = np.linspace(0.0, 2 * np.pi, 50)
    problem = periodic_orbit(VectorField(dim=2, parameters=("mu",), f=_vdp), t,
                             2 * np.stack([np.cos(t), -np.sin(t)]), [1.0], ntst=10, ncol=4)
    assert problem.linear_solver is not None  # the condensed collocation solver
    run = Continuation(problem, ("mu", "T"), settings=Settings(h0=0.05))
    system, U0, t0 = run._start()
    h = 0.05
    step = run.spec.correct(system, U0 + h * t0, t0, t0 @ U0 + h, run.state.counters)
    assert step.converged
    U1 = step.x
    t1 = system.tangent(U1, t0)
    # a corrector that cannot converge anywhere inside the step (one iteration, no tolerance)
    failing = attrs.evolve(run.spec, settings=attrs.evolve(run.spec.settings, newton_tol=1e-300, max_newton=1))
    locator = EventLocator(failing, run.state.counters, run._tangent)
    n = len(problem.events)
    tests0, tests1 = np.ones(n), np.ones(n)
    tests1[0] = -0.5  # the first test changes sign; |g| is smaller at the step's end
    (event,) = locator.on_step(system, U0, t0, U1, t1, tests0, tests1, 0, 0)
    assert not event.located
    np.testing.assert_array_equal(event.U, U1)
    assert abs(np.linalg.norm(event.tangent) - 1.0) < 1e-12
    assert event.tangent @ t1 > 0.99


def _bordered_case():
    """A small problem without structure (sparse LU) and a point off its branch points."""
    from contcore.extended_system import ExtendedSystem
    from contcore.newton import WorkCounters
    from contcore.problem import ProblemBuilder

    b = ProblemBuilder(name="cubic")
    iu = b.add_unknowns("u", [0.3, -0.2, 0.5])
    ip = b.add_unknowns("p", [0.7])
    b.add_zero("f", lambda v, d: np.array([v[0] ** 3 - v[3] * v[0] + v[1], v[1] - v[2] ** 2 * v[3],
                                           v[2] + v[0] * v[1] - v[3]]), np.concatenate([iu, ip]), dim=3)
    b.add_parameters(("p",), ip)
    problem = b.build()
    system = ExtendedSystem(problem, ("p",), problem.parameter_values(problem.u0), WorkCounters())
    return system, np.concatenate([problem.u0, [0.7]])


def test_bp_sign_from_the_tangents_factorisation_equals_a_fresh_one():
    # det [H; t^T] = (t . y) det [H; r^T] for y = [H; r^T]^{-1} e_last: any r, either orientation of t
    from contcore.event_location import bp_sign
    from contcore.newton import WorkCounters

    system, U = _bordered_case()
    settings = Settings(detect_bp=True)
    rng = np.random.default_rng(5)
    e_last = np.eye(U.size)[-1]
    seen = set()
    for _ in range(4):
        row = rng.standard_normal(U.size)
        lu = system.bordered_solver(U, row)
        y = lu.solve(e_last)
        for t in (y / np.linalg.norm(y), -y / np.linalg.norm(y)):
            fresh = bp_sign(system, U, t, settings, WorkCounters())
            assert bp_sign(system, U, t, settings, WorkCounters(), lu) == fresh
            seen.add(fresh)
    assert seen == {-1, 1}



def _paused(interval):
    """The SN test ``x``, paused (NaN) on ``interval[0] < x < interval[1]``: the way a Floquet
    test pauses where the multipliers are not accurate enough near a fold of cycles, but not
    at the zero itself (beam isola: a trivial-multiplier error of 0.059 > ``trivial_tol`` at
    the first trial point of the step over its fold)."""
    from contcore.problem import TestResult

    return lambda v, d: TestResult(values=np.array([np.nan if interval[0] < v[0] < interval[1] else v[0]]))


def _step_over_the_fold(make_fold, paused):
    """The one event of the step from ``x = 0.5`` to ``x = -0.4`` over the fold of
    ``p - x^2 = 0``, its test paused on ``paused``."""
    run = Continuation(make_fold(0.5, test=_paused(paused)), ("p",))
    system, U0, t0 = run._start()
    t0 = -t0  # towards the fold
    U1 = np.array([-0.4, 0.16, 0.16])  # (x, p, mu = p) on the curve past the fold
    t1 = system.tangent(U1, t0)
    (event,) = run._locator.on_step(system, U0, t0, U1, t1, np.array([0.5]), np.array([-0.4]), 0, 0)
    return event


def test_a_fold_is_located_past_trial_points_where_its_test_is_paused(make_fold):
    # the step from x = 0.5 to x = -0.4 over the fold: its first secant trial lands at
    # x = 0.17, where the test has no value. The old locator took that NaN for the sign of
    # the step's end, bisected down to the step's start and reported the SN at x = 0.5
    # (p = 0.25) as located
    event = _step_over_the_fold(make_fold, paused=(0.05, 0.3))
    assert event.kind == "SN" and event.located
    assert abs(event.U[0]) < 1e-8  # closed form: the fold is at x = 0, p = 0
    assert abs(event.U[1]) < 1e-15


def _s(make_fold, x):
    """The locator's arclength coordinate ``t0 . (U(x) - U0)`` of the curve point at ``x`` on
    the step of :func:`_step_over_the_fold`."""
    run = Continuation(make_fold(0.5), ("p",))
    _, U0, t0 = run._start()
    return float(-t0 @ (np.array([x, x * x, x * x]) - U0))


def test_a_fold_whose_test_is_paused_around_its_zero_is_located_to_that_zone(make_fold):
    # no finite value closer to the zero than |x| = 0.1: the bracket cannot shrink below
    # that, and the event states it: located to the zone, its width covering it
    event = _step_over_the_fold(make_fold, paused=(-0.1, 0.1))
    zone = _s(make_fold, -0.1) - _s(make_fold, 0.1)
    assert event.kind == "SN" and event.located
    assert abs(event.U[0]) >= 0.1
    assert zone <= event.width <= 1.5 * zone + 1e-8  # ZONE_RESOLUTION: both gaps within zone / 4


def _trials_over_the_fold(make_fold, half_width, noisy=False):
    """The event and the number of test evaluations of :func:`_step_over_the_fold` with the
    test paused on ``|x| < half_width`` (with ``noisy``, only at about two trials in three
    there, fixed by the digits of ``x``: finite values alternate with NaN inside the zone)."""
    from contcore.problem import TestResult

    calls = []

    def test(v, d):
        calls.append(v[0])
        paused = abs(v[0]) < half_width and (not noisy or int(abs(v[0]) * 1e15) % 3 != 0)
        return TestResult(values=np.array([np.nan if paused else v[0]]))

    run = Continuation(make_fold(0.5, test=test), ("p",))
    system, U0, t0 = run._start()
    t0 = -t0
    U1 = np.array([-0.4, 0.16, 0.16])
    t1 = system.tangent(U1, t0)
    n = len(calls)
    (event,) = run._locator.on_step(system, U0, t0, U1, t1, np.array([0.5]), np.array([-0.4]), 0, 0)
    return event, len(calls) - n


def test_a_fold_whose_test_is_undecided_a_few_tolerances_around_its_zero_is_located_in_a_few_more_trials(make_fold):
    # a Floquet test guarded by error bounds has no value where the multiplier is within its
    # bound of +1, i.e. right at the zero: the shell's first fold by shooting (issue 19), where
    # the old locator bisected toward that zone and spent 29 trials (a march and a spectrum
    # each) at a zone narrower than the tolerance, and all 60 at one of a few tolerances (here)
    _, plain = _trials_over_the_fold(make_fold, 0.0)
    event, trials = _trials_over_the_fold(make_fold, 3e-9)  # event_tol 1e-9 (x 1.9 for the step)
    assert event.kind == "SN" and event.located
    assert 3e-9 <= abs(event.U[0]) < 1e-8  # closed form: the zero at x = 0 is inside the zone
    assert trials <= plain + 4


@pytest.mark.parametrize("noisy", [False, True], ids=["zone", "noisy zone"])
def test_a_fold_whose_test_is_undecided_in_a_wide_zone_is_located_to_the_zone_in_a_few_trials(make_fold, noisy):
    # the shell's second fold by shooting (issue 19): around the zero the multiplier is within
    # its bound of the circle (or its spectrum does not converge) over hundreds of tolerances,
    # and where the bounds vary from trial to trial NaN and finite values alternate there.
    # The old search resolved the zone's edges to the tolerance: on this zone of about 600
    # tolerances it spent all 60 trials and left the event unlocated (19 on the noisy one)
    _, plain = _trials_over_the_fold(make_fold, 0.0)
    event, trials = _trials_over_the_fold(make_fold, 1e-6, noisy=noisy)
    zone = _s(make_fold, -1e-6) - _s(make_fold, 1e-6)
    assert event.kind == "SN" and event.located
    assert event.width <= 1.5 * zone + 1e-8  # both gaps within ZONE_RESOLUTION of the zone
    assert abs(event.U[0]) < 1e-6 + event.width  # the zero x = 0 lies inside the stated width
    assert trials <= plain + 10  # measured: 9 more (zone), 4 more (noisy zone)


def test_the_step_predictor_lies_on_the_hyperplanes_fourth_order_close_to_the_curve():
    # the unit circle U(theta) = (cos, sin) over a step of theta = h from (1, 0)
    from contcore.event_location import step_predictor

    errors = []
    for h in (0.2, 0.1):
        U0, t0 = np.array([1.0, 0.0]), np.array([0.0, 1.0])
        U1, t1 = np.array([np.cos(h), np.sin(h)]), np.array([-np.sin(h), np.cos(h)])
        s_end = float(t0 @ (U1 - U0))
        predict = step_predictor(U0, t0, U1, t1, s_end)
        s = 0.5 * s_end
        P = predict(s)
        assert t0 @ (P - U0) == pytest.approx(s, abs=1e-15)  # on the corrector's hyperplane
        on_curve = np.array([np.sqrt(1.0 - s * s), s])  # the curve's point on that hyperplane
        errors.append(float(np.linalg.norm(P - on_curve)))
        assert errors[-1] < 0.02 * float(np.linalg.norm(U0 + s * t0 - on_curve))  # the tangent's
    assert errors[0] / errors[1] == pytest.approx(16.0, rel=0.1)  # O(h^4)


def test_a_located_events_uncertainty_is_kept_with_its_special_point_and_stored(make_fold, tmp_path):
    from contcore import Study

    study = Study(tmp_path / "study")
    branch = study.run("fold", make_fold(0.5, test=_paused((-0.01, 0.01))), ("p",),
                       settings=Settings(h0=0.3, hmax=0.3, max_steps=7, directions=(-1,)))
    (sn,) = [p for p in branch.special_points if p.kind == "SN"]
    # the step over the fold starts at x = 0.016, where the tangent is (1, 2x, 2x) / |.|: the
    # zone's arclength along it is 0.02 to 0.1 %
    zone = 0.02 * (1 - 1e-3)
    assert zone <= sn.uncertainty <= 1.5 * 0.02  # the zone's width, as the event located it
    assert np.isnan(branch.special_points[0].uncertainty)  # the start is no located event
    loaded = study.load("fold")
    assert [p.uncertainty for p in loaded.special_points if p.kind == "SN"] == [sn.uncertainty]


def test_with_detect_tests_off_the_tests_are_recorded_and_only_their_terminal_ep_is_located(make_fold):
    # AUTO's ILP = 0 with ISP = 1: the fold's SN test is evaluated at every point (its column
    # recorded) but not located; a terminal EP test (a collapse test) still ends the run
    from contcore.atlas import continuation
    from contcore.problem import ProblemBuilder, TestResult
    from contcore.settings import Settings

    def tests(v, d):
        return TestResult(values=np.array([v[0]]), columns={"x.test": float(v[0])})

    b = ProblemBuilder.extend(make_fold(0.5, test=tests))
    b.add_test("collapse", lambda v, d: [v[0] + 0.5], [0], events=["EP"])
    runs = {}
    for detect in (True, False):
        settings = Settings(h0=0.05, hmax=0.05, max_steps=100, directions=(-1,), detect_tests=detect)
        runs[detect] = continuation(b.build(), ("p",), settings=settings)
    on, off = runs[True], runs[False]
    assert [sp.kind for sp in on.special_points] == ["EP", "SN", "EP"]
    assert [sp.kind for sp in off.special_points] == ["EP", "EP"]
    assert off.special_points[-1].u[0] == pytest.approx(-0.5, abs=1e-8)  # the terminal EP at x = -0.5
    np.testing.assert_allclose(off.columns["x.test"], np.array(off.solutions)[:, 0])
