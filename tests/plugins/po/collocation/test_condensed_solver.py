"""The condensed collocation solver against sparse LU of the assembled bordered Jacobian."""

import attrs
import numpy as np
import pytest

from contcore.atlas import continuation
from contcore.errors import ProblemSpecError
from contcore.extended_system import ExtendedSystem
from contcore.newton import WorkCounters, determinant_sign, factorize
from contcore.problem import ProblemBuilder
from contcore.settings import Settings
from contcore_po.collocation.condensation import ChainReduction, end_pencil
from contcore_model.vector_field import VectorField
from contcore_po import forced_periodic_orbit, periodic_orbit
from tests.plugins.po.test_floquet import _tilted_circle


def _vdp(x, p):
    return np.array([x[1], p[0] * (1 - x[0] ** 2) * x[1] - x[0]])


def _forced(t, x, p):
    return np.array([x[1], -0.1 * x[1] - x[0] - x[0] ** 3 + p[1] * np.cos(p[0] * t)])


VDP = VectorField(dim=2, parameters=("mu",), f=_vdp)
FORCED = VectorField(dim=2, parameters=("Omega", "F"), f=_forced, autonomous=False,
                     period_parameter="Omega")


def _vdp_problem(ntst, ncol):
    t = np.linspace(0.0, 2 * np.pi, 50)
    return periodic_orbit(VDP, t, 2 * np.stack([np.cos(t), -np.sin(t)]), [1.0], ntst=ntst, ncol=ncol)


def _forced_problem(ntst, ncol):
    t = np.arange(40) * 2 * np.pi / 40
    return forced_periodic_orbit(FORCED, 0.5 * np.stack([np.cos(t), -np.sin(t)]), [1.2, 0.3],
                                 ntst=ntst, ncol=ncol)


def _extended(ntst, ncol):
    """A po problem with one more zero function (x_0(0) = c, c a new unknown) and a monitor."""
    base = _vdp_problem(ntst, ncol)
    b = ProblemBuilder.extend(base)
    ic = b.add_unknowns("c", [2.0])
    ix = base.slices["po.x"]
    b.add_zero("pin", lambda v, d: v[:1] - v[1:], np.array([ix[0], ic[0]]), dim=1)
    b.add_monitor("mean", lambda v, d: np.array([np.mean(v)]), ix, ("mean",))
    return b.build()


CASES = [
    (lambda: _vdp_problem(20, 4), ("mu", "T")),
    (lambda: _vdp_problem(7, 3), ("mu", "T")),  # odd ntst: a point waits for the next level
    (lambda: _vdp_problem(5, 1), ("mu", "T")),  # ncol = 1: no interior unknowns
    (lambda: _forced_problem(16, 4), ("Omega",)),
    (lambda: _extended(12, 4), ("mu", "T", "mean")),
    (lambda: _vdp_problem(70, 4), ("mu", "T")),  # reduced by levels before the dense QR
]


@pytest.mark.parametrize("case", range(len(CASES)))
def test_solves_and_tangents_equal_sparse_lu(case):
    build, active = CASES[case]
    problem = build()
    values = problem.parameter_values(problem.u0)
    system = ExtendedSystem(problem, active, values, WorkCounters())
    U = np.concatenate([problem.u0, [values[a] for a in active]])
    rng = np.random.default_rng(case)
    row = rng.standard_normal(U.size)
    lu = factorize(system.bordered_jacobian(U, row), WorkCounters())
    condensed = problem.linear_solver(system, U, row, None)
    for rhs in (rng.standard_normal(U.size), np.eye(U.size)[-1]):
        expected = lu.solve(rhs)
        assert np.max(np.abs(condensed.solve(rhs) - expected)) < 1e-10 * np.max(np.abs(expected))


def _with_energy(ntst, ncol):
    """The vdp problem with a nonlinear monitor ``sum x^2`` among its border rows."""
    base = _vdp_problem(ntst, ncol)
    b = ProblemBuilder.extend(base)
    b.add_monitor("energy", lambda v, d: np.array([v @ v]), base.slices["po.x"], ("energy",),
                  jac=lambda v, d: 2 * v[None, :])
    return b.build()


