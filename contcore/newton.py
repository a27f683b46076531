"""Newton's method on the bordered (pseudo-arclength) system with sparse LU."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from attrs import define, frozen


@define
class WorkCounters:
    """Work done by a run: residuals, Jacobians, LU factorisations, Newton iterations, and the
    probes of the chord check (:mod:`contcore.chord_check`) with the steps they refused."""

    residuals: int = 0
    jacobians: int = 0
    factorizations: int = 0
    newton_iterations: int = 0
    krylov_iterations: int = 0
    chord_probes: int = 0
    chord_refusals: int = 0

    def as_dict(self) -> dict:
        """Counters as a plain dict."""
        return {
            "residuals": self.residuals,
            "jacobians": self.jacobians,
            "factorizations": self.factorizations,
            "newton_iterations": self.newton_iterations,
            "krylov_iterations": self.krylov_iterations,
            "chord_probes": self.chord_probes,
            "chord_refusals": self.chord_refusals,
        }


@frozen(kw_only=True, eq=False)
class NewtonResult:
    """Outcome of a bordered Newton solve.

    ``lu`` is the factorisation of the last bordered matrix (reused for the tangent),
    ``lu_at`` the point whose bordered matrix it is (``None``: a point within the corrector's
    tolerance of ``x``), ``history`` the residual norms, ``message`` why it stopped.
    """

    converged: bool
    x: np.ndarray
    iterations: int
    history: tuple
    message: str
    lu: object = None
    lu_at: np.ndarray | None = None


ORDERINGS = ("COLAMD", "MMD_AT_PLUS_A")


def factorize(matrix, counters: WorkCounters, ordering: str = "COLAMD"):
    """Sparse LU of ``matrix`` with column ``ordering``; ``None`` when exactly singular."""
    counters.factorizations += 1
    try:
        return spla.splu(matrix if isinstance(matrix, sp.csc_matrix) else sp.csc_matrix(matrix),
                         permc_spec=ordering)
    except RuntimeError:
        return None


def sparsest_ordering(matrix) -> str:
    """The column ordering of :data:`ORDERINGS` with the fewest nonzeros in ``L + U``.

    The dense arclength row makes COLAMD fill in collocation systems heavily (about 5x
    more than minimum degree on ``A^T + A``), while minimum degree is slow to compute on
    banded systems with a dense row; counting the fill once per run picks per problem,
    deterministically.
    """
    matrix = sp.csc_matrix(matrix)
    best, fill = ORDERINGS[0], None
    for ordering in ORDERINGS:
        try:
            lu = spla.splu(matrix, permc_spec=ordering)
        except RuntimeError:
            continue
        nnz = lu.L.nnz + lu.U.nnz
        if fill is None or nnz < 0.8 * fill:
            best, fill = ordering, nnz
    return best


def bordered(jac: sp.csr_array, row: np.ndarray) -> sp.csc_matrix:
    """``[[J], [row]]`` as CSC (the extra row is the arclength constraint)."""
    return sp.csc_matrix(sp.vstack([sp.csr_matrix(jac), sp.csr_matrix(row.reshape(1, -1))]))


def bordered_newton(system, x0, row, target, counters, tol=1e-10, max_iter=10, reuse=0.0):
    r"""Solve ``H(x) = 0, row . x = target`` by Newton's method, finishing with chord steps.

    ``system`` provides ``residual(x)`` and ``bordered_solver(x, row, residual)``: the
    bordered Jacobian ``[[H_x], [row^T]]`` factorised (sparse LU, or a preconditioned GMRES
    solver for matrix-free problems, :mod:`contcore.krylov`).
    Convergence: ``|dx|_inf <= tol (1 + |x|_inf)`` and ``|H|_inf <= sqrt(tol)``;
    divergence (residual growing by 1e6 or non-finite) stops early.

    With ``reuse > 0`` an iterate within ``reuse (1 + |x|_inf)`` of the point of the last factorisation takes its
    update from that factorisation instead of a new one (a chord step, Kelley, *Solving
    Nonlinear Equations with Newton's Method*, SIAM 2003, sec. 2.3).  With ``d`` that distance
    the chord update is the Newton update to a relative ``O(d)``, so once Newton's quadratic
    convergence has brought the update to ``d <= reuse`` the remaining update (of size ``d^2``)
    needs no new factorisation: a typical correction ``1e-2 -> 1e-6 -> 1e-12`` does two
    factorisations instead of three, with the same iterates to rounding and the same
    iteration count (the step control reads it).  The returned ``lu`` is then that of the
    point ``lu_at``, within ``reuse (1 + |x|_inf)`` of the solution: a tangent solved with it
    is refined at the solution (:func:`contcore.extended_system.unit_null_vector`).
    ``reuse = 0`` (the default, every step of the atlas) is Newton's method, one factorisation
    per iteration; event location passes ``reuse`` for its trial points, whose factorisation
    it does not use (:mod:`contcore.corrector`, point 6).
    """
    x = np.array(x0, dtype=float)
    history = []
    lu = at = None
    drift = np.inf  # |x - the point of lu|_inf
    for it in range(1, max_iter + 1):
        res = system.residual(x)
        counters.residuals += 1
        rnorm = float(np.max(np.abs(res))) if res.size else 0.0
        history.append(rnorm)
        if not np.isfinite(rnorm):
            return NewtonResult(converged=False, x=x, iterations=it, history=tuple(history),
                                message="residual is NaN or inf", lu=lu, lu_at=at)
        if it > 2 and rnorm > 1e6 * max(history[0], 1e-12):
            return NewtonResult(converged=False, x=x, iterations=it, history=tuple(history),
                                message="Newton diverged", lu=lu, lu_at=at)
        xnorm = float(np.max(np.abs(x))) if x.size else 0.0
        if drift > reuse * (1.0 + xnorm):
            counters.jacobians += 1
            lu = system.bordered_solver(x, row, res)
            at, drift = x, 0.0
            if lu is None:
                return NewtonResult(converged=False, x=x, iterations=it, history=tuple(history),
                                    message=_singular_reason(system, x, row, res), lu=None)
        rhs = -np.concatenate([res, [row @ x - target]])
        dx = lu.solve(rhs)
        counters.newton_iterations += 1
        x = x + dx
        if not np.all(np.isfinite(x)):
            return NewtonResult(converged=False, x=x, iterations=it, history=tuple(history),
                                message="Newton update is NaN or inf", lu=lu, lu_at=at)
        step = float(np.max(np.abs(dx)))
        drift += step
        if step <= tol * (1.0 + float(np.max(np.abs(x)))) and rnorm <= np.sqrt(tol):
            return NewtonResult(converged=True, x=x, iterations=it, history=tuple(history),
                                message="converged", lu=lu, lu_at=at)
    return NewtonResult(converged=False, x=x, iterations=max_iter, history=tuple(history),
                        message=f"no convergence in {max_iter} iterations", lu=lu, lu_at=at)


def _singular_reason(system, x, row, res) -> str:
    """Why the bordered Jacobian could not be factorised: NaN/inf entries (the field left its
    domain, e.g. a derivative by finite differences across it) or true singularity."""
    assemble = getattr(system, "bordered_jacobian", None)
    if assemble is not None and not np.all(np.isfinite(assemble(x, row, res).data)):
        return "Jacobian is NaN or inf"
    return "singular Jacobian"


def permutation_sign(perm: np.ndarray) -> int:
    """Sign (+1/-1) of a permutation given as an index array: ``(-1)^(n - cycles)``.

    Each element's cycle is labelled by the smallest index in it, found by pointer doubling
    (after ``k`` rounds every label is the minimum over ``2^k`` steps along the cycle), so
    the cost is ``log2 n`` vectorised passes instead of a Python loop over the elements.
    """
    perm = np.asarray(perm, dtype=np.int64).reshape(-1)
    label = np.arange(perm.size)
    jump = perm
    for _ in range(max(int(perm.size - 1).bit_length(), 0)):
        label = np.minimum(label, label[jump])
        jump = jump[jump]
    cycles = int(np.count_nonzero(label == np.arange(perm.size)))
    return -1 if (perm.size - cycles) % 2 else 1


def determinant_sign(lu) -> int:
    """Sign of the determinant of the matrix factorised by ``lu`` (scipy SuperLU)."""
    diag = lu.U.diagonal()
    sign = int(np.prod(np.sign(diag)))
    return sign * permutation_sign(lu.perm_r) * permutation_sign(lu.perm_c)
