r"""Matrix-free bordered solves: GMRES with a block-elimination preconditioner.

A zero function may give its Jacobian only as products ``J w`` (``jvp``) and an approximate
inverse of a square block of it (``preconditioner``): shooting residuals of large models,
whose dense monodromy is never formed.  The bordered system of the atlas

.. math:: A = \begin{pmatrix} J_C & J_O \\ B & D \end{pmatrix}

splits the unknowns into the *preconditioned* columns ``C`` (one square block per
matrix-free function) and the few *other* columns ``O`` (parameters, the arclength border);
``B, D`` are the assembled rows of every other function.  The preconditioner is the exact
inverse of ``A`` with ``J_C`` replaced by ``P^{-1}`` (``P`` the function's approximate inverse)
by block elimination,

.. math:: y_O = S^{-1}(r_O - B P r_C), \quad y_C = P (r_C - J_O y_O),
          \quad S = D - B P J_O,

with ``J_O`` formed by one product per other column the function reads.  GMRES on
``A \tilde A^{-1}`` then only sees ``(J_C - P^{-1}) P``: the part of the Jacobian that the
preconditioner misses (for shooting with a modal linear inverse: the nonlinear coupling).
"""

from __future__ import annotations

import logging

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contcore.errors import ConvergenceError, ProblemSpecError
from contcore.problem import triplets

log = logging.getLogger(__name__)


def gmres(matvec, b: np.ndarray, rtol: float, max_iter: int, precondition=None):
    r"""Right-preconditioned GMRES without restart: ``x`` minimising ``|b - A x|_2`` over the Krylov space.

    Solves ``A M^{-1} y = b``, ``x = M^{-1} y`` (``precondition`` applies ``M^{-1}``; identity if
    ``None``) by ``scipy.sparse.linalg.gmres`` on the ``LinearOperator`` ``A M^{-1}`` (one cycle of
    at most ``max_iter`` products, so no restart); stops when the residual is at most
    ``rtol |b|_2``.  Returns ``(x, iterations, ratio)``, ``ratio`` the last relative residual
    of the least-squares problem.  (scipy's and the former own Arnoldi took the same products,
    25 / 26 on a 14520-unknown test, and the same time within the noise of the loaded machine.)
    """
    precondition = precondition or (lambda r: r)
    b = np.asarray(b, float)
    if not np.any(b):
        return np.zeros_like(b), 0, 0.0
    history = []
    op = spla.LinearOperator((b.size, b.size), matvec=lambda y: matvec(precondition(y)), dtype=float)
    y, _ = spla.gmres(op, b, rtol=rtol, atol=0.0, restart=max_iter, maxiter=1,
                      callback=history.append, callback_type="pr_norm")
    return precondition(y), len(history), float(history[-1]) if history else 0.0


