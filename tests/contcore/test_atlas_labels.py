"""Labelling of events: each point once, branch points with their own branch's tangent,
runs in direction -1 in the order computed, stop values outside the bounds' window."""

import numpy as np
import pytest

from contcore import Settings, continuation
from contcore.errors import ProblemSpecError
from contcore.problem import ProblemBuilder


def _transcritical(x0=0.0, p0=0.5):
    """``x (p - x) = 0``: the branches ``x = 0`` and ``x = p`` cross at the origin."""
    b = ProblemBuilder("transcritical")
    ix = b.add_unknowns("x", [x0])
    ip = b.add_unknowns("p", [p0])
    b.add_zero("f", lambda v, d: [v[0] * (v[1] - v[0])], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[v[1] - 2 * v[0], v[0]]]))
    b.add_parameters(["p"], ip)
    return b.build()


def _line_with_two_tests():
    """``x = p`` with two test functions that vanish at the same point ``x = 0.3``."""
    b = ProblemBuilder("line")
    ix = b.add_unknowns("x", [0.0])
    ip = b.add_unknowns("p", [0.0])
    b.add_zero("f", lambda v, d: [v[0] - v[1]], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    b.add_test("a", lambda v, d: [v[0] - 0.3], ix, events=["SN"])
    b.add_test("b", lambda v, d: [np.tanh(4 * (v[0] - 0.3))], ix, events=["SN"])
    return b.build()


def test_one_zero_of_two_tests_is_labelled_once():
    br = continuation(_line_with_two_tests(), ["p"], bounds={"p": (-0.5, 0.5)},
                      settings=Settings(h0=0.1, hmax=0.1, directions=(1,)))
    sn = br.special("SN")
    assert len(sn) == 1 and sn[0].params["p"] == pytest.approx(0.3, abs=1e-9)


def test_branch_point_labelled_once_with_the_branch_tangent():
    # over (x, p, p_active) the branch x = 0 has the tangent (0, 1, 1)/sqrt 2; the solve at
    # the branch point itself gives the crossing branch's (1, 1, 1)/sqrt 3
    br = continuation(_transcritical(), ["p"], bounds={"p": (-0.5, 0.5)},
                      settings=Settings(h0=0.07, hmax=0.07, directions=(1, -1), detect_bp=True))
    bp = br.special("BP")
    assert len(bp) == 1 and abs(bp[0].params["p"]) < 1e-8
    np.testing.assert_allclose(np.abs(bp[0].tangent), [0.0, 2 ** -0.5, 2 ** -0.5], atol=1e-6)


def test_backward_run_has_no_branch_point_at_its_start():
    br = continuation(_transcritical(), ["p"], bounds={"p": (-0.5, 0.5)},
                      settings=Settings(h0=0.07, hmax=0.07, directions=(-1,), detect_bp=True))
    assert [round(s.params["p"], 8) for s in br.special("BP")] == [0.0]


def test_backward_run_is_stored_from_its_start():
    br = continuation(_transcritical(), ["p"], bounds={"p": (-0.5, 1.0)},
                      settings=Settings(h0=0.1, hmax=0.1, directions=(-1,)))
    p = br.columns["p"]
    assert p[0] == pytest.approx(0.5) and p[-1] == pytest.approx(-0.5)
    assert np.all(np.diff(p) < 0)
    start, end = br.special("EP")[0], br.special("EP")[-1]
    assert start.index == 0 and end.index == br.n_points - 1
    assert br.solutions[end.index][1] == pytest.approx(-0.5)


def test_stop_value_below_the_start_ends_the_run():
    br = continuation(_transcritical(), ["p"], stop={"p": [0.2, 0.9]},
                      settings=Settings(h0=0.07, hmax=0.07, directions=(1, -1)))
    ends = sorted(s.params["p"] for s in br.special("EP") if s.index != br.special("EP")[0].index)
    np.testing.assert_allclose(ends, [0.2, 0.9], atol=1e-9)
    assert "stop value p = 0.2" in br.message


def test_start_outside_bounds_points_to_stop_values():
    with pytest.raises(ProblemSpecError, match="`stop`"):
        continuation(_transcritical(), ["p"], bounds={"p": (0.6, 1.0)})


def test_extremum_needs_the_parameter_to_move_beyond_the_corrector_tolerance():
    # p = g(x) + 1e-13 sin(60 x), g = (x - 0.5)^3 (1.5 - x) for x > 0.5, else 0: one maximum
    # of p at x = 1.25; on the flat stretch d p / ds flips sign with the ripple, while p moves
    # by less than newton_tol over a step
    def g(x):
        return np.where(x > 0.5, (x - 0.5) ** 3 * (1.5 - x), 0.0)

    b = ProblemBuilder("ripple")
    ix = b.add_unknowns("x", [0.0])
    ip = b.add_unknowns("p", [0.0])
    b.add_zero("f", lambda v, d: [v[1] - g(v[0]) - 1e-13 * np.sin(60 * v[0])], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    br = continuation(b.build(), ["p"], bounds={"p": (-1.0, 1.0)}, extrema=("p",),
                      start_tangent=[1.0, 0.0, 0.0],
                      settings=Settings(h0=0.05, hmax=0.05, directions=(1,), max_steps=32))
    assert br.solutions[-1][0] > 1.5
    ex = br.special("EX")
    assert len(ex) == 1 and ex[0].u[0] == pytest.approx(1.25, abs=1e-6)
