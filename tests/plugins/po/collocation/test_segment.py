"""Collocation residual and sparse Jacobian of a segment."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_po.collocation.mesh import Mesh
from contcore_po.collocation.segment import CollocationSegment
from contcore_model.vector_field import VectorField


def _brusselator(x, p):
    a, b = p[0], p[1]
    return np.array([a - (b + 1) * x[0] + x[0] ** 2 * x[1], b * x[0] - x[0] ** 2 * x[1]])


def _forced_duffing(t, x, p):
    omega, c = p[0], p[1]
    return np.array([x[1], -c * x[1] - x[0] - x[0] ** 3 + 0.3 * np.cos(omega * t)])


def _fd_jacobian(fun, v, h=1e-6):
    cols = []
    for k in range(v.size):
        e = np.zeros(v.size)
        e[k] = h
        cols.append((fun(v + e) - fun(v - e)) / (2 * h))
    return np.stack(cols, axis=1)


@pytest.mark.parametrize(
    "field",
    [
        VectorField(dim=2, parameters=("a", "b"), f=_brusselator),
        VectorField(dim=2, parameters=("Omega", "c"), f=_forced_duffing, autonomous=False,
                    period_parameter="Omega"),
    ],
    ids=["autonomous", "forced"],
)
def test_jacobian_matches_central_differences(field):
    segment = CollocationSegment(field, Mesh(np.array([0.0, 0.2, 0.5, 0.55, 1.0]), Mesh.uniform(1, 3).basis))
    v = 0.5 + np.random.default_rng(0).random(segment.n_unknowns)
    jac = segment.jacobian(v).toarray()
    assert np.max(np.abs(jac - _fd_jacobian(segment.residual, v))) < 1e-7


def test_residual_vanishes_for_polynomial_solution():
    # x' = T * (2 tau, 1) has the exact solution x = (tau^2, tau) T ... with t = T tau
    field = VectorField(dim=2, parameters=(), f=lambda x, p: np.array([2 * x[1], np.ones_like(x[1])]))
    mesh = Mesh.uniform(5, 2)
    T = 1.7
    tau = mesh.base_times
    x = np.stack([(T * tau) ** 2, T * tau], axis=1)
    v = np.concatenate([x.ravel(), [T]])
    assert np.max(np.abs(CollocationSegment(field, mesh).residual(v))) < 1e-13


def test_forced_segment_needs_period_parameter():
    field = VectorField(dim=2, parameters=("Omega", "c"), f=_forced_duffing, autonomous=False)
    with pytest.raises(ProblemSpecError, match="period_parameter"):
        CollocationSegment(field, Mesh.uniform(4, 3))


def test_pattern_is_fixed_across_evaluations():
    field = VectorField(dim=2, parameters=("a", "b"), f=_brusselator)
    segment = CollocationSegment(field, Mesh.uniform(6, 4))
    rng = np.random.default_rng(3)
    j1 = segment.jacobian(rng.random(segment.n_unknowns))
    j2 = segment.jacobian(rng.random(segment.n_unknowns))
    assert np.array_equal(j1.indices, j2.indices) and np.array_equal(j1.indptr, j2.indptr)
    assert j1.nnz == 6 * 4 * 2 * (5 * 2 + 1 + 2)


def _brusselator_dfdp(x, p):
    return np.array([np.ones_like(x[0]), -x[0], np.zeros_like(x[0]), x[0]]).reshape((2, 2) + np.shape(x[0]))


@pytest.mark.parametrize(
    "field",
    [
        VectorField(dim=2, parameters=("a", "b"), f=_brusselator),
        VectorField(dim=2, parameters=("a", "b"), f=_brusselator, dfdp=_brusselator_dfdp),
        VectorField(dim=2, parameters=("Omega", "c"), f=_forced_duffing, autonomous=False,
                    period_parameter="Omega"),
    ],
    ids=["differences", "analytic", "forced"],
)
def test_blocks_of_chosen_parameters_equal_the_full_blocks_on_those_columns(field):
    segment = CollocationSegment(field, Mesh(np.array([0.0, 0.2, 0.5, 0.55, 1.0]), Mesh.uniform(1, 3).basis))
    v = 0.5 + np.random.default_rng(1).random(segment.n_unknowns)
    state, tail = segment.jacobian_blocks(v)
    first = segment.n_period
    for chosen in ([0], [1], []):
        part_state, part_tail = segment.jacobian_blocks(v, chosen)
        columns = first + np.array(chosen, dtype=np.int64)
        others = np.setdiff1d(np.arange(first, first + field.npar), columns)
        assert np.array_equal(part_state, state)
        assert np.array_equal(part_tail[..., :first], tail[..., :first])  # d r / d T
        assert np.array_equal(part_tail[..., columns], tail[..., columns])
        assert not np.any(part_tail[..., others])
        assert np.array_equal(segment.parameter_columns(v, chosen), tail[..., columns])


def test_the_jacobian_after_the_residual_at_one_point_reuses_its_field_values():
    """Residual then Jacobian blocks at the same point (a Newton iteration): the period column
    takes the residual's field values (no evaluation for it; the state blocks come from
    ``dfdx`` and ``d r / d b`` from two differences), and the blocks equal those of a fresh
    segment, where nothing is kept."""
    calls = []

    def f(x, p):
        calls.append(1)
        return _brusselator(x, p)

    def dfdx(x, p):
        a, b = p[0], p[1]
        return np.array([[-(b + 1) + 2 * x[0] * x[1], x[0] ** 2], [b - 2 * x[0] * x[1], -x[0] ** 2]])

    field = VectorField(dim=2, parameters=("a", "b"), f=f, dfdx=dfdx)
    mesh = Mesh.uniform(6, 3)
    v = np.random.default_rng(2).standard_normal(mesh.npoints * 2 + 3)
    seg = CollocationSegment(field, mesh)
    seg.residual(v)
    assert len(calls) == 1
    state, tail = seg.jacobian_blocks(v, [1])
    assert len(calls) == 3
    fresh_state, fresh_tail = CollocationSegment(field, mesh).jacobian_blocks(v.copy(), [1])
    assert np.array_equal(state, fresh_state) and np.array_equal(tail, fresh_tail)
    assert len(calls) == 6  # the fresh segment: the period column's evaluation and two differences
    moved = v.copy()
    moved[0] += 1e-3  # another point: evaluated anew
    seg.residual(moved)
    assert len(calls) == 7
