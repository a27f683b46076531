"""Property-based tests of the kernel on random well-posed problems with known solution curves.

* Random polynomial folds ``p = P(x)``: the curve is a graph over ``x``, so a run that loses
  no points is monotone in ``x`` with steps no longer than ``hmax``; every point is on the
  curve; every simple root of ``P'`` in the covered range is an SN label; each direction ends
  with a recorded reason.
* Random linear systems ``A u = b0 + p b1``: every point is the closed form ``A^{-1}(b0 + p b1)``
  and both directions end exactly on the parameter bounds.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from contcore import Settings
from contcore.atlas import continuation
from contcore.errors import StartPointError
from contcore.problem import ProblemBuilder

RUN = Settings(h0=0.1, hmax=0.25, max_steps=2000)
PROPERTY = settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])

coefficients = st.lists(st.floats(-2.0, 2.0, allow_nan=False), min_size=3, max_size=5).filter(
    lambda c: abs(c[-1]) > 0.2)


def _fold_problem(poly: np.polynomial.Polynomial, x0: float):
    dpoly = poly.deriv()
    b = ProblemBuilder("poly-fold")
    ix = b.add_unknowns("x", [x0])
    ip = b.add_unknowns("p", [poly(x0)])
    b.add_zero("f", lambda v, d: [v[1] - poly(v[0])], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[-dpoly(v[0]), 1.0]]))
    b.add_parameters(["p"], ip)
    b.add_test("dpdx", lambda v, d: [dpoly(v[0])], ix, events=["SN"])
    return b.build()


def _fold_run(c, x0):
    poly = np.polynomial.Polynomial(c)
    # the start corrector fixes p: a start at a fold of p is singular (see the test below)
    assume(abs(poly.deriv()(x0)) > 0.05)
    p0 = poly(x0)
    branch = continuation(_fold_problem(poly, x0), ("p",), bounds={"p": (p0 - 2.0, p0 + 2.0)}, settings=RUN)
    return poly, branch


@PROPERTY
@given(c=coefficients, x0=st.floats(-1.0, 1.0))
def test_fold_runs_lose_no_points(c, x0):
    _, branch = _fold_run(c, x0)
    x = np.array(branch.solutions)[:, 0]
    steps = np.diff(x)
    assert np.all(steps > 0) or np.all(steps < 0)
    # a step projects the chord on the previous tangent to h <= hmax, and the chord is within
    # max_angle of that tangent: no point can be skipped over by a longer jump
    chord = np.hypot(steps, np.diff(branch.columns["p"]))
    assert np.all(chord <= RUN.hmax / np.cos(RUN.max_angle))


@PROPERTY
@given(c=coefficients, x0=st.floats(-1.0, 1.0))
def test_fold_run_points_are_on_the_curve(c, x0):
    poly, branch = _fold_run(c, x0)
    x, p = np.array(branch.solutions).T
    np.testing.assert_allclose(p, poly(x), atol=1e-8 * (1 + np.max(np.abs(p))))


@PROPERTY
@given(c=coefficients, x0=st.floats(-1.0, 1.0))
def test_fold_run_labels_every_simple_fold(c, x0):
    poly, branch = _fold_run(c, x0)
    x = np.array(branch.solutions)[:, 0]
    roots = poly.deriv().roots()
    roots = np.sort(roots[np.abs(roots.imag) < 1e-12].real)
    inside = roots[(roots > x.min() + 1e-3) & (roots < x.max() - 1e-3)]
    # simple, well separated folds only (a nearly double root of P' is a cusp, not a fold)
    assume(np.all(np.abs(poly.deriv(2)(inside)) > 0.1) and np.all(np.diff(roots) > 0.05))
    folds = np.sort([s.u[0] for s in branch.special("SN")])
    assert folds.size == inside.size
    np.testing.assert_allclose(folds, inside, atol=1e-6)


@PROPERTY
@given(c=coefficients, x0=st.floats(-1.0, 1.0))
def test_fold_run_ends_with_a_recorded_reason_in_both_directions(c, x0):
    _, branch = _fold_run(c, x0)
    assert branch.status == "ok"
    reasons = branch.message.split("; ")
    assert len(reasons) == 2
    assert reasons[0].startswith("direction +1: parameter bound reached")
    assert reasons[1].startswith("direction -1: parameter bound reached")
    ends = [s for s in branch.special_points if s.kind == "EP"]
    assert sorted(s.index for s in ends) == [0, _start_index(branch), branch.n_points - 1]


def test_start_exactly_at_a_fold_of_the_active_parameter_is_continued():
    # holding the active parameter fixed is singular at its fold; the start corrector then
    # fixes a generic hyperplane through the start point instead
    poly = np.polynomial.Polynomial([0.0, 0.0, 1.0])
    br = continuation(_fold_problem(poly, 0.0), ("p",), settings=RUN)
    assert br.n_points > 3 and br.status == "stopped" and br.ends == ("max-steps", "max-steps")


def _start_index(branch):
    return int(np.flatnonzero(branch.columns["arclength"] == 0.0)[0])


@st.composite
def linear_systems(draw):
    n = draw(st.integers(1, 6))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n)) + n * np.eye(n)  # diagonally dominant: well conditioned
    return A, rng.standard_normal(n), rng.standard_normal(n)


def _linear_problem(A, b0, b1):
    n = A.shape[0]
    b = ProblemBuilder("linear")
    iu = b.add_unknowns("u", np.linalg.solve(A, b0) + 0.01)  # a perturbed start guess
    ip = b.add_unknowns("p", [0.0])
    jac = np.hstack([A, -b1[:, None]])
    b.add_zero("f", lambda v, d: A @ v[:n] - b0 - v[n] * b1, np.r_[iu, ip], dim=n, jac=lambda v, d: jac)
    b.add_parameters(["p"], ip)
    return b.build()


@PROPERTY
@given(system=linear_systems())
def test_linear_runs_follow_the_closed_form_to_both_bounds(system):
    A, b0, b1 = system
    branch = continuation(_linear_problem(A, b0, b1), ("p",), bounds={"p": (-1.0, 1.0)}, settings=RUN)
    U = np.array(branch.solutions)
    u, p = U[:, :-1], U[:, -1]
    exact = np.linalg.solve(A, (b0[:, None] + p[None, :] * b1[:, None])).T
    np.testing.assert_allclose(u, exact, atol=1e-9)
    assert branch.status == "ok"
    np.testing.assert_allclose([p.min(), p.max()], [-1.0, 1.0], atol=1e-9)
    assert np.all(np.diff(p) > 0)
