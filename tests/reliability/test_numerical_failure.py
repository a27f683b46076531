"""Numerical failure mid-run: the run ends with an MX point, status and message, all on disk.

The problems follow the line ``x = p`` up to ``p = 1`` and break there in one chosen way;
every accepted point must lie on the line (closed form), the MX point must be the last
accepted one, just below ``p = 1`` (the step shrinks to ``hmin`` there), and the study
folder must hold exactly what the run returned.
"""

import numpy as np
import pytest

from contcore import Settings, Study
from contcore.errors import ConvergenceError
from contcore.problem import ProblemBuilder

HMIN = 1e-6
SETTINGS = Settings(h0=0.05, hmax=0.1, hmin=HMIN, directions=(1,))


def _broken_line(x, p, kind):
    if p <= 1.0:
        return x - p if kind != "diverging" else np.expm1(x - p)
    if kind == "nan":
        return np.nan
    if kind == "singular":
        return 0.0 * x  # zero residual and zero gradient: the bordered Jacobian is singular
    if kind == "diverging":
        return np.expm1(x - p - 5.0)  # the curve jumps; Newton overshoots from the old piece
    return np.sinh(x - p - 10.0)  # "slow": Newton creeps by tanh(r)/2 per iteration


def _problem(kind):
    b = ProblemBuilder(kind)
    ix = b.add_unknowns("x", [0.5])
    ip = b.add_unknowns("p", [0.5])
    if kind == "nan-jacobian":
        # the residual stays finite, its (analytic) derivative is NaN beyond p = 1: a field
        # that leaves its domain in a derivative must not read as "singular"
        b.add_zero("f", lambda v, d: [v[0] - v[1]], np.r_[ix, ip], dim=1,
                   jac=lambda v, d: np.array([[1.0, -1.0]]) if v[1] <= 1.0 else np.full((1, 2), np.nan))
    else:
        b.add_zero("f", lambda v, d: [_broken_line(v[0], v[1], kind)], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    return b.build()


REASONS = {
    "nan": "residual is NaN or inf",
    "nan-jacobian": "Jacobian is NaN or inf",
    "singular": "singular Jacobian",
    "diverging": "Newton diverged",
    "slow": "no convergence in 10 iterations",
}


@pytest.fixture(scope="module", params=sorted(REASONS))
def failed_run(request, tmp_path_factory):
    folder = tmp_path_factory.mktemp(request.param)
    with np.errstate(all="ignore"):
        branch = Study(folder).run("r", _problem(request.param), ("p",), settings=SETTINGS)
    return request.param, branch, Study(folder).load("r")


def test_failure_is_a_status_and_a_message_naming_the_reason(failed_run):
    kind, branch, _ = failed_run
    assert branch.status == "failed"
    assert f"<= hmin ({REASONS[kind]})" in branch.message


def test_failure_is_labelled_mx_at_the_last_accepted_point(failed_run):
    _, branch, _ = failed_run
    mx = branch.special_points[-1]
    assert mx.kind == "MX"
    assert mx.index == branch.n_points - 1
    np.testing.assert_array_equal(mx.u, branch.solutions[-1])
    # the step halves down to hmin before giving up: the last point is within a few hmin of the break
    assert 1.0 - 10 * HMIN < mx.params["p"] <= 1.0


def test_every_accepted_point_is_on_the_curve(failed_run):
    _, branch, _ = failed_run
    x, p = np.array(branch.solutions).T
    np.testing.assert_allclose(x, p, atol=1e-10)


def test_every_accepted_point_is_on_disk(failed_run):
    _, branch, loaded = failed_run
    assert (loaded.status, loaded.message) == (branch.status, branch.message)
    assert loaded.n_points == branch.n_points
    for a, b in zip(loaded.solutions, branch.solutions):
        np.testing.assert_array_equal(a, b)
    assert [s.kind for s in loaded.special_points] == [s.kind for s in branch.special_points]


def test_remesher_giving_up_ends_the_run_with_mx(tmp_path):
    """An adapter (a remesher that gives up) raising ConvergenceError: MX, points kept, status failed."""

    def give_up(problem, u, tu):
        if u[1] > 0.8:
            raise ConvergenceError("mesh cannot be adapted: 500 intervals needed, ntst_max = 400")
        return None

    b = ProblemBuilder("line")
    ix = b.add_unknowns("x", [0.5])
    ip = b.add_unknowns("p", [0.5])
    b.add_zero("f", lambda v, d: [v[0] - v[1]], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    b.add_adapter(give_up)
    study = Study(tmp_path / "s")
    study.run("r", b.build(), ("p",), settings=SETTINGS)
    loaded = Study(tmp_path / "s").load("r")
    assert loaded.status == "failed" and loaded.special_points[-1].kind == "MX"
    assert "adaptation failed: mesh cannot be adapted" in loaded.message
    p = loaded.columns["p"]
    assert p[-1] > 0.8 and np.all(np.diff(p) > 0)
    assert Study(tmp_path / "s").graph.nodes["r"]["status"] == "failed"


def test_error_raised_by_user_code_mid_run_is_saved_as_failed(tmp_path):
    """A user test function raising mid-run: points kept, status failed, exception re-raised."""

    def broken(v, d):
        if v[0] > 0.8:
            raise ValueError("user test function broke at x > 0.8")
        return [1.0]

    b = ProblemBuilder("line")
    ix = b.add_unknowns("x", [0.5])
    ip = b.add_unknowns("p", [0.5])
    b.add_zero("f", lambda v, d: [v[0] - v[1]], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    b.add_test("broken", broken, ix, events=["UZ"])
    study = Study(tmp_path / "s")
    with pytest.raises(ValueError, match="user test function broke"):
        study.run("r", b.build(), ("p",), settings=SETTINGS)
    loaded = Study(tmp_path / "s").load("r")
    assert loaded.status == "failed"
    assert "stopped by ValueError: user test function broke" in loaded.message
    p = loaded.columns["p"]
    assert p[-1] < 0.8 + 1e-12 and np.all(np.diff(p) > 0)
    assert Study(tmp_path / "s").graph.nodes["r"]["status"] == "failed"