class BorderedKrylovSolver:
    """Solves with the bordered Jacobian ``[[H_U], [row^T]]`` of a problem with matrix-free zeros.

    Built once per corrector iteration, like a sparse LU: ``solve(rhs)`` runs GMRES to
    ``rtol`` (at most ``max_iter`` products of the matrix-free functions).

    Parameters
    ----------
    system : ExtendedSystem
        The continuation system (its problem has at least one zero function with ``jvp``).
    U : (N,) array
        Where the Jacobian is taken.
    row : (N,) array
        The border row.
    residual : (N - 1,) array or None
        ``H(U)`` if already known (forward-difference blocks reuse it).
    rtol, max_iter : float, int
        GMRES relative tolerance and product budget of one solve.
    """

    #: a chord step (:func:`contcore.newton.bordered_newton` with ``reuse``) saves a
    #: factorisation, and this solver has none: its products at an earlier iterate cost as
    #: much as at the current one, and more where the problem keeps the linearisation of its
    #: last point only (a shooting march: a chord step there marched the old orbit again)
    reusable = False

    def __init__(self, system, U, row, residual, rtol: float, max_iter: int):
        problem = system.problem
        self.u = U[: problem.dim]
        self.rtol, self.max_iter = rtol, max_iter
        self.counters = system.counters
        self.size = U.size
        self.free = [f for f in problem.zeros if f.jvp is not None]
        offsets = np.cumsum([0] + [f.dim for f in problem.zeros])
        self.free_rows = {f.name: np.arange(o, o + f.dim) for f, o in zip(problem.zeros, offsets) if f.jvp is not None}
        self.assembled = self._assemble(system, U, row, residual, offsets)
        self._prepare_preconditioner()

    def _assemble(self, system, U, row, residual, offsets):
        problem = system.problem
        n_eq, n_par, dim = problem.n_equations, len(system.names), problem.dim
        parts = []
        for f, o in zip(problem.zeros, offsets):
            if f.jvp is None:
                f_res = None if residual is None else residual[o : o + f.dim]
                parts.append(triplets((f,), self.u, f_res, row_offset=o))
        parts.append(triplets(problem.monitors, self.u, None, row_offset=n_eq))
        n_act = len(system.active)
        parts.append((n_eq + system.active_pos, dim + np.arange(n_act), -np.ones(n_act)))
        parts.append((np.full(U.size, n_eq + n_par), np.arange(U.size), np.asarray(row, float)))
        rows, cols, vals = (np.concatenate([p[k] for p in parts]) for k in range(3))
        return sp.csr_array((vals, (rows, cols)), shape=(U.size, U.size))

    def _product(self, f, w):
        out = np.asarray(f.jvp(self.u[f.idx], w[f.idx], f.data), dtype=float).reshape(-1)
        if out.shape != (f.dim,):
            raise ProblemSpecError(f"`jvp` of {f.name!r} returned shape {out.shape}, expected ({f.dim},)")
        return out

    def matvec(self, w: np.ndarray) -> np.ndarray:
        """``A w``: assembled rows plus every matrix-free function's product."""
        out = self.assembled @ w
        for f in self.free:
            out[self.free_rows[f.name]] += self._product(f, w)
        return out

    def _prepare_preconditioner(self):
        self.inverses, columns = [], []
        for f in self.free:
            local, solve = f.preconditioner(self.u[f.idx], f.data)
            local = np.asarray(local, dtype=np.int64).reshape(-1)
            if local.size != f.dim:
                raise ProblemSpecError(
                    f"preconditioner of {f.name!r} covers {local.size} columns; it must invert a "
                    f"square block ({f.dim} columns of the unknowns it reads)")
            self.inverses.append(solve)
            columns.append(f.idx[local])
        self.C = np.concatenate(columns)
        self.R = np.concatenate([self.free_rows[f.name] for f in self.free])
        mask = np.ones(self.size, dtype=bool)
        mask[self.C] = False
        self.O = np.flatnonzero(mask)
        other_rows = np.ones(self.size, dtype=bool)
        other_rows[self.R] = False
        self.RO = np.flatnonzero(other_rows)
        J_O = np.zeros((self.R.size, self.O.size))
        for k, j in enumerate(self.O):
            e = np.zeros(self.size)
            e[j] = 1.0
            if any(j in f.idx for f in self.free):
                J_O[:, k] = self.matvec(e)[self.R]
            else:
                J_O[:, k] = (self.assembled @ e)[self.R]
        self.PJ = np.column_stack([self._apply_p(J_O[:, k]) for k in range(self.O.size)]) \
            if self.O.size else np.zeros((self.R.size, 0))
        lower = self.assembled[self.RO]
        self.B = lower[:, self.C]
        self.D = lower[:, self.O].toarray()
        schur = self.D - self.B @ self.PJ
        try:
            self.schur = sla.lu_factor(schur, check_finite=True)
        except (ValueError, sla.LinAlgError) as exc:
            raise ConvergenceError(f"the bordered preconditioner is singular ({exc}); "
                                   "the border row is tangent to the parameter columns") from exc

    def _apply_p(self, r_c: np.ndarray) -> np.ndarray:
        out, start = np.empty_like(r_c), 0
        for f, solve in zip(self.free, self.inverses):
            out[start : start + f.dim] = solve(r_c[start : start + f.dim])
            start += f.dim
        return out

    def precondition(self, r: np.ndarray) -> np.ndarray:
        """``\\tilde A^{-1} r`` by block elimination (module docstring)."""
        pr = self._apply_p(r[self.R])
        y = np.empty_like(r)
        y_o = sla.lu_solve(self.schur, r[self.RO] - self.B @ pr) if self.O.size else np.zeros(0)
        y[self.O] = y_o
        y[self.C] = pr - self.PJ @ y_o
        return y

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``A^{-1} rhs`` by preconditioned GMRES to ``rtol``."""
        x, iterations, ratio = gmres(self.matvec, np.asarray(rhs, float), self.rtol, self.max_iter,
                                     self.precondition)
        self.counters.krylov_iterations += iterations
        if ratio > self.rtol:
            log.info("GMRES stopped at relative residual %.2e > %.1e after %d products",
                     ratio, self.rtol, iterations)
        return x
