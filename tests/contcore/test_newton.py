"""Signs of permutations (the determinant signs of LU factorisations are built from them);
Newton's method with chord steps against plain Newton and the closed-form circle."""

import itertools

import numpy as np
import pytest

from contcore.extended_system import ExtendedSystem, unit_null_vector
from contcore.newton import WorkCounters, bordered_newton, permutation_sign


@pytest.mark.parametrize("n", [0, 1, 2, 3, 4, 5])
def test_permutation_sign_is_the_determinant_of_the_permutation_matrix(n):
    for perm in itertools.permutations(range(n)):
        matrix = np.eye(n)[list(perm)] if n else np.eye(0)
        assert permutation_sign(np.array(perm, dtype=np.int64)) == round(np.linalg.det(matrix))


def test_permutation_sign_of_long_cycles_and_products():
    rng = np.random.default_rng(5)
    for n in (1024, 1025, 1777):
        cycle = np.roll(np.arange(n), 1)  # one n-cycle: n - 1 transpositions
        assert permutation_sign(cycle) == (-1) ** (n - 1)
        p, q = rng.permutation(n), rng.permutation(n)
        # the sign is a homomorphism: sign(p o q) = sign(p) sign(q)
        assert permutation_sign(p[q]) == permutation_sign(p) * permutation_sign(q)


def _fold_step(fold, counters=None, h=0.9):
    """The parabola ``p = x^2`` (unknowns ``U = (x, p, mu_p)``, analytic Jacobian) from
    ``x = p = 1``: the system, a step of length ``h`` along its tangent ``(1, 2, 2) / 3``, the
    row and its target."""
    system = ExtendedSystem(fold, ("p",), {"p": 1.0}, counters)
    U = system.unknowns(np.array([1.0, 1.0]))
    row = np.array([1.0, 2.0, 2.0]) / 3.0
    return system, U + h * row, row, row @ U + h


def test_chord_steps_reach_newtons_solution_with_fewer_factorisations(fold):
    work, res = {}, {}
    for reuse in (0.0, 1e-6):
        work[reuse] = WorkCounters()
        system, x0, row, target = _fold_step(fold, work[reuse])
        res[reuse] = bordered_newton(system, x0, row, target, work[reuse], reuse=reuse)
    newton, chord = res[0.0], res[1e-6]
    # on the hyperplane (x - 1) + 4 (p - 1) = 2.7 with p = x^2: 4 x^2 + x - 7.7 = 0
    assert newton.converged and chord.converged
    x = (-1.0 + np.sqrt(1.0 + 16.0 * 7.7)) / 8.0
    assert chord.x == pytest.approx([x, x * x, x * x], abs=1e-14)
    assert np.max(np.abs(chord.x - newton.x)) <= 1e-15
    assert chord.iterations == newton.iterations
    assert work[0.0].factorizations == newton.iterations
    assert work[1e-6].factorizations < work[0.0].factorizations


def test_the_tangent_after_chord_steps_is_refined_to_the_fresh_tangent(fold):
    system, x0, row, target = _fold_step(fold)
    res = bordered_newton(system, x0, row, target, WorkCounters(), reuse=1e-6)
    assert np.max(np.abs(res.x - res.lu_at)) > 1e-10  # the factorisation is of an earlier iterate
    fresh = system.tangent(res.x, row)
    # along p = mu_p = x^2 the tangent of (x, p, mu_p) is (1, 2x, 2x) up to its length
    x = res.x[0]
    assert fresh == pytest.approx(np.array([1.0, 2 * x, 2 * x]) / np.sqrt(1.0 + 8.0 * x * x), abs=1e-15)
    refined, solver = system.step_tangent(res, row, 1e-10)
    assert refined == pytest.approx(fresh, abs=1e-15)
    assert solver is res.lu  # the sparse LU path refines instead of factorising again
    resolved, solver = system.step_tangent(res, row, 1e-10, sign=True)
    assert resolved == pytest.approx(fresh, abs=1e-15)
    assert solver is not res.lu  # the branch-point sign is that of the solution's matrix
    unrefined = unit_null_vector(res.lu, res.x.size)
    assert np.max(np.abs(unrefined - fresh)) > 1e-9


def test_a_newton_failure_after_chord_steps_says_why(fold):
    system, x0, row, target = _fold_step(fold)
    res = bordered_newton(system, x0, row, target, WorkCounters(), max_iter=2, reuse=1e-6)
    assert not res.converged
    assert res.message == "no convergence in 2 iterations"
