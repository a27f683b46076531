"""Assembled quadratic and cubic force tensors (spec shell_fe.md, Sects. 9, 11, 12)."""

import itertools

import numpy as np
import pytest

from contcore_shell.force_tensors import cubic_tensor, quadratic_tensor


def _multilinear(tensor, vectors):
    """Fully symmetrised multilinear form of a tensor with sorted trailing indices."""
    out = np.zeros(tensor.n)
    d = tensor.degree
    perms = list(itertools.permutations(range(d)))
    prod = np.zeros(tensor.nnz)
    for perm in perms:
        prod += np.prod([vectors[a][tensor.cols[:, p]] for a, p in enumerate(perm)], axis=0)
    np.add.at(out, tensor.rows, tensor.values * prod / len(perms))
    return out


@pytest.fixture(scope="module")
def tensors(paper_system):
    t2, t3 = paper_system.nonlinearity
    return t2, t3


@pytest.fixture(scope="module")
def vectors(paper_model):
    return 1e-3 * np.random.default_rng(7).standard_normal((4, paper_model.n))


def test_tensors_are_quadratic_and_cubic_in_displacements_only(tensors, paper_model):
    t2, t3 = tensors
    assert (t2.degree, t3.degree) == (2, 3)
    assert not t2.velocity_dependent and not t3.velocity_dependent
    assert np.all(np.diff(t3.cols, axis=1) >= 0) and np.all(np.diff(t2.cols, axis=1) >= 0)


def test_tensor_force_equals_element_force(tensors, paper_model, vectors):
    t2, t3 = tensors
    x = vectors.T
    element = paper_model.internal_force.force(x)
    assert np.linalg.norm(t2.evaluate(x) + t3.evaluate(x) - element) <= 1e-14 * np.linalg.norm(element)


def test_quadratic_form_is_totally_symmetric(tensors, vectors):
    t2, _ = tensors
    u, v, w = vectors[:3]
    values = [p[0] @ _multilinear(t2, [p[1], p[2]]) for p in itertools.permutations([u, v, w])]
    assert np.allclose(values, values[0], rtol=1e-12, atol=0)


def test_cubic_form_is_totally_symmetric(tensors, vectors):
    _, t3 = tensors
    values = [p[0] @ _multilinear(t3, list(p[1:])) for p in itertools.permutations(list(vectors))]
    assert np.allclose(values, values[0], rtol=1e-12, atol=0)


def test_tensors_vanish_for_rigid_translations(free_free_model):
    force = free_free_model.internal_force
    t2 = quadratic_tensor(force.facets, force.assembler)
    t3 = cubic_tensor(force.facets, force.assembler)
    x = np.tile(np.r_[0.3, -0.2, 0.5, 0.0, 0.0, 0.0], 231)
    scale = np.abs(t3.values).max() * 1e-12
    assert np.abs(t2.evaluate(x)).max() <= scale and np.abs(t3.evaluate(x)).max() <= scale


@pytest.mark.parametrize(
    "name, expected",
    [
        ("phi2 T2(phi1, phi1)", 5.13559e5),
        ("phi2 T2(phi2, phi2)", 2.145871e6),
        ("phi1 T3(phi1, phi1, phi1)", 3.85510e7),
        ("phi2 T3(phi2, phi2, phi2)", 8.09458e7),
        ("phi1 [T3(phi1, phi2, phi2)] x 3", 7.77527e7),
        ("phi1 [T2(phi1, phi2) + T2(phi2, phi1)]", 1.027119e6),
    ],
)
def test_modal_coefficients_match_the_reference(name, expected, tensors, mode_pair):
    t2, t3 = tensors
    _, p1, p2 = mode_pair
    values = {
        "phi2 T2(phi1, phi1)": p2 @ t2.evaluate(p1),
        "phi2 T2(phi2, phi2)": p2 @ t2.evaluate(p2),
        "phi1 T3(phi1, phi1, phi1)": p1 @ t3.evaluate(p1),
        "phi2 T3(phi2, phi2, phi2)": p2 @ t3.evaluate(p2),
        "phi1 [T3(phi1, phi2, phi2)] x 3": 3 * p1 @ _multilinear(t3, [p1, p2, p2]),
        "phi1 [T2(phi1, phi2) + T2(phi2, phi1)]": 2 * p1 @ _multilinear(t2, [p1, p2]),
    }
    assert values[name] == pytest.approx(expected, rel=1e-5)


def test_first_mode_self_coupling_nearly_vanishes(tensors, mode_pair):
    t2, _ = tensors
    _, p1, p2 = mode_pair
    # Antisymmetric mode: only the one-way mesh diagonals break the symmetry (spec: about -19).
    assert abs(p1 @ t2.evaluate(p1)) < 1e-4 * abs(p2 @ t2.evaluate(p1))
