"""Event location inside an accepted step (contcore/event_location.py)."""

import attrs
import numpy as np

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