@pytest.mark.parametrize("build, active", [(lambda: _vdp_problem(20, 4), ("mu", "T")),
                                           (lambda: _with_energy(20, 4), ("mu", "T", "energy"))],
                         ids=["linear-borders", "nonlinear-monitor"])
def test_a_second_point_with_the_same_row_solves_as_sparse_lu_there(build, active):
    # a step's Newton iterations factorise one system with one arclength row at moving points:
    # the border rows kept from the first (linear border functions only) are those of the second
    problem = build()
    values = problem.parameter_values(problem.u0)
    system = ExtendedSystem(problem, active, values, WorkCounters())
    U = np.concatenate([problem.u0, [values[a] for a in active]])
    rng = np.random.default_rng(7)
    row = rng.standard_normal(U.size)
    problem.linear_solver(system, U, row, None)
    moved = U + 1e-2 * rng.standard_normal(U.size)
    condensed = problem.linear_solver(system, moved, row, None)
    lu = factorize(system.bordered_jacobian(moved, row), WorkCounters())
    rhs = rng.standard_normal(U.size)
    expected = lu.solve(rhs)
    assert np.max(np.abs(condensed.solve(rhs) - expected)) < 1e-10 * np.max(np.abs(expected))


def _three_d(ntst, ncol):
    """A 3-D orbit problem: the sign formula's terms in ``dim`` are odd here (even for dim 2)."""
    field = VectorField(dim=3, parameters=("mu",), f=lambda x, p: np.array(
        [x[1], p[0] * (1 - x[0] ** 2) * x[1] - x[0], -x[2] + x[0] ** 2]))
    t = np.linspace(0.0, 2 * np.pi, 50)
    return periodic_orbit(field, t, np.stack([2 * np.cos(t), -2 * np.sin(t), 1 + np.cos(2 * t)]), [1.0],
                          ntst=ntst, ncol=ncol)


SIGN_CASES = CASES + [(lambda: _three_d(7, 3), ("mu", "T")), (lambda: _three_d(8, 4), ("mu", "T")),
                      (lambda: _three_d(5, 1), ("mu", "T")), (lambda: _three_d(41, 2), ("mu", "T"))]


@pytest.mark.parametrize("case", range(len(SIGN_CASES)))
def test_determinant_sign_equals_sparse_lu(case):
    build, active = SIGN_CASES[case]
    problem = build()
    values = problem.parameter_values(problem.u0)
    system = ExtendedSystem(problem, active, values, WorkCounters())
    U = np.concatenate([problem.u0, [values[a] for a in active]])
    rng = np.random.default_rng(100 + case)
    for _ in range(3):
        row = rng.standard_normal(U.size)
        for last in (row, -row):  # the determinant is linear in the last row: both signs
            expected = determinant_sign(factorize(system.bordered_jacobian(U, last), WorkCounters()))
            assert problem.linear_solver(system, U, last, None).determinant_sign() == expected


def test_solves_of_a_1000_period_cycle_are_backward_stable():
    """The tilted circle of ``test_floquet`` at T = 1000: radial perturbations grow by e^401
    along the orbit.  The backward error ``|A x - b| / (|A|_max |x| + |b|)`` of the condensed
    solve stays at rounding (1.8e-16 measured; 1.8e-6 where the chain was reduced to one
    equation in groups of 4 and the last system factorised by LU)."""
    period = 1000.0
    t = np.linspace(0, period, 2001)
    theta = np.pi + 2 * np.pi * t / period
    problem = periodic_orbit(_tilted_circle(), t, np.stack([np.cos(theta), np.sin(theta)]),
                             [0.63, 0.05, 2 * np.pi / period], ntst=300, ncol=4)
    values = problem.parameter_values(problem.u0)
    system = ExtendedSystem(problem, ("c", "T"), values, WorkCounters())
    U = np.concatenate([problem.u0, [values["c"], values["T"]]])
    rng = np.random.default_rng(0)
    row = rng.standard_normal(U.size)
    matrix = system.bordered_jacobian(U, row)
    solver = problem.linear_solver(system, U, row, None)
    rhs = rng.standard_normal(U.size)
    x = solver.solve(rhs)
    scale = abs(matrix).max() * np.linalg.norm(x) + np.linalg.norm(rhs)
    assert np.linalg.norm(matrix @ x - rhs) / scale < 1e-14


