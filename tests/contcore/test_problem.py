import attrs
import numpy as np
import pytest
import scipy.sparse as sp

from contcore import Continuation, ProblemSpecError
from contcore.atlas import continuation
from contcore.settings import Settings
from contcore.problem import ProblemBuilder


def test_finite_difference_jacobian_matches_analytic(fold):
    b = ProblemBuilder()
    ix = b.add_unknowns("x", [0.7])
    ip = b.add_unknowns("p", [0.3])
    b.add_zero("f", lambda v, d: [v[1] - v[0] ** 2], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    fd = b.build()
    u = np.array([0.7, 0.3])
    np.testing.assert_allclose(fd.jacobian(u).toarray(), fold.jacobian(u).toarray(), atol=1e-6)


def test_dimension_mismatch_names_the_parameters_to_free():
    b = ProblemBuilder("two")
    ix = b.add_unknowns("x", [1.0, 1.0])
    ip = b.add_unknowns("p", [1.0, 2.0])
    b.add_zero("f", lambda v, d: v[:2] - v[2:], np.r_[ix, ip], dim=2)
    b.add_parameters(["a", "b"], ip)
    with pytest.raises(ProblemSpecError, match="not 1") as err:
        Continuation(b.build(), active=())
    assert "active parameter" in str(err.value) or "free" in str(err.value)


def test_too_many_active_parameters_is_reported(fold):
    b = ProblemBuilder("over")
    ix = b.add_unknowns("x", [1.0])
    ip = b.add_unknowns("p", [1.0, 0.0])
    b.add_zero("f", lambda v, d: [v[1] - v[0] ** 2], np.r_[ix, ip], dim=1)
    b.add_parameters(["p", "q"], ip)
    with pytest.raises(ProblemSpecError, match="fix 1 of the active parameters"):
        Continuation(b.build(), active=("p", "q"))


def test_unknown_active_parameter(fold):
    with pytest.raises(ProblemSpecError, match="unknown active parameter 'Omega'"):
        Continuation(fold, active=("Omega",))


def test_bounds_excluding_the_start_point(fold):
    with pytest.raises(ProblemSpecError, match="outside the bounds"):
        Continuation(fold, active=("p",), bounds={"p": (2.0, 3.0)})


def test_nan_from_a_user_function_is_named():
    b = ProblemBuilder()
    ix = b.add_unknowns("x", [1.0])
    ip = b.add_unknowns("p", [1.0])
    b.add_zero("user.f", lambda v, d: [np.nan], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    with pytest.raises(ProblemSpecError, match="'user.f' returned NaN"):
        Continuation(b.build(), active=("p",))


def test_duplicate_function_names_are_rejected():
    b = ProblemBuilder()
    ix = b.add_unknowns("x", [1.0])
    b.add_zero("f", lambda v, d: v, ix, dim=1)
    with pytest.raises(ProblemSpecError, match="already"):
        b.add_zero("f", lambda v, d: v, ix, dim=1)


def test_wrong_output_length_is_reported():
    b = ProblemBuilder()
    ix = b.add_unknowns("x", [1.0])
    ip = b.add_unknowns("p", [1.0])
    b.add_zero("f", lambda v, d: [0.0, 0.0], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    with pytest.raises(ProblemSpecError, match="returned 2 values, declared dim=1"):
        b.build().residual(np.array([1.0, 1.0]))


def test_extended_problem_keeps_its_functions_and_gains_a_test(fold):
    b = ProblemBuilder.extend(fold)
    b.add_test("extra", lambda v, d: [v[0] - 0.5], fold.slices["x"], events=["UZ"])
    bigger = b.build()
    assert bigger.dim == fold.dim and bigger.parameters == fold.parameters
    assert bigger.events == fold.events + ("UZ",)
    np.testing.assert_array_equal(bigger.residual(np.array([2.0, 1.0])), fold.residual(np.array([2.0, 1.0])))


@pytest.mark.parametrize("fmt", ["csr", "coo", "csc"])
def test_sparse_jacobian_entries_are_its_stored_entries(fmt):
    # a COO Jacobian with a duplicate entry: the triplets sum to the matrix in every format
    rng = np.random.default_rng(3)
    rows, cols = np.array([0, 2, 1, 2, 0]), np.array([1, 0, 2, 0, 3])
    vals = rng.standard_normal(5)
    block = sp.coo_array((vals, (rows, cols)), shape=(3, 4)).asformat(fmt)
    b = ProblemBuilder()
    ix = b.add_unknowns("x", np.zeros(4))
    b.add_zero("f", lambda v, d: np.zeros(3), ix, dim=3, jac=lambda v, d: block)
    f = b.build().zeros[0]
    r, c, v = f.jacobian_entries(np.zeros(4))
    got = sp.coo_array((v, (r, c)), shape=(3, 4)).toarray()
    np.testing.assert_array_equal(got, block.toarray())
    np.testing.assert_array_equal(got, f.jacobian(np.zeros(4)).toarray())


def _phase_like(calls):
    """A problem with one linear zero function ``w . x - c`` whose weights ``w`` are its data,
    replaced at every accepted point (the way a phase condition is); ``calls`` counts its
    Jacobian evaluations."""
    b = ProblemBuilder("linear")
    ix = b.add_unknowns("x", [1.0, 2.0])
    ip = b.add_unknowns("p", [0.5])

    def jac(v, d):
        calls.append(1)
        return np.array([[d[0], d[1], 0.0]])

    def update(v, d):  # new weights, and the offset that keeps the accepted point on the condition
        return np.array([v[1], v[0], 2 * v[0] * v[1]])

    b.add_zero("f", lambda v, d: [v[0] ** 2 + v[1] - v[2] - 2.5], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[2 * v[0], 1.0, -1.0]]))
    b.add_zero("w", lambda v, d: [d[0] * v[0] + d[1] * v[1] - d[2]], np.r_[ix, ip], dim=1, jac=jac,
               data=np.array([1.0, 2.0, 5.0]), update=update, linear=True)
    b.add_parameters(["p"], ip)
    return b.build()


def test_a_linear_functions_jacobian_entries_are_computed_once_per_data():
    calls = []
    problem = _phase_like(calls)
    f = problem.zeros[1]
    first = f.jacobian_entries(np.array([1.0, 2.0, 0.5]))
    again = f.jacobian_entries(np.array([3.0, -1.0, 0.7]))  # another point, the same data
    assert len(calls) == 1 and all(a is b for a, b in zip(first, again))
    np.testing.assert_array_equal(first[2], [1.0, 2.0])
    with pytest.raises(ValueError):
        first[2][0] = 0.0  # read-only: a caller cannot change the memo
    g = problem.updated(np.array([3.0, -1.0, 0.7])).zeros[1]  # new data [-1, 3]
    np.testing.assert_array_equal(g.jacobian_entries(np.array([3.0, -1.0, 0.7]))[2], [-1.0, 3.0])
    assert len(calls) == 2


def test_a_continuation_with_a_linear_function_is_that_without_the_declaration():
    # the same run, the weights' function declared linear or not: every point identical
    runs = []
    for linear in (True, False):
        problem = _phase_like([])
        if not linear:
            problem = attrs.evolve(problem, zeros=(problem.zeros[0], attrs.evolve(problem.zeros[1], linear=False)))
        branch = continuation(problem, ("p",), settings=Settings(h0=0.1, max_steps=8, directions=(1,)))
        assert branch.n_points == 9
        runs.append(np.array(branch.solutions))
    np.testing.assert_array_equal(runs[0], runs[1])


def test_a_linear_flag_that_is_not_a_boolean_is_refused():
    b = ProblemBuilder("bad")
    ix = b.add_unknowns("x", [1.0])
    with pytest.raises(ProblemSpecError, match="linear"):
        b.add_zero("f", lambda v, d: [v[0]], ix, dim=1, linear="yes")
