"""Matrix-free zero functions: GMRES and the Krylov corrector of the atlas."""

from __future__ import annotations

import numpy as np
import pytest

from contcore import ProblemBuilder, Settings, continuation
from contcore.errors import ProblemSpecError
from contcore.krylov import gmres

N = 12
A_COEF = np.linspace(0.5, 1.5, N)
Q = np.linalg.qr(np.random.default_rng(3).standard_normal((N, N)))[0]


def test_gmres_solves_a_nonsymmetric_system_to_its_tolerance():
    rng = np.random.default_rng(0)
    A = np.eye(30) * 4 + rng.standard_normal((30, 30))
    b = rng.standard_normal(30)
    x, iterations, ratio = gmres(lambda v: A @ v, b, 1e-10, 60)
    assert np.linalg.norm(A @ x - b) <= 1e-9 * np.linalg.norm(b)
    assert ratio <= 1e-10 and iterations <= 30


def test_gmres_with_the_exact_inverse_as_preconditioner_takes_one_product():
    rng = np.random.default_rng(1)
    A = np.eye(20) * 3 + rng.standard_normal((20, 20))
    inverse = np.linalg.inv(A)
    _, iterations, _ = gmres(lambda v: A @ v, rng.standard_normal(20), 1e-12, 20, lambda r: inverse @ r)
    assert iterations == 1


def _residual(v, data):
    z = Q.T @ v[:N]
    return Q @ (z**3 - 3 * z - v[N] * A_COEF)


def _jvp(v, w, data):
    z = Q.T @ v[:N]
    return Q @ ((3 * z**2 - 3) * (Q.T @ w[:N]) - w[N] * A_COEF)


def _crude_inverse(v, data):
    # a constant diagonal guess: GMRES has to do the real work
    return np.arange(N), lambda r: r / 6.0


def _cubic_problem(matrix_free: bool):
    b = ProblemBuilder("rotated cubics")
    z0 = np.full(N, -np.sqrt(3.0))  # z^3 - 3 z = 0 at p = 0
    ix = b.add_unknowns("x", Q @ z0)
    ip = b.add_unknowns("p", [0.0])
    iv = np.concatenate([ix, ip])
    if matrix_free:
        b.add_zero("cubics", _residual, iv, dim=N, jvp=_jvp, preconditioner=_crude_inverse)
    else:
        b.add_zero("cubics", _residual, iv, dim=N)
    b.add_parameters(("p",), ip)
    return b.build()


def test_krylov_corrector_finds_the_closed_form_fold():
    # z_i^3 - 3 z_i = p a_i folds at z_i = -1, p = 2 / a_i: first at p = 2 / max(a)
    settings = Settings(h0=0.05, hmax=0.2, max_steps=200, directions=(1,))
    branch = continuation(_cubic_problem(True), ("p",), bounds={"p": (-1.0, 3.0)}, settings=settings,
                          extrema=("p",))
    folds = [p.params["p"] for p in branch.special_points if p.kind == "EX"]
    assert folds and folds[0] == pytest.approx(2.0 / A_COEF.max(), abs=1e-7)
    assert branch.settings["work"]["krylov_iterations"] > 0


def test_krylov_and_sparse_lu_correctors_trace_the_same_curve():
    settings = Settings(h0=0.05, hmax=0.2, max_steps=15, directions=(1,))
    free = continuation(_cubic_problem(True), ("p",), settings=settings)
    assembled = continuation(_cubic_problem(False), ("p",), settings=settings)
    assert free.columns["p"] == pytest.approx(assembled.columns["p"], abs=1e-7)


def test_matrix_free_problem_refuses_branch_point_detection():
    with pytest.raises(ProblemSpecError, match="detect_bp"):
        continuation(_cubic_problem(True), ("p",), settings=Settings(detect_bp=True))


def test_matrix_free_zero_needs_a_preconditioner():
    b = ProblemBuilder("bad")
    iv = b.add_unknowns("x", np.zeros(2))
    with pytest.raises(ProblemSpecError, match="preconditioner"):
        b.add_zero("f", lambda v, d: v, iv, dim=2, jvp=lambda v, w, d: w)


def test_matrix_free_function_has_no_assembled_jacobian():
    problem = _cubic_problem(True)
    with pytest.raises(ProblemSpecError, match="matrix-free"):
        problem.jacobian(problem.u0)


def test_a_matrix_free_corrector_takes_no_chord_steps_its_products_are_at_the_current_iterate():
    # a chord step saves a factorisation, and GMRES has none: with ``reuse`` its products
    # would be at an earlier iterate, which for a shooting problem (one march cached) meant
    # marching that orbit again at every trial point of an event location (issue 19)
    from contcore.extended_system import ExtendedSystem
    from contcore.newton import WorkCounters, bordered_newton

    at = []
    b = ProblemBuilder("rotated cubics, products recorded")
    ix = b.add_unknowns("x", Q @ np.full(N, -np.sqrt(3.0)))
    ip = b.add_unknowns("p", [0.0])
    iv = np.concatenate([ix, ip])
    b.add_zero("cubics", _residual, iv, dim=N, jvp=lambda v, w, d: (at.append(v.copy()), _jvp(v, w, d))[1],
               preconditioner=_crude_inverse)
    b.add_parameters(("p",), ip)
    problem = b.build()
    work = WorkCounters()
    system = ExtendedSystem(problem, ("p",), {"p": 0.0}, work, "COLAMD", (1e-10, 60))
    U = system.unknowns(problem.u0)
    row = np.zeros(U.size)
    row[-1] = 1.0  # the parameter fixed at 0.5: the curve's point there from a guess 1e-2 away
    guess = U + 1e-2 * np.r_[np.ones(N), 0.0, 0.0]
    res = bordered_newton(system, guess, row, 0.5, work, tol=1e-10, reuse=1e-6)  # event location's TRIAL_REUSE
    assert res.converged and res.iterations >= 3
    assert np.max(np.abs(system.residual(res.x))) < 1e-9 and res.x[-1] == pytest.approx(0.5)
    assert work.jacobians == res.iterations  # a new solver at every iterate
    iterates = {tuple(np.round(v, 14)) for v in at}
    assert len(iterates) == res.iterations  # the products of each solve at its own iterate