def test_a_problem_without_its_segment_is_refused():
    problem = _vdp_problem(10, 4)
    other = ProblemBuilder("other")
    other.add_unknowns("x", problem.u0)
    other.set_linear_solver(problem.linear_solver)
    other.add_zero("coll.collocation", lambda v, d: v[:1], [0], dim=1)
    other.add_parameters(("a",), [1])
    stranger = other.build()
    system = ExtendedSystem(stranger, ("a",), stranger.parameter_values(stranger.u0), WorkCounters())
    with pytest.raises(ProblemSpecError, match="condensed linear solver does not apply"):
        stranger.linear_solver(system, np.append(stranger.u0, stranger.u0[1]), np.ones(stranger.dim + 1), None)


def test_chain_reduction_is_stable_where_forward_substitution_is_not():
    # y_{k+1} = 3 y_k + z_k (growth 3^200 ~ 1e95) with y_0 + y_K = 1 closing the chain
    k, d = 200, 1
    a = np.full((k, d, d), -3.0)
    b = np.ones((k, d, d))
    z = np.random.default_rng(0).standard_normal((k, d))
    chain = ChainReduction.reduce(a, b, w=np.zeros((1, k + 1, d)))
    z_last, _, pivots = chain.forward(z, np.zeros(1))
    # the last equation a y_0 + b y_K = z_last with y_0 + y_K = 1
    ends = np.linalg.solve(np.array([[chain.a[0, 0], chain.b[0, 0]], [1.0, 1.0]]), [z_last[0, 0], 1.0])
    y = chain.back(ends.reshape(2, 1), np.zeros(0), pivots)[:, 0]
    residual = np.abs(-3.0 * y[:-1] + y[1:] - z[:, 0])
    assert np.max(residual / (1 + np.abs(y[1:]))) < 1e-12 and abs(y[0] + y[-1] - 1) < 1e-12


@pytest.mark.parametrize("rows", [0, 40])
def test_a_reduced_chain_solves_as_the_assembled_system(rows):
    """Down to one equation (rows 0) or to a remaining system of at most 40 rows: the points
    from the remaining system, back substituted, solve the chain with its borders."""
    rng = np.random.default_rng(3)
    k, d, n_f = 150, 2, 2
    m = d + n_f
    a, b, t = rng.standard_normal((k, d, d)), rng.standard_normal((k, d, d)), rng.standard_normal((k, d, n_f))
    w, v = rng.standard_normal((m, k + 1, d)), rng.standard_normal((m, n_f))
    z, r = rng.standard_normal((k, d)), rng.standard_normal(m)
    chain = ChainReduction.reduce(a, b, t, w, v, rows=rows)
    assert len(chain.levels) >= 1 and chain.system().shape[0] <= max(rows, d + m)
    z_rest, r_rest, pivots = chain.forward(z, r)
    x = np.linalg.solve(chain.system(), np.concatenate([z_rest.ravel(), r_rest]))
    kept = chain.chain_a.shape[0] + 1
    y = chain.back(x[: kept * d].reshape(kept, d), x[kept * d :], pivots)
    chain_residual = (a @ y[:-1, :, None] + b @ y[1:, :, None])[:, :, 0] + t @ x[kept * d :] - z
    border_residual = np.einsum("mkd,kd->m", w, y) + v @ x[kept * d :] - r
    assert np.max(np.abs(chain_residual)) < 1e-10 and np.max(np.abs(border_residual)) < 1e-10


