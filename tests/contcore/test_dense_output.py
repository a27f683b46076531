"""Dense output of a run: Hermite interpolation of its solution on the curve's tangents, and
the plotted quantities evaluated on it, against a curve known in closed form."""

import numpy as np
import pytest

from contcore import Settings
from contcore.atlas import continuation
from contcore.dense_output import DenseOutputUnavailable, check_dense, curve_tangent, dense_columns
from contcore.plotting import dense_curve
from contcore.problem import ProblemBuilder


def _circle(adapting=False):
    """``x^2 + p^2 = 1`` with ``p`` the parameter and the output ``y = x^3``: the branch in
    ``(p, y)`` is the closed-form curve ``y = (1 - p^2)^{3/2}`` (``x > 0``)."""
    b = ProblemBuilder(name="circle")
    ix = b.add_unknowns("x", [1.0])
    ip = b.add_unknowns("p", [0.0])
    both = np.concatenate([ix, ip])
    b.add_zero("circle", lambda v, d: np.array([v[0] ** 2 + v[1] ** 2 - 1.0]), both, dim=1,
               jac=lambda v, d: np.array([[2 * v[0], 2 * v[1]]]))
    b.add_parameters(("p",), ip)
    b.add_output("cube", lambda v, d: np.array([v[0] ** 3]), ix, ("y",))
    if adapting:
        b.add_adapter(lambda problem, u, t: None)
    return b.build()


@pytest.fixture(scope="module")
def coarse():
    """A coarse run over p in [-0.95, 0.95]: steps of 0.3 in arclength."""
    problem = _circle()
    return problem, continuation(problem, ("p",), bounds={"p": (-0.95, 0.95)},
                                 settings=Settings(h0=0.3, hmin=0.3, hmax=0.3, max_steps=40, directions=(1, -1)))


def _curve_error(p, y):
    return float(np.max(np.abs(y - (1 - p**2) ** 1.5)))


def test_the_tangent_is_the_circles(coarse):
    problem, _ = coarse
    u = np.array([np.cos(0.4), np.sin(0.4)])
    t = curve_tangent(problem, ("p",), u, direction=np.array([-1.0, 1.0]))
    assert t == pytest.approx([-np.sin(0.4), np.cos(0.4)], abs=1e-12)


def test_dense_output_lies_on_the_closed_form_curve(coarse):
    problem, branch = coarse
    dense = dense_columns(branch, problem, ["p", "y"], per_interval=8, threshold=0.0)
    p, y = np.concatenate(dense.values["p"]), np.concatenate(dense.values["y"])
    assert dense.dense.all() and p.size == 9 * (branch.n_points - 1)
    # the stored points are reproduced, and between them the curve is followed far more
    # closely than by the shape-preserving interpolant of the stored (p, y) (PCHIP) or by chords
    assert [row[0] for row in dense.values["y"]] == pytest.approx(branch.column("y")[:-1], abs=1e-14)
    pchip_p, pchip_y = dense_curve(branch.column("p"), branch.column("y"), per_interval=9)
    dense_error, pchip_error = _curve_error(p, y), _curve_error(pchip_p, pchip_y)
    assert dense_error < 2e-4 and dense_error < pchip_error / 10, (dense_error, pchip_error)


def test_the_error_falls_as_the_fourth_power_of_the_step():
    errors = []
    for h in (0.2, 0.1):
        problem = _circle()
        branch = continuation(problem, ("p",), bounds={"p": (-0.9, 0.9)},
                              settings=Settings(h0=h, hmin=h, hmax=h, max_steps=200, directions=(1, -1)))
        dense = dense_columns(branch, problem, ["p", "y"], per_interval=8, threshold=0.0)
        errors.append(_curve_error(np.concatenate(dense.values["p"]), np.concatenate(dense.values["y"])))
    assert 2 ** 3.5 < errors[0] / errors[1] < 2 ** 4.5, errors


def test_intervals_are_cut_into_pieces_no_longer_than_the_threshold(coarse):
    problem, branch = coarse
    dense = dense_columns(branch, problem, ["p", "y"], threshold=0.1)
    moves = np.maximum(np.abs(np.diff(branch.column("p"))) / np.ptp(branch.column("p")),
                       np.abs(np.diff(branch.column("y"))) / np.ptp(branch.column("y")))
    assert list(dense.pieces) == list(np.clip(np.ceil(moves / 0.1), 1, 8).astype(int))
    assert 1 in dense.pieces and dense.pieces.max() > 1
    assert [len(row) for row in dense.values["y"]] == list(dense.pieces + 1)


def test_a_test_column_or_an_adapting_mesh_is_refused_with_its_reason(coarse):
    problem, branch = coarse
    with pytest.raises(DenseOutputUnavailable, match="neither parameters nor outputs"):
        check_dense(branch, problem, ["p", "step"])
    with pytest.raises(DenseOutputUnavailable, match="adapts its mesh"):
        check_dense(branch, _circle(adapting=True), ["p"])
    with pytest.raises(DenseOutputUnavailable, match="no rebuild specification"):
        check_dense(branch, None, ["p"])
