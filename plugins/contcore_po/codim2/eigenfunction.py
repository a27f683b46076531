r"""The Floquet eigenfunction of a collocated cycle as extra unknowns and equations.

For the orbit ``v = (x, [T], p)`` of a :class:`~contcore_po.collocation.segment.CollocationSegment`
with collocation residual ``r(v)``, the eigenfunction ``w`` (values at the ``N`` base points)
and, for the fold of an autonomous cycle, the period component ``beta`` solve the
linearised collocation problem

.. math:: r_x(v)\, w + \beta\, r_T(v) = 0, \qquad w(1) - \sigma\, w(0) = 0,
          \qquad [a^T w = 0], \qquad \tfrac{1}{N} w^T w + \beta^2 = 1,

i.e. ``w' = T f_x(x(t), p) w + beta f(x(t), p)`` discretised by the *same* collocation
scheme as the orbit.  ``sigma = -1`` is period doubling (a multiplier -1, ``beta`` absent);
``sigma = +1`` is the fold of cycles: a multiplier +1 of a forced orbit, or for an
autonomous orbit the null vector ``(w, beta)`` of the orbit's own Jacobian in ``(x, T)``
(collocation, periodicity, phase condition ``a^T w = 0`` with the orbit's phase weights
``a``), which exists exactly where the trivial multiplier 1 becomes double.  Because the
discrete eigenfunction and the discrete monodromy matrix come from the same collocation
Jacobian, the multiplier of the discrete orbit on the curve is ``sigma`` to the Newton
tolerance.  The equations add ``N dim (+1)`` unknowns and one more equation: two system
parameters must be free.

Jacobian: exact in ``(w, beta)`` (the blocks ``r_x``, ``r_T``).  In the states ``x`` it has
the pattern of ``r_x`` with ``T f_x`` replaced by ``T f_xx[w_ik] + beta f_x``, ``w_ik`` the
eigenfunction at the collocation node; by the symmetry of second derivatives

.. math:: \partial_{x_e} (f_x(x) u)_d = \partial_\varepsilon [f_x(x + \varepsilon u)]_{de},

which two central differences of ``f_x`` at all nodes give at once (error ``O(eps^2)``).
The column of ``T`` is exact (``f_x w``), those of ``p`` the same directional differences of
``f_p`` (``partial_{p} (f_x u) = partial_eps f_p(x + eps u)``); for a forced field, whose
node times move with ``Omega``, the ``p`` columns are forward differences of the node terms.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from attrs import field, frozen

from contcore.errors import ConvergenceError
from contcore_po.collocation.segment import CollocationSegment
from contcore_po.phase_condition import PhaseCondition


def _pattern(segment: CollocationSegment) -> sp.csr_matrix:
    """The fixed CSR pattern of ``r_v`` (its data ordered as state then tail columns per row)."""
    jac = segment.jacobian(np.ones(segment.n_unknowns)).copy()
    jac.data[:] = 1.0
    return jac


@frozen(kw_only=True, eq=False)
class EigenfunctionEquations:
    """The equations of the module docstring for one segment.

    Parameters
    ----------
    segment : CollocationSegment
        The orbit's segment (mesh, field, periods).
    sign : float
        ``sigma``: -1 (period doubling) or +1 (fold of cycles).
    with_period : bool
        Carry ``beta`` and the phase row (fold of an autonomous cycle).
    """

    segment: CollocationSegment
    sign: float
    with_period: bool
    pattern: sp.csr_matrix = field(init=False)
    _entries: dict = field(init=False, repr=False)

    def __attrs_post_init__(self):
        pattern = _pattern(self.segment)
        object.__setattr__(self, "pattern", pattern)
        # rows and columns of the Jacobian's entries that do not depend on the point: the
        # collocation rows in v (the pattern of r_v), in (w, [beta]) (its state [and T]
        # columns) and the boundary rows; only their values are computed at each call
        seg, wp = self.segment, int(self.with_period)
        nv, nx, dim, n_eq = seg.n_unknowns, seg.n_states, seg.dim, seg.n_equations
        rows_v = np.repeat(np.arange(n_eq), np.diff(pattern.indptr))
        in_w = pattern.indices < nx + wp  # the columns of r_v that multiply (w, [beta])
        bc_rows = n_eq + np.arange(dim)
        object.__setattr__(self, "_entries", {
            "in_w": in_w,
            "rows": np.concatenate([rows_v, rows_v[in_w], bc_rows, bc_rows]),
            "cols": np.concatenate([pattern.indices, nv + pattern.indices[in_w], nv + nx - dim + np.arange(dim),
                                    nv + np.arange(dim)]).astype(np.int64),
            "bc": np.concatenate([np.ones(dim), np.full(dim, -self.sign)]),
        })

    @property
    def n_extra(self) -> int:
        """Unknowns added: ``N dim`` plus ``beta`` if carried."""
        return self.segment.n_states + int(self.with_period)

    @property
    def n_rows(self) -> int:
        """Equations added: collocation, boundary, [phase], normalisation."""
        return self.segment.n_equations + self.segment.dim + int(self.with_period) + 1

    def split(self, z: np.ndarray):
        """``z = (v, w, [beta]) -> (v, w, beta)`` (``beta = 0`` when not carried)."""
        nv, nx = self.segment.n_unknowns, self.segment.n_states
        beta = float(z[nv + nx]) if self.with_period else 0.0
        return z[:nv], z[nv : nv + nx], beta

    def _direction(self, w, beta):
        tail = np.zeros(self.segment.n_period + self.segment.field.npar)
        if self.with_period:
            tail[0] = beta
        return np.concatenate([w, tail])

    def collocation(self, v, w, beta) -> np.ndarray:
        """``r_x(v) w + beta r_T(v)``."""
        return self.segment.jacobian(v) @ self._direction(w, beta)

    def residual(self, z: np.ndarray, phase: PhaseCondition | None) -> np.ndarray:
        """All rows at ``z``; ``phase`` holds the orbit's phase weights (autonomous fold)."""
        v, w, beta = self.split(z)
        dim = self.segment.dim
        rows = [self.collocation(v, w, beta), w[-dim:] - self.sign * w[:dim]]
        if self.with_period:
            rows.append([phase.weights @ w])
        rows.append([w @ w / self.segment.mesh.npoints + beta ** 2 - 1.0])
        return np.concatenate([np.asarray(r, float).reshape(-1) for r in rows])

    def orbit_derivative(self, v: np.ndarray, w: np.ndarray, beta: float) -> sp.csr_matrix:
        """``d/dv [r_x(v) w + beta r_T(v)]`` on the fixed pattern of ``r_v``.

        ``r_x w + beta r_T`` at node ``(i, k)`` is ``w'_ik - h_i (T f_x(x_ik) w_ik + beta f(x_ik))``;
        its ``x`` derivative is ``-h_i l_j(c_k) (T f_xx[w_ik] + beta f_x(x_ik))``.
        """
        return sp.csr_matrix((self._orbit_derivative_values(v, w, beta), self.pattern.indices, self.pattern.indptr),
                             shape=self.pattern.shape)

    def _orbit_derivative_values(self, v: np.ndarray, w: np.ndarray, beta: float) -> np.ndarray:
        """The entries of :meth:`orbit_derivative` in the order of the pattern's data."""
        seg = self.segment
        mesh, dim = seg.mesh, seg.dim
        x, period, p = seg.split(v)
        xm = seg.node_states(x).reshape(-1, dim).T
        wm = seg.node_states(w.reshape(-1, dim)).reshape(-1, dim).T
        tm = period * mesh.node_times.ravel()
        eps = 6e-6 * (1.0 + float(np.max(np.abs(x)))) / max(float(np.max(np.abs(wm))), 1e-300)
        plus = seg.field.jacobian_x(xm + eps * wm, p, tm)
        minus = seg.field.jacobian_x(xm - eps * wm, p, tm)
        second = period * (np.asarray(plus) - np.asarray(minus)) / (2.0 * eps)
        fx = np.asarray(seg.field.jacobian_x(xm, p, tm)) if self.with_period or seg.field.autonomous else None
        if self.with_period:
            second = second + beta * fx
        a = np.moveaxis(second, 2, 0).reshape(mesh.ntst, mesh.ncol, dim, dim)
        vx = -mesh.h[:, None, None, None, None] * (
            mesh.basis.values[None, :, None, :, None] * a[:, :, :, None, :]
        )
        vx = vx.reshape(mesh.ntst, mesh.ncol, dim, (mesh.ncol + 1) * dim)
        # the (T, p) columns: only the node terms T f_x w + beta f depend on them (the w' part
        # does not)
        h = mesh.h[:, None, None, None]
        if seg.field.autonomous:
            # exact in T (the terms are linear in it); in p by the same directional difference
            # as in x: d/dp (f_x(x, p) w) = d/de f_p(x + e w, p), symmetry of second derivatives
            terms = [np.einsum("dem,em->dm", fx, wm)[:, None, :]]
            if seg.field.npar:
                dp = period * (np.asarray(seg.field.jacobian_p(xm + eps * wm, p, tm))
                               - np.asarray(seg.field.jacobian_p(xm - eps * wm, p, tm))) / (2.0 * eps)
                if self.with_period:
                    dp = dp + beta * np.asarray(seg.field.jacobian_p(xm, p, tm))
                terms.append(dp)
            terms = np.concatenate(terms, axis=1)  # (dim, 1 + npar, m)
            tail = -h * np.moveaxis(terms, 2, 0).reshape(mesh.ntst, mesh.ncol, dim, -1)
            return np.concatenate([vx, tail], axis=3).ravel()

        # a forced field: T = periods 2 pi / Omega and the node times move with Omega, so the
        # p columns are forward differences of the node terms in p
        def node_terms(u):
            _, period_u, p_u = seg.split(u)
            t_u = period_u * mesh.node_times.ravel()
            terms = period_u * np.einsum("dem,em->dm", np.asarray(seg.field.jacobian_x(xm, p_u, t_u)), wm)
            return terms.T.reshape(mesh.ntst, mesh.ncol, dim)

        base = node_terms(v)
        tail = []
        for j in range(seg.n_states, seg.n_unknowns):
            step = 1e-7 * max(1.0, abs(v[j]))
            shifted = v.copy()
            shifted[j] += step
            tail.append(-h[..., 0] * (node_terms(shifted) - base) / step)
        tail = np.stack(tail, axis=-1)
        return np.concatenate([vx, tail], axis=3).ravel()

    def jacobian(self, z: np.ndarray, phase: PhaseCondition | None) -> sp.coo_array:
        """Sparse Jacobian over ``z = (v, w, [beta])``, as COO entries on the fixed pattern.

        The collocation rows are ``[d/dv (r_x w + beta r_T), r_x, [r_T]]``, the boundary rows
        ``w(1) - sigma w(0)`` constant, the phase and normalisation rows dense; no sparse
        matrix is stacked or converted (the kernel takes COO entries as they are).
        """
        v, w, beta = self.split(z)
        seg, entries = self.segment, self._entries
        nv, dim, npts = seg.n_unknowns, seg.dim, seg.mesh.npoints
        rows, cols = [entries["rows"]], [entries["cols"]]
        vals = [self._orbit_derivative_values(v, w, beta), seg.jacobian_values(v)[entries["in_w"]], entries["bc"]]
        row = seg.n_equations + dim
        if self.with_period:
            nz = np.flatnonzero(phase.weights)
            rows.append(np.full(nz.size, row))
            cols.append(nv + nz)
            vals.append(phase.weights[nz])
            row += 1
        norm = np.append(2.0 * w / npts, [2.0 * beta] if self.with_period else [])
        nz = np.flatnonzero(norm)
        rows.append(np.full(nz.size, row))
        cols.append(nv + nz)
        vals.append(norm[nz])
        return sp.coo_array((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                            shape=(self.n_rows, nv + self.n_extra))

    def operator(self, v: np.ndarray, phase: PhaseCondition | None) -> sp.csc_matrix:
        """The square linear operator in ``(w, [beta])`` whose null vector is sought."""
        z = np.concatenate([v, np.zeros(self.n_extra)])
        jac = sp.csr_array(self.jacobian(z, phase))
        return sp.csc_matrix(jac[:-1, self.segment.n_unknowns :])

    def null_vector(self, v: np.ndarray, phase: PhaseCondition | None) -> np.ndarray:
        """Normalised ``(w, [beta])`` at the orbit ``v`` by inverse iteration (sparse LU)."""
        op = self.operator(v, phase)
        try:
            lu = spla.splu(op)
        except RuntimeError:
            # a point located to rounding can make a pivot exactly zero: inverse iteration
            # with a shift of the order of rounding converges to the same null vector
            shift = 1e-14 * float(abs(op).max())
            try:
                lu = spla.splu(sp.csc_matrix(op + shift * sp.eye(op.shape[0], format="csc")))
            except RuntimeError:
                raise ConvergenceError(
                    "the linearised collocation operator is exactly singular in more than one "
                    "direction at this point; start the curve from a nearby point"
                ) from None
        y = np.random.default_rng(2024).standard_normal(op.shape[0])
        for _ in range(3):
            y = lu.solve(y)
            y = y / np.linalg.norm(y)
        w = y[: self.segment.n_states]
        beta = float(y[-1]) if self.with_period else 0.0
        scale = np.sqrt(w @ w / self.segment.mesh.npoints + beta ** 2)
        return y / scale
