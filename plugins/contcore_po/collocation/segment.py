"""Collocation equations of one trajectory segment ``x' = T f(t, x, p)`` on ``tau in [0, 1]``.

On interval ``i`` (length ``h_i``) with base-point states ``x_{ij}`` the residual at the
Gauss node ``c_k`` is

.. math:: r_{ik} = \\sum_{j=0}^{ncol} x_{ij} \\, \\ell_j'(c_k)
                   - h_i \\, T \\, f\\big(t_{ik}, \\textstyle\\sum_j x_{ij} \\ell_j(c_k), p\\big),

the collocation condition ``dx/dtau = T f`` multiplied by ``h_i`` (COCO's ``coll``, AUTO's
orthogonal collocation).  Time is ``t = T tau``: for an autonomous field the period ``T``
is an unknown; for a forced field it is tied to the forcing frequency ``Omega``
(``VectorField.period_parameter``) by ``T = periods * 2 pi / Omega``.

Unknown layout of the vector ``v`` read by the segment: the states at the ``N`` base
points, row by row (``x.reshape(N, dim)``), then ``T`` (autonomous fields only), then the
``npar`` parameters.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore_po.collocation.mesh import Mesh
from contcore_model.vector_field import VectorField


@frozen(eq=False)
class CollocationSegment:
    """The collocation zero function of a segment and its sparse Jacobian.

    Parameters
    ----------
    field : VectorField
        The vector field (autonomous, or forced with a ``period_parameter``).
    mesh : Mesh
        Mesh and collocation degree.
    periods : int
        Forced fields only: the segment spans ``periods`` forcing periods
        (2 for an orbit born in a period doubling).

    Notes
    -----
    The sparsity pattern is computed once: every collocation row depends on the
    ``(ncol + 1) dim`` states of its interval, on ``T`` and on ``p``, always in the same
    sorted column order, so the CSR arrays ``indices`` and ``indptr`` are fixed and a
    Jacobian evaluation only fills ``data``.
    """

    field: VectorField
    mesh: Mesh
    periods: int = 1
    _indices: np.ndarray = field(init=False, repr=False)
    _indptr: np.ndarray = field(init=False, repr=False)
    _fixed: dict = field(init=False, repr=False)
    _last: dict = field(init=False, repr=False)

    def __attrs_post_init__(self):
        vf = self.field
        if not vf.autonomous and vf.period_parameter is None:
            raise ProblemSpecError(
                f"CollocationSegment: the forced field {vf.name!r} needs a `period_parameter` "
                "(the forcing frequency Omega, T = 2 pi / Omega)"
            )
        if not isinstance(self.periods, (int, np.integer)) or self.periods < 1:
            raise ProblemSpecError(f"CollocationSegment: `periods` = {self.periods!r} must be >= 1")
        ntst, ncol, dim = self.mesh.ntst, self.mesh.ncol, vf.dim
        per_row = (ncol + 1) * dim + self.n_period + vf.npar
        first = (np.arange(ntst) * ncol * dim)[:, None, None, None]
        local = np.arange((ncol + 1) * dim)[None, None, None, :]
        xcols = np.broadcast_to(first + local, (ntst, ncol, dim, (ncol + 1) * dim))
        tail = self.n_states + np.arange(self.n_period + vf.npar)
        tcols = np.broadcast_to(tail, (ntst, ncol, dim, tail.size))
        indices = np.concatenate([xcols, tcols], axis=3).ravel().astype(np.int32)
        indptr = (np.arange(self.n_equations + 1) * per_row).astype(np.int32)
        object.__setattr__(self, "_indices", indices)
        object.__setattr__(self, "_indptr", indptr)
        # arrays of the mesh that every residual and Jacobian reads: computed once (the mesh
        # is immutable), where ``Mesh``'s properties would recompute them at every call
        basis = self.mesh.basis
        values = basis.values[None, :, None, :, None]
        object.__setattr__(self, "_fixed", {
            "interval": np.arange(ntst)[:, None] * ncol + np.arange(ncol + 1)[None, :],
            "h": self.mesh.h,
            "node_times": self.mesh.node_times.ravel(),
            "values": values,
            "derivative": basis.derivatives[None, :, None, :, None] * np.eye(dim)[None, None, :, None, :],
        })
        object.__setattr__(self, "_last", {})

    @property
    def dim(self) -> int:
        """State dimension."""
        return self.field.dim

    @property
    def n_states(self) -> int:
        """Number of state unknowns ``N dim``."""
        return self.mesh.npoints * self.field.dim

    @property
    def n_period(self) -> int:
        """1 if ``T`` is an unknown (autonomous field), else 0."""
        return 1 if self.field.autonomous else 0

    @property
    def n_unknowns(self) -> int:
        """Length of the vector ``v`` read by the segment."""
        return self.n_states + self.n_period + self.field.npar

    @property
    def n_equations(self) -> int:
        """Number of collocation equations ``ntst ncol dim``."""
        return self.mesh.ntst * self.mesh.ncol * self.field.dim

    @property
    def omega_index(self) -> int | None:
        """Position of the forcing frequency in ``p`` (forced fields), else None."""
        if self.field.autonomous:
            return None
        return self.field.parameter_index(self.field.period_parameter)

    def split(self, v: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
        """``v -> (x (N, dim), T, p)`` with ``T`` computed from ``Omega`` for forced fields."""
        v = np.asarray(v, float)
        if v.shape != (self.n_unknowns,):
            raise ProblemSpecError(
                f"CollocationSegment: `v` has shape {v.shape}, expected ({self.n_unknowns},)"
            )
        x = v[: self.n_states].reshape(self.mesh.npoints, self.dim)
        p = v[self.n_states + self.n_period :]
        return x, self.period(v), p

    def period(self, v: np.ndarray) -> float:
        """The segment's duration ``T``."""
        if self.field.autonomous:
            return float(v[self.n_states])
        omega = float(v[self.n_states + self.omega_index])
        return self.periods * 2.0 * np.pi / omega

    def node_states(self, x: np.ndarray) -> np.ndarray:
        """States at the collocation nodes, ``(ntst, ncol, dim)``."""
        return np.einsum("kj,ijd->ikd", self.mesh.basis.values, x[self._fixed["interval"]])

    def _flat_nodes(self, x, T, gathered=None):
        """``(node states, the same as (dim, m), node times)``; ``gathered``: ``x`` per interval
        (``x[interval]``, ``(ntst, ncol + 1, dim)``) where already gathered."""
        gathered = x[self._fixed["interval"]] if gathered is None else gathered
        xc = np.einsum("kj,ijd->ikd", self.mesh.basis.values, gathered)
        xm = xc.reshape(-1, self.dim).T  # (dim, m): the field's vectorised convention
        tm = T * self._fixed["node_times"]
        return xc, xm, tm

    def _at(self, v: np.ndarray, with_field: bool):
        """``(x, T, p, nodes, f, gathered)`` at ``v``: the split, :meth:`_flat_nodes`, the field at
        the nodes ``(dim, m)`` (``None`` unless ``with_field``) and ``x`` per interval.

        The last ``v``'s are kept (a copy of ``v`` is the key, replaced in one assignment): a
        Newton iteration evaluates the residual and then the Jacobian at the same point, and
        the node states and the field values of the residual are those of the Jacobian's
        period column.  The values do not depend on whether they were kept (``f`` is kept as a
        copy, in case the field returns a buffer that it reuses).
        """
        last = self._last.get("v")
        if last is not None and np.array_equal(last[0], v):
            key, x, T, p, nodes, f, gathered = last
            if f is None and with_field:
                f = np.array(self.field.rhs(nodes[1], p, nodes[2]), dtype=float)
                self._last["v"] = (key, x, T, p, nodes, f, gathered)
            return x, T, p, nodes, f, gathered
        key = np.array(v, dtype=float)
        x, T, p = self.split(key)
        gathered = x[self._fixed["interval"]]
        nodes = self._flat_nodes(x, T, gathered)
        f = np.array(self.field.rhs(nodes[1], p, nodes[2]), dtype=float) if with_field else None
        self._last["v"] = (key, x, T, p, nodes, f, gathered)
        return x, T, p, nodes, f, gathered

    def residual(self, v: np.ndarray) -> np.ndarray:
        """The collocation residuals ``r_{ik}``, flattened to ``(ntst ncol dim,)``."""
        x, T, p, _, f, gathered = self._at(v, True)
        f = f.T.reshape(self.mesh.ntst, self.mesh.ncol, self.dim)
        dx = np.einsum("kj,ijd->ikd", self.mesh.basis.derivatives, gathered)
        return (dx - self._fixed["h"][:, None, None] * T * f).ravel()

    def state_blocks(self, v: np.ndarray) -> np.ndarray:
        """``d r / d x`` per interval: ``(ntst, ncol dim, (ncol + 1) dim)``.

        Row ``(k, d)``, column ``(j, e)`` holds
        ``l_j'(c_k) delta_{de} - h_i T l_j(c_k) df_d/dx_e(t_{ik}, x(c_k))``.
        """
        x, T, p = self.split(v)
        return self._state_values(self._flat_nodes(x, T), T, p).reshape(
            self.mesh.ntst, self.mesh.ncol * self.dim, (self.mesh.ncol + 1) * self.dim
        )

    def _state_values(self, nodes, T, p):
        """``d r / d x`` at the nodes ``nodes = _flat_nodes(x, T)``: ``(ntst, ncol, dim, (ncol + 1) dim)``."""
        ntst, ncol, dim = self.mesh.ntst, self.mesh.ncol, self.dim
        _, xm, tm = nodes
        a = np.moveaxis(self.field.jacobian_x(xm, p, tm), 2, 0).reshape(ntst, ncol, dim, dim)
        fixed = self._fixed
        # -h_i T l_j(c_k) per interval (small), times the field's Jacobian, plus the derivative
        # matrix: one pass over the block and one in-place addition
        vx = (-(fixed["h"] * T)[:, None, None, None, None] * fixed["values"]) * a[:, :, :, None, :]
        vx += fixed["derivative"]
        return vx.reshape(ntst, ncol, dim, (ncol + 1) * dim)

    def _tail_values(self, nodes, T, p, parameters=None, f=None):
        """Columns ``d r / d T`` (autonomous) and ``d r / d p`` at the nodes ``nodes``:
        ``(ntst, ncol, dim, n_period + npar)``.

        ``parameters`` (indices into ``p``, default all) are the columns ``d r / d p_j``
        evaluated; the others are left zero (see :meth:`jacobian_blocks`).  ``f``: the field
        at the nodes where known.
        """
        ntst, ncol, dim, npar = self.mesh.ntst, self.mesh.ncol, self.dim, self.field.npar
        _, xm, tm = nodes
        h = self._fixed["h"][:, None, None, None]
        n_t = self.n_period
        # one array, its columns written in place (the left-out parameters' stay zero)
        out = np.zeros((ntst, ncol, dim, n_t + npar))
        if self.field.autonomous:
            f = self.field.rhs(xm, p, tm) if f is None else f
            out[..., 0] = -h[..., 0] * f.T.reshape(ntst, ncol, dim)
        if npar:
            chosen = np.arange(npar) if parameters is None else np.asarray(parameters, dtype=np.int64)
            if chosen.size:
                fp = self.field.jacobian_p(xm, p, tm, None if parameters is None else chosen)
                out[..., n_t + chosen] = -h * T * np.moveaxis(fp, 2, 0).reshape(ntst, ncol, dim, chosen.size)
            if not self.field.autonomous and self.omega_index in chosen:
                j = self.omega_index
                out[..., n_t + j] += (-h[..., 0] * (-T / p[j]) * self._time_rescaling(xm, p, tm, T))
        return out

    def _time_rescaling(self, xm, p, tm, T):
        """``d (T f(T tau, x, p)) / d T = f + t df/dt`` at the nodes, ``(ntst, ncol, dim)``.

        ``df/dt`` comes from a central difference in ``t``: a VectorField carries no time
        derivative.
        """
        dt = 1e-6 * max(1.0, T)
        ft = (self.field.rhs(xm, p, tm + dt) - self.field.rhs(xm, p, tm - dt)) / (2 * dt)
        g = self.field.rhs(xm, p, tm) + tm[None, :] * ft
        return g.T.reshape(self.mesh.ntst, self.mesh.ncol, self.dim)

    def jacobian_blocks(self, v: np.ndarray, parameters=None) -> tuple[np.ndarray, np.ndarray]:
        """Dense Jacobian blocks per interval: states ``(ntst, ncol dim, (ncol + 1) dim)`` and
        ``(T, p)`` columns ``(ntst, ncol dim, n_period + npar)``.

        ``parameters`` (indices into ``p``, default all): only these columns ``d r / d p_j``
        are evaluated, the others are zero.  A solver may ask for the free parameters only
        where every other ``p_j`` is pinned by a row ``e_j^T`` (an inactive parameter's
        monitor): row operations with that row clear column ``j`` elsewhere, so solutions
        and the determinant are those of the full Jacobian.
        """
        x, T, p, nodes, f, _ = self._at(v, self.field.autonomous)
        ntst, nd = self.mesh.ntst, self.mesh.ncol * self.dim
        state = self._state_values(nodes, T, p).reshape(ntst, nd, -1)
        return state, self._tail_values(nodes, T, p, parameters, f).reshape(ntst, nd, -1)

    def parameter_columns(self, v: np.ndarray, parameters) -> np.ndarray:
        """The columns ``d r / d p_j``, ``j`` in ``parameters``: ``(ntst, ncol dim, len(parameters))``."""
        x, T, p = self.split(v)
        chosen = np.asarray(parameters, dtype=np.int64)
        tail = self._tail_values(self._flat_nodes(x, T), T, p, chosen)
        return tail[..., self.n_period + chosen].reshape(self.mesh.ntst, self.mesh.ncol * self.dim, chosen.size)

    def jacobian_values(self, v: np.ndarray) -> np.ndarray:
        """The entries of :meth:`jacobian` in the order of its fixed pattern's data: per row,
        the ``(ncol + 1) dim`` state columns of its interval, then the ``(T, p)`` columns."""
        x, T, p = self.split(v)
        nodes = self._flat_nodes(x, T)
        return np.concatenate([self._state_values(nodes, T, p), self._tail_values(nodes, T, p)], axis=3).ravel()

    def jacobian(self, v: np.ndarray) -> sp.csr_matrix:
        """Sparse ``d r / d v`` of shape ``(n_equations, n_unknowns)`` on the fixed pattern."""
        return sp.csr_matrix(
            (self.jacobian_values(v), self._indices, self._indptr), shape=(self.n_equations, self.n_unknowns)
        )
