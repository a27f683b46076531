"""Assembled element-level force and tangent (spec shell_fe.md, Sect. 12, items 13-14)."""

import numpy as np
import pytest
import scipy.sparse as sp

from contcore.errors import ProblemSpecError


@pytest.fixture(scope="module")
def evaluator(paper_model):
    return paper_model.internal_force


@pytest.fixture(scope="module")
def state(paper_model):
    return 1e-3 * np.random.default_rng(11).standard_normal(paper_model.n)


def test_batched_force_equals_column_by_column(evaluator, state):
    x = np.column_stack([state, -0.5 * state, 2 * state[::-1]])
    batched = evaluator.force(x)
    for k in range(3):
        single = evaluator.force(x[:, k])
        assert np.linalg.norm(batched[:, k] - single) <= 1e-14 * np.linalg.norm(single)


def test_jacobian_matches_central_differences_to_second_order(evaluator, state):
    direction = 1e-3 * np.random.default_rng(12).standard_normal(state.size)
    exact = evaluator.jacobian(state) @ direction
    errors = []
    for h in (1e-2, 1e-3):
        fd = (evaluator.force(state + h * direction) - evaluator.force(state - h * direction)) / (2 * h)
        errors.append(np.linalg.norm(fd - exact) / np.linalg.norm(exact))
    assert errors[1] < 5e-6 and errors[1] < 0.02 * errors[0]


def test_jacobian_equals_the_tensor_jacobian(paper_system, evaluator, state):
    z = np.concatenate([state, np.zeros_like(state)])
    tensor_jac = sum(t.jacobian(z) for t in paper_system.nonlinearity)[:, : state.size]
    element_jac = evaluator.jacobian(state)
    assert abs(tensor_jac - element_jac).max() <= 1e-12 * abs(element_jac).max()


def test_tangent_stiffness_is_symmetric_and_adds_the_linear_stiffness(paper_model, evaluator, state):
    k_t = evaluator.tangent_stiffness(state)
    assert abs(k_t - k_t.T).max() <= 1e-12 * abs(k_t).max()
    expected = paper_model.stiffness + evaluator.jacobian(state)
    assert abs(k_t - expected).max() <= 1e-12 * abs(k_t).max()


def test_force_is_the_gradient_of_the_energy(evaluator, state):
    direction = 1e-3 * np.random.default_rng(13).standard_normal(state.size)
    h = 1e-4
    fd = (evaluator.energy(state + h * direction) - evaluator.energy(state - h * direction)) / (2 * h)
    assert fd == pytest.approx(evaluator.force(state) @ direction, rel=1e-6)


def test_tangent_at_zero_is_zero(evaluator):
    assert abs(evaluator.jacobian(np.zeros(evaluator.n))).max() == 0.0
    assert sp.issparse(evaluator.jacobian(np.zeros(evaluator.n)))


def test_wrong_state_length_is_rejected(evaluator):
    with pytest.raises(ProblemSpecError, match="`x`"):
        evaluator.force(np.zeros(evaluator.n + 1))