def test_end_pencil_is_the_last_equation_of_the_chain_reduction():
    """The border-free reduction ends in an equation equivalent to the full one's (the same rows
    up to an invertible left factor, as it rescales its rows), waiting equations included."""
    rng = np.random.default_rng(7)
    a, b = rng.standard_normal((13, 3, 3)), rng.standard_normal((13, 3, 3))
    full = ChainReduction.reduce(a, b)
    end = np.concatenate(end_pencil(a, b), axis=1)
    rows = np.concatenate([full.a, full.b], axis=1)
    left = end @ np.linalg.pinv(rows)
    assert np.allclose(left @ rows, end, rtol=0, atol=1e-13)
    assert np.allclose(np.linalg.norm(end, axis=1), 1.0)


def _counting_forced():
    """The forced Duffing problem with ``F`` inactive, and a counter of field evaluations."""
    calls = []

    def f(t, x, p):
        calls.append(1)
        return _forced(t, x, p)

    field = VectorField(dim=2, parameters=("Omega", "F"), f=f, autonomous=False, period_parameter="Omega")
    t = np.arange(40) * 2 * np.pi / 40
    return forced_periodic_orbit(field, 0.5 * np.stack([np.cos(t), -np.sin(t)]), [1.2, 0.3], ntst=16, ncol=4), calls


def test_inactive_parameter_columns_are_evaluated_only_for_a_right_hand_side_that_needs_them():
    problem, calls = _counting_forced()
    values = problem.parameter_values(problem.u0)
    system = ExtendedSystem(problem, ("Omega",), values, WorkCounters())
    U = np.concatenate([problem.u0, [values["Omega"]]])
    rng = np.random.default_rng(3)
    row = rng.standard_normal(U.size)
    lu = factorize(system.bordered_jacobian(U, row), WorkCounters())
    condensed = problem.linear_solver(system, U, row, None)
    pinned_row = problem.n_equations + system.names.index("F")
    for pinned_value in (0.0, 1.0):  # b_m = 0 (Newton steps, tangents), then b_m != 0
        rhs = rng.standard_normal(U.size)
        rhs[pinned_row] = pinned_value
        before = len(calls)
        expected = lu.solve(rhs)
        got = condensed.solve(rhs)
        assert np.max(np.abs(got - expected)) < 1e-10 * np.max(np.abs(expected))
        assert (len(calls) > before) == (pinned_value != 0.0)


def test_continuation_with_inactive_parameters_equals_sparse_lu(sl_field, sl_samples):
    t, x = sl_samples(1.0, 1.0, 0.0)
    problem = periodic_orbit(sl_field, t, 1.05 * x, {"mu": 1.0, "omega": 1.0, "beta": 0.3, "lam": 0.5},
                             ntst=10, ncol=4)
    runs = [continuation(p, active=("mu", "T"), bounds={"mu": (0.5, 1.5)}, settings=Settings(h0=0.1, hmax=0.3))
            for p in (problem, attrs.evolve(problem, linear_solver=None))]
    condensed, sparse = runs
    assert condensed.n_points == sparse.n_points > 5
    assert np.max(np.abs(np.array(condensed.solutions) - np.array(sparse.solutions))) < 1e-10


def test_a_problem_without_its_parameter_monitors_is_refused():
    problem = _vdp_problem(10, 4)
    other = ProblemBuilder("other")
    other.add_unknowns("x", problem.u0)
    other.set_linear_solver(problem.linear_solver)
    coll = problem.zeros[0]
    other.add_zero(coll.name, coll.fn, coll.idx, dim=coll.dim, jac=coll.jac)
    other.add_parameters(("T",), [problem.slices["po.T"][0]])
    stranger = other.build()
    system = ExtendedSystem(stranger, ("T",), stranger.parameter_values(stranger.u0), WorkCounters())
    with pytest.raises(ProblemSpecError, match="no monitors of the segment's parameters"):
        stranger.linear_solver(system, np.append(stranger.u0, 1.0), np.ones(stranger.dim + 1), None)
