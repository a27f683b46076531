r"""The continuation system of a problem over ``U = (u, mu_active)``: a public building block.

A :class:`~contcore.problem.Problem` has zero functions ``F(u) = 0`` and monitor functions
``g(u)`` whose values are the continuation parameters ``mu``.  For a choice of *active*
(free) parameters the atlas continues the solution curve of

.. math:: H(U) = \begin{pmatrix} F(u) \\ g(u) - \mu \end{pmatrix} = 0, \qquad
          U = (u, \mu_{\mathrm{active}}),

where the inactive ``mu_k`` keep their values.  ``H_U = [[F_u, 0], [g_u, -S]]`` (``S`` selects
the active parameters) has a one-dimensional null space on a regular curve: the tangent.
Every corrector step, tangent and event location solves with the bordered Jacobian
``[[H_U], [r^T]]`` (:mod:`contcore.linear_solver`).

Plugins use an :class:`ExtendedSystem` to work with that same system outside a run, e.g. at
a labelled point (branch switching needs the null space of ``H_U`` there)::

    system = ExtendedSystem(problem, active, point.params)
    U = system.unknowns(point.u)
    basis = null_space(system.jacobian(U).toarray())
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
import scipy.sparse as sp

from contcore.krylov import BorderedKrylovSolver
from contcore.newton import WorkCounters, factorize
from contcore.problem import Problem


class ExtendedSystem:
    """The continuation system ``H(U) = 0`` of ``problem`` with the parameters ``active`` free.

    Parameters
    ----------
    problem : Problem
        The problem (zero functions, monitors).
    active : sequence of str
        The active parameters, in the order of ``U``'s tail.
    values : mapping
        ``{name: value}`` of every parameter; the inactive ones stay at these values.
    counters : WorkCounters or None
        Where residuals, Jacobians and factorisations are counted (a fresh one if ``None``).
    ordering : str
        Column ordering of the sparse LU (:data:`contcore.newton.ORDERINGS`).
    krylov : (float, int)
        Relative residual and products per GMRES solve of matrix-free problems.
    """

    def __init__(self, problem: Problem, active, values: Mapping[str, float],
                 counters: WorkCounters | None = None, ordering: str = "COLAMD",
                 krylov: tuple = (1e-8, 60)):
        self.problem = problem
        self.ordering = ordering
        self.krylov = krylov
        self.active = (active,) if isinstance(active, str) else tuple(active)
        self.names = problem.parameters
        self.values = np.array([values[n] for n in self.names], dtype=float)
        self.active_pos = np.array([self.names.index(a) for a in self.active], dtype=np.int64)
        self.counters = WorkCounters() if counters is None else counters

    @property
    def dim(self) -> int:
        """Number of unknowns ``U``: the problem's plus the active parameters."""
        return self.problem.dim + len(self.active)

    def unknowns(self, u: np.ndarray) -> np.ndarray:
        """``U = (u, mu_active)`` with the active parameters' values at ``u``."""
        mu = self.problem.monitor_values(u)
        return np.concatenate([u, mu[self.active_pos]])

    def split(self, U):
        """``(u, mu_active)`` of ``U``."""
        return U[: self.problem.dim], U[self.problem.dim :]

    def mu(self, U) -> np.ndarray:
        """Every parameter's value at ``U``: the active ones from ``U``, the others fixed."""
        mu = self.values.copy()
        mu[self.active_pos] = U[self.problem.dim :]
        return mu

    def residual(self, U) -> np.ndarray:
        """``H(U) = (F(u), g(u) - mu)``."""
        u, _ = self.split(U)
        return np.concatenate([self.problem.residual(u), self.problem.monitor_values(u) - self.mu(U)])

    def jacobian(self, U, res=None) -> sp.csr_array:
        """``H_U = [[F_u, 0], [g_u, -S]]`` (``res``: the residual at ``U``, for differences)."""
        u, _ = self.split(U)
        n_eq = self.problem.n_equations
        f_res = None if res is None else res[:n_eq]
        fu = self.problem.jacobian(u, f_res)
        gu = self.problem.monitor_jacobian(u)
        sel = sp.csr_array(
            (-np.ones(len(self.active)), (self.active_pos, np.arange(len(self.active)))),
            shape=(len(self.names), len(self.active)),
        )
        top = sp.hstack([fu, sp.csr_array((n_eq, len(self.active)))])
        return sp.csr_array(sp.vstack([top, sp.hstack([gu, sel])]))

    def bordered_jacobian(self, U, row, res=None) -> sp.csc_matrix:
        """``[[H_U], [row^T]]`` from COO triplets on the problem's cached pattern (no stacking)."""
        rows, cols, vals = self.bordered_triplets(U, row, res)
        shape = (self.problem.n_equations + len(self.names) + 1, U.size)
        return self.problem.assembly.csc(rows, cols, vals, shape)

    def bordered_triplets(self, U, row, res=None, skip=()):
        """COO triplets of ``[[H_U], [row^T]]`` without the rows of the zero functions in ``skip``.

        Rows keep their numbers in the full matrix (a problem's own linear solver assembles
        what it does not treat itself, :mod:`contcore.linear_solver`).  The entries come in
        the order of :func:`~contcore.problem.triplets` over the zeros, then the monitors.
        """
        u, _ = self.split(U)
        problem = self.problem
        n_eq, n_par, dim = problem.n_equations, len(self.names), problem.dim
        rows, cols, vals = [], [], []
        offset = 0
        for f in problem.zeros + problem.monitors:
            if not any(f is g for g in skip):
                f0 = None
                if res is not None and f.jac is None and f.kind == "zero":
                    f0 = res[offset : offset + f.dim]
                r, c, v = f.jacobian_entries(u, f0)
                rows.append(r + offset)
                cols.append(f.idx[c])
                vals.append(v)
            offset += f.dim
        n_act = len(self.active)
        rows += [n_eq + self.active_pos, np.full(U.size, n_eq + n_par)]
        cols += [dim + np.arange(n_act), np.arange(U.size)]
        vals += [-np.ones(n_act), row]
        return (np.concatenate(rows).astype(np.int64), np.concatenate(cols).astype(np.int64),
                np.concatenate(vals))

    def bordered_solver(self, U, row, res=None):
        """Something with ``solve(rhs)`` for ``[[H_U], [row^T]]``: its sparse LU (``None`` if
        exactly singular), the problem's own solver (:mod:`contcore.linear_solver`) or, for a
        matrix-free problem, a preconditioned GMRES solver."""
        if self.problem.matrix_free:
            return BorderedKrylovSolver(self, U, row, res, *self.krylov)
        if self.problem.linear_solver is not None:
            self.counters.factorizations += 1
            return self.problem.linear_solver(self, U, row, res)
        return factorize(self.bordered_jacobian(U, row, res), self.counters, self.ordering)

    def step_tangent(self, result, row, tol: float, sign: bool = False):
        """``(t, solver)``: the unit tangent at a corrector's solution ``result.x`` (a
        :class:`~contcore.newton.NewtonResult` on the hyperplane of ``row``) and a solver whose
        ``A_r y = e_last`` it is made from (for :func:`~contcore.event_location.bp_sign`).

        That is ``result.lu`` where it factorises the matrix of a point within
        ``tol (1 + |x|_inf)`` of ``x`` (``result.lu_at`` ``None`` or that close).  After chord
        steps it is of a point farther away: then a problem on the kernel's sparse LU whose
        ``sign`` is not asked for refines the tangent at ``x`` with the assembled matrix
        (:func:`unit_null_vector`; an assembly costs less than its LU), any other factorises
        the matrix at ``x`` (a problem's own solver is faster than the generic assembly, a
        matrix-free problem has none, and the branch-point sign is that of ``x``).
        """
        x, at = result.x, result.lu_at
        if at is None or float(np.max(np.abs(x - at))) <= tol * (1.0 + float(np.max(np.abs(x)))):
            return unit_null_vector(result.lu, x.size), result.lu
        if not (sign or self.problem.matrix_free or self.problem.linear_solver is not None):
            matrix = self.bordered_jacobian(x, row)
            return unit_null_vector(result.lu, x.size, lambda v: matrix @ v), result.lu
        self.counters.jacobians += 1
        solver = self.bordered_solver(x, row)
        if solver is None:  # exactly singular at x (a branch point): the nearby point's tangent
            return unit_null_vector(result.lu, x.size), result.lu
        return unit_null_vector(solver, x.size), solver

    def tangent(self, U, row) -> np.ndarray | None:
        """The unit null vector ``t`` of ``H_U`` with ``row . t > 0``, from ``[H_U; row^T] t =
        e_last``; ``None`` where that matrix is exactly singular (a branch point)."""
        self.counters.jacobians += 1
        lu = self.bordered_solver(U, row)
        return None if lu is None else unit_null_vector(lu, U.size)

    def params(self, U) -> dict:
        """``{name: value}`` of every parameter at ``U`` (the monitors' values)."""
        return dict(zip(self.names, self.problem.monitor_values(self.split(U)[0]).tolist()))


def unit_null_vector(lu, size: int, product=None, sweeps: int = 2) -> np.ndarray:
    r"""Solve ``A t = e_last``, ``A = [H_U; row^T]``, with a factorised bordered matrix; normalise.

    ``product``: ``v -> A v`` at the point where ``t`` is wanted, when ``lu`` factorises the
    bordered matrix ``A_0`` of a nearby point instead (the chord steps of
    :func:`contcore.newton.bordered_newton`).  Then ``sweeps`` steps of iterative refinement
    ``t <- t + A_0^{-1} (e_last - A t)`` follow; each multiplies the error by
    ``I - A_0^{-1} A = O(|U - U_0|)``, so two sweeps from ``|U - U_0| <= 1e-6`` leave the
    tangent of a fresh factorisation to rounding.
    """
    rhs = np.zeros(size)
    rhs[-1] = 1.0
    t = lu.solve(rhs)
    if product is not None:
        for _ in range(sweeps):
            t = t + lu.solve(rhs - product(t))
    return t / np.linalg.norm(t)
