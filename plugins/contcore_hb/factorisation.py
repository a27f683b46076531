r"""One sparse LU per orbit for large harmonic-balance problems: Hill's method and the corrector.

At an orbit ``X`` the matrix ``Q(sigma) = Delta_0 + sigma Delta_1 + sigma^2 Delta_2`` (the
Hill matrices, spec harmonic_balance.md §2, ``Delta_0 = J_X``; ``sigma`` the real shift
``1e-3 Omega`` of :class:`~contcore_hb.orbit.BalanceSpec`) is factorised once by SuperLU in the
DOF-major nested-dissection order of :class:`~contcore_hb.blocks.HarmonicBlocks` (no
ordering, diagonal pivoting preferred).  That one LU serves

* **Hill's method**: the eigenvalues of the quadratic problem nearest ``sigma`` by
  shift-invert Arnoldi (:func:`contcore_hb.hill.shift_invert`), each product one pair of
  triangular solves, with no inner iteration;
* **the corrector** of the following continuation steps: the bordered Jacobian
  ``A = [[J_X, B], [R, T]]`` of the atlas (the balance rows and ``X`` columns, and the
  parameter columns, monitor rows and arclength row that the kernel adds, ``q`` of each)
  is solved by right-preconditioned GMRES (``scipy.sparse.linalg.gmres``) to the relative
  residual 1e-12 or the backward error 1e-15 (the accuracy of a direct solve, as the kernel's
  checklist asks, :mod:`contcore.linear_solver`) with the preconditioner

  .. math:: P^{-1} r = \begin{pmatrix} y - Z s \\ s \end{pmatrix}, \quad y = Q^{-1} r_1,
            \quad s = S^{-1} (r_2 - R y), \quad Z = Q^{-1} B, \quad S = T - R Z,

  the block inverse of ``A`` with ``J_X`` replaced by the factorised ``Q(sigma)`` of the last
  orbit.  ``Q(sigma)`` stays regular through folds (where ``J_X`` is singular), differs from
  ``J_X`` by ``sigma Delta_1 + sigma^2 Delta_2`` (relative size ``~ 2 sigma / Omega``) and by
  one continuation step, so GMRES takes a few products.  If it takes more than
  ``refactor_after``, ``Q(sigma)`` is factorised at the current point and the solve repeated;
  a solve that fails with a fresh factorisation raises
  :class:`~contcore.errors.ConvergenceError` (the run then ends failed, its points kept).

Against the kernel's checklist (:mod:`contcore.linear_solver`): a bordered Jacobian that GMRES
cannot solve with a fresh factorisation raises instead of returning ``None`` (a forced orbit's
branch has no branch points; a singular ``A`` there means a failed run, not a step to halve);
and a solve depends on which orbit's LU preconditions it, i.e. on the run's history, so one run
repeats bit for bit but a lone call need not equal the default solver's to the last bit (it
agrees to the stopping tolerance, ``test_factorisation.py``).

Counters (``factorisations``, ``hill_solves``, ``gmres_products``, ``solves``) are kept for the
benchmarks.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_hb.blocks import HarmonicBlocks
from contcore_hb.hill import exponents_from, shift_invert


class _Factor:
    """The LU of ``(L / s) Q(sigma)`` (scaled like the problem's Jacobian) at one orbit."""

    def __init__(self, lu, generation: int, key: bytes):
        self.lu, self.generation, self.key = lu, generation, key


class BalanceFactorisation:
    """Hill exponents and the bordered linear solver of one harmonic-balance problem.

    Parameters
    ----------
    spec : BalanceSpec
        The problem's definition (balance, length ``L``, shift, ``n_eigs``).
    function : str
        Name of the balance zero function.
    refactor_after : int
        GMRES products above which the preconditioner is refactorised at the current point.
    rtol, backward_tol : float
        A bordered solve stops at the relative residual ``rtol`` or at the normwise backward
        error ``|r| / (|A|_F |y| + |b|) = backward_tol`` (that of a direct solve; the
        corrections late in Newton's iteration have ``|b|`` far below ``|A| |y|``).
    """

    def __init__(self, spec, function: str, refactor_after: int = 12, rtol: float = 1e-12,
                 backward_tol: float = 1e-15):
        self.spec, self.function = spec, function
        self.refactor_after, self.rtol, self.backward_tol = int(refactor_after), float(rtol), float(backward_tol)
        self.blocks = HarmonicBlocks(spec.balance)
        self._factor: _Factor | None = None
        self._values = (None, None)
        self._hill = (None, None)
        self._last_vectors = None
        self.factorisations = self.hill_solves = self.gmres_products = self.solves = 0

    # -- matrices at one orbit ---------------------------------------------------------
    def values(self, v: np.ndarray):
        """``(Delta_0, Delta_1)`` block values at ``v = (X / L, Omega, eps)`` (last one cached)."""
        key = np.asarray(v, float).tobytes()
        if self._values[0] != key:
            X, omega, _ = self.spec.split(v)
            self._values = (key, self.blocks.values(X, omega))
        return self._values[1]

    def shifted(self, v: np.ndarray, sigma: float) -> sp.bsr_array:
        """``Q(sigma)`` at ``v`` (DOF-major, permuted, unscaled)."""
        delta0, delta1 = self.values(v)
        return self.blocks.matrix(delta0 + sigma * delta1 + sigma**2 * self.blocks.mass_values())

    def factorise(self, v: np.ndarray) -> _Factor:
        """Factorise ``(L / s) Q(sigma)`` at ``v`` and keep it as the preconditioner."""
        spec = self.spec
        sigma = spec.shift * spec.split(v)[1]
        q = sp.csc_matrix(self.shifted(v, sigma).tocsc() * (spec.length / spec.force_scale))
        self.factorisations += 1
        try:
            lu = spla.splu(q, permc_spec="NATURAL", diag_pivot_thresh=0.01, options={"SymmetricMode": True})
        except RuntimeError as exc:
            raise ConvergenceError(
                f"harmonic balance: Q(sigma) at Omega = {spec.split(v)[1]:.8g} is singular ({exc}); the shift "
                "sigma is a Floquet exponent: change BalanceSpec.shift") from None
        self._factor = _Factor(lu, self.blocks.generation, np.asarray(v, float).tobytes())
        return self._factor

    # -- Hill ----------------------------------------------------------------------------
    def exponents(self, v: np.ndarray):
        """:class:`~contcore_hb.hill.HillExponents` nearest the shift at ``v`` (cached per ``v``)."""
        key = np.asarray(v, float).tobytes()
        if self._hill[0] == key:
            return self._hill[1]
        spec, blocks = self.spec, self.blocks
        X, omega, _ = spec.split(v)
        sigma = spec.shift * omega
        factor = self.factorise(v)
        unscale = spec.length / spec.force_scale
        delta0 = blocks.matrix(self.values(v)[0])
        balance = spec.balance
        m, n = balance.basis.size, balance.n
        if balance.velocity_dependent:
            damping = blocks.matrix(self.values(v)[1])

            def delta1(p):
                return blocks.from_blocked(damping @ blocks.to_blocked(p))
        else:  # Delta_1 = 2 Omega D (x) M + I (x) C: two products with n x n matrices
            def delta1(p):
                P = p.reshape(m, n)
                return (2 * omega * (balance.basis.derivative @ balance.mass_product(P))
                        + balance.damping_product(P)).ravel()

        def delta2(p):
            return balance.mass_product(p.reshape(m, n)).ravel()

        def solve(r):
            return blocks.from_blocked(factor.lu.solve(blocks.to_blocked(r)) * unscale)

        def products(p):
            if np.iscomplexobj(p):
                parts = [products(p.real), products(p.imag)]
                return tuple(a + 1j * b for a, b in zip(*parts))
            return blocks.from_blocked(delta0 @ blocks.to_blocked(p)), delta1(p), delta2(p)

        self.hill_solves += 1
        lam, vectors = shift_invert(solve, lambda p: delta1(p) + sigma * delta2(p), delta2, m * n, spec.n_eigs,
                                    sigma, v0=self._start_vector(m * n), full=True)
        self._last_vectors = vectors
        hill = exponents_from(lam, vectors[: m * n], products, omega, m, n, complete=False)
        self._hill = (key, hill)
        return hill

    def _start_vector(self, size: int):
        """Arnoldi's start: the real part of the sum of the last orbit's eigenvectors (they
        change little along a branch), normalised; ``None`` (the default start) at the first."""
        if self._last_vectors is None or self._last_vectors.shape[0] != 2 * size:
            return None
        start = np.real(self._last_vectors.sum(axis=1))
        norm = np.linalg.norm(start)
        return start / norm if norm > 0 else None

    # -- the bordered solver (contcore.linear_solver checklist) --------------------------
    def __call__(self, system, U, row, residual=None):
        problem = system.problem
        offset, zero = 0, None
        for f in problem.zeros:
            if f.name == self.function:
                zero = f
                break
            offset += f.dim
        size = self.spec.balance.size
        if zero is None or zero.idx.size != size + 2:
            raise ProblemSpecError(
                f"problem {problem.name!r} has no harmonic-balance zero function {self.function!r}; "
                "its factorised linear solver does not apply")
        n_rows = problem.n_equations + len(system.names) + 1
        if n_rows != U.size:
            raise ProblemSpecError(f"bordered system of {problem.name!r} is not square ({n_rows} x {U.size})")
        v = U[: problem.dim][zero.idx]
        x_cols, p_cols = zero.idx[:size], zero.idx[size:]
        h_rows = offset + np.arange(size)
        others_rows = np.setdiff1d(np.arange(n_rows), h_rows)
        others_cols = np.setdiff1d(np.arange(U.size), x_cols)
        rows, cols, vals = system.bordered_triplets(U, row, residual, skip=(zero,))
        where = np.searchsorted(others_rows, rows)
        dense = np.zeros((others_rows.size, U.size))
        np.add.at(dense, (where, cols), vals)
        spec = self.spec
        scale = spec.length / spec.force_scale
        X, omega, _ = spec.split(v)
        jacobian = self.blocks.matrix(self.values(v)[0] * scale)
        border = np.zeros((size, others_cols.size))
        d_omega = spec.balance.d_omega(X, omega)
        border[:, np.searchsorted(others_cols, p_cols)] = np.column_stack(
            [d_omega.ravel(), -spec.balance.external(1.0).ravel()]) / spec.force_scale
        if self._factor is None or self._factor.generation != self.blocks.generation:
            self.factorise(v)
        return _BorderedSolve(self, jacobian, self.blocks.to_blocked(border), dense[:, x_cols],
                              dense[:, others_cols], h_rows, others_rows, x_cols, others_cols, v)


class _BorderedSolve:
    """``solve(rhs)`` of one bordered Jacobian by GMRES with the block preconditioner (module docstring)."""

    def __init__(self, owner, jacobian, border, lower, corner, h_rows, o_rows, x_cols, o_cols, v):
        self.owner, self.jacobian, self.border, self.lower, self.corner = owner, jacobian, border, lower, corner
        self.h_rows, self.o_rows, self.x_cols, self.o_cols, self.v = h_rows, o_rows, x_cols, o_cols, v
        self.size = h_rows.size + o_rows.size
        self._prepare()

    def _prepare(self):
        factor = self.owner._factor
        self.factor = factor
        blocks = self.owner.blocks
        self.lower_b = blocks.to_blocked(self.lower.T).T  # R in the blocked numbering of the X columns
        self.z = factor.lu.solve(self.border) if self.border.size else self.border
        schur = self.corner - self.lower_b @ self.z
        self.schur = sla.lu_factor(schur, check_finite=True)
        self.norm = np.sqrt(sum(np.sum(np.square(a)) for a in (
            self.jacobian.data, self.border, self.lower_b, self.corner)))

    def _split(self, y):
        return y[: self.h_rows.size], y[self.h_rows.size :]

    def _apply(self, y):
        self.owner.gmres_products += 1
        yx, yo = self._split(y)
        return np.concatenate([self.jacobian @ yx + self.border @ yo, self.lower_b @ yx + self.corner @ yo])

    def _precondition(self, r):
        r1, r2 = self._split(r)
        y = self.factor.lu.solve(r1)
        s = sla.lu_solve(self.schur, r2 - self.lower_b @ y)
        return np.concatenate([y - self.z @ s, s])

    def _gmres(self, b):
        """GMRES to ``|r| <= max(rtol |b|, eta (|A|_F |y| + |b|))``, checked on the true residual."""
        owner = self.owner
        op = spla.LinearOperator((self.size, self.size), dtype=float,
                                 matvec=lambda w: self._apply(self._precondition(w)))
        nb = np.linalg.norm(b)
        guess = np.linalg.norm(self._precondition(b))
        w, info = spla.gmres(op, b, rtol=owner.rtol, atol=owner.backward_tol * (self.norm * guess + nb),
                             restart=owner.refactor_after, maxiter=1)
        y = self._precondition(w)
        r = np.linalg.norm(b - self._apply(y))
        return r <= 10 * max(owner.rtol * nb, owner.backward_tol * (self.norm * np.linalg.norm(y) + nb)), y

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``A^{-1} rhs`` to the relative residual ``rtol`` (module docstring)."""
        owner, blocks = self.owner, self.owner.blocks
        owner.solves += 1
        rhs = np.asarray(rhs, float)
        b = np.concatenate([blocks.to_blocked(rhs[self.h_rows]), rhs[self.o_rows]])
        if not np.any(b):
            return np.zeros(self.size)
        ok, y = self._gmres(b)
        if not ok and self.factor.key != self.v.tobytes():
            owner.factorise(self.v)
            self._prepare()
            ok, y = self._gmres(b)
        if not ok:
            raise ConvergenceError(
                f"harmonic balance: GMRES on the bordered Jacobian did not reach rtol = {owner.rtol:.1e} in "
                f"{owner.refactor_after} products with the LU of Q(sigma) at this point (the shift sigma is "
                "near a Floquet exponent, or the point is not regular)")
        out = np.empty(self.size)
        yx, yo = self._split(y)
        out[self.x_cols] = blocks.from_blocked(yx)
        out[self.o_cols] = yo
        return out
