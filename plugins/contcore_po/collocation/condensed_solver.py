r"""The bordered linear solver of problems with a collocation segment, by condensation.

Implements :class:`contcore.linear_solver.BorderedSolverFactory` for any problem holding one
:class:`~contcore_po.collocation.segment.CollocationSegment` zero function.  The bordered Jacobian has
the collocation rows ``C`` (``ncol dim`` per interval) and every other row ``B``
(periodicity, phase and integral conditions, monitors, the arclength row, rows of functions
added by :meth:`~contcore.problem.ProblemBuilder.extend`).  Interval by interval
(:mod:`contcore_po.collocation.condensation`) the collocation rows give the interior unknowns and the
next mesh point from the first mesh point and the parameters,

.. math:: [y_I; y_{i+1}] = C_S^{-1} (r_C - C_0 y_i - C_P t),

so the interior unknowns leave the border rows (``B_I`` times the expression above) and
what remains is a chain ``-\Phi_i y_i + y_{i+1} + \Psi_i t = z_i`` over the ``ntst + 1``
mesh points with ``m`` dense border rows.  The chain is reduced by stable block cyclic
reduction (:class:`~contcore_po.collocation.condensation.ChainReduction`, one or two levels
on the usual meshes) until the remaining equations between the kept mesh points and the
border rows are at most :data:`DENSE_ROWS` rows: a square dense system in the kept points and
the ``n_F`` free unknowns (``T``, ``p``, the active parameters, any others), factorised by
Householder QR (backward stable, whatever the growth along the chain).  No sparse matrix is
formed: the index maps are computed once per problem and ``U`` size, and each factorisation
is a fixed sequence of stacked dense operations.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack

from contcore.errors import ProblemSpecError
from contcore.newton import permutation_sign
from contcore_po.collocation.condensation import ChainReduction, interval_inverses
from contcore_po.collocation.segment import CollocationSegment

# the chain is reduced until its remaining system (equations between the kept mesh points and
# the border rows) has at most this many rows, then factorised by one dense QR: a level of
# stacked calls costs more than the flops of that QR
DENSE_ROWS = 64


class CondensedSolverFactory:
    """Factorises bordered Jacobians of problems built around ``segment``.

    Parameters
    ----------
    segment : CollocationSegment
        The segment of the collocation zero function.
    function : str
        Name of that zero function in the problem.
    positions : (n,) int array
        Indices of the segment's unknowns ``v = (x, [T], p)`` in ``u``.
    parameters : tuple of str
        The continuation parameters that are the segment's ``p``, in order, each the value of
        its unknown (:meth:`~contcore.problem.ProblemBuilder.add_parameters`).  An inactive
        one is pinned by its monitor row, so its columns ``d r / d p_j`` are not evaluated
        (:meth:`CollocationSegment.jacobian_blocks`): only the free parameters' are.

    The index maps depend only on the mesh and on the sizes of ``U`` and of the bordered
    matrix; they are kept in a per-factory memo keyed by those sizes.  Its solvers give the
    sign of the determinant (:meth:`CondensedSolver.determinant_sign`), which the kernel's
    branch-point test uses (:mod:`contcore.linear_solver`, point 8).
    """

    determinant_signs = True

    def __init__(self, segment: CollocationSegment, function: str, positions, parameters):
        self.segment = segment
        self.function = function
        self.positions = np.asarray(positions, dtype=np.int64)
        self.parameters = tuple(parameters)
        if len(self.parameters) != segment.field.npar:
            raise ProblemSpecError(
                f"CondensedSolverFactory: {len(self.parameters)} parameter names for the "
                f"{segment.field.npar} parameters of the segment's field; pass one per parameter")
        mesh, dim = segment.mesh, segment.dim
        ntst, ncol = mesh.ntst, mesh.ncol
        states = self.positions[: segment.n_states].reshape(mesh.npoints, dim)
        interior = np.arange(mesh.npoints) % ncol != 0
        self.interior = states[interior].reshape(ntst, (ncol - 1) * dim)
        self.mesh_points = states[::ncol]  # (ntst + 1, dim)
        self.tail = self.positions[segment.n_states :]
        # the columns each interval's interior unknowns depend on: its first mesh point, T, p
        self.local = np.concatenate(
            [self.mesh_points[:-1], np.broadcast_to(self.tail, (ntst, self.tail.size))], axis=1)
        self._layouts: dict = {}
        self._system = None
        self._border_rows = None

    def _layout(self, size: int, n_rows: int, coll_rows: np.ndarray) -> dict:
        key = (size, n_rows)
        if key in self._layouts:
            return self._layouts[key]
        ntst, dim = self.segment.mesh.ntst, self.segment.dim
        is_interior = np.zeros(size, dtype=bool)
        is_interior[self.interior.ravel()] = True
        exterior = np.flatnonzero(~is_interior)
        e_index = np.full(size, -1, dtype=np.int64)
        e_index[exterior] = np.arange(exterior.size)
        is_mesh = np.zeros(size, dtype=bool)
        is_mesh[self.mesh_points.ravel()] = True
        free = np.flatnonzero(~is_interior & ~is_mesh)  # T, p, active parameters, others
        f_index = np.full(size, -1, dtype=np.int64)
        f_index[free] = np.arange(free.size)
        is_border = np.ones(n_rows, dtype=bool)
        is_border[coll_rows] = False
        border_rows = np.flatnonzero(is_border)
        b_index = np.full(n_rows, -1, dtype=np.int64)
        b_index[border_rows] = np.arange(border_rows.size)
        m = border_rows.size
        if dim + m != 2 * dim + free.size:
            raise ProblemSpecError(
                f"condensed collocation system is not square ({dim + m} rows for "
                f"{2 * dim + free.size} end-point and free unknowns): the problem is not a "
                "bordered continuation system")
        local = e_index[self.local]
        # column order of the sign formula (:meth:`CondensedSolver.determinant_sign`): every
        # interval's (interior points, next mesh point), then y_0, then the free unknowns
        ncol = self.segment.mesh.ncol
        points = self.positions[: self.segment.n_states].reshape(-1, dim)
        pivot_columns = points[(ncol * np.arange(ntst)[:, None] + np.arange(1, ncol + 1)).ravel()].ravel()
        order = np.concatenate([pivot_columns, self.mesh_points[0], free])
        # det S = (-1)^(K d) det M (CondensedSolver); the levels' (-1)^((K - K') d) depends on
        # the factorisation's grouping and is applied by CondensedSolver.determinant_sign
        structure = permutation_sign(order) * (-1) ** ((int(coll_rows[0]) * coll_rows.size) % 2) \
            * (-1) ** ((ntst * dim) % 2)
        layout = {
            "structure_sign": structure,
            "exterior": exterior,
            "mesh": e_index[self.mesh_points],
            "free": e_index[free],
            "tail": f_index[self.tail],
            "local": local,
            "border_rows": border_rows,
            "b_index": b_index,
            "scatter": (np.arange(m)[:, None, None] * exterior.size + local[None]).ravel(),
        }
        self._layouts[key] = layout
        return layout

    def _checked(self, system) -> tuple:
        """``(coll, coll_rows, n_rows, free, pinned, pinned_rows)`` of ``system``: its problem's
        collocation function and rows, the bordered size, the segment's free and pinned
        parameters and the monitor rows of the pinned.  Kept for the last system asked (a run
        factorises many times with one): the checks cost about 60 us, 5 % of a factorisation.
        """
        if self._system is not None and self._system[0] is system:
            return self._system[1]
        problem = system.problem
        offset, coll = 0, None
        for f in problem.zeros:
            if f.name == self.function:
                coll = f
                break
            offset += f.dim
        if coll is None or not np.array_equal(coll.idx, self.positions):
            raise ProblemSpecError(
                f"problem {problem.name!r} has no zero function {self.function!r} on the unknowns "
                "of its collocation segment; its condensed linear solver does not apply")
        missing = sorted(set(self.parameters).difference(system.names))
        if missing:
            raise ProblemSpecError(
                f"problem {problem.name!r} has no monitors of the segment's parameters {missing}; "
                "its condensed linear solver pins inactive parameters by those monitors (add them "
                "with ProblemBuilder.add_parameters)")
        free = [j for j, name in enumerate(self.parameters) if name in system.active]
        pinned = [j for j, name in enumerate(self.parameters) if name not in system.active]
        pinned_rows = problem.n_equations + np.array([system.names.index(self.parameters[j]) for j in pinned],
                                                     dtype=np.int64)
        checked = (coll, offset + np.arange(self.segment.n_equations), problem.n_equations + len(system.names) + 1,
                   free, pinned, pinned_rows)
        self._system = (system, checked)
        return checked

    def _borders(self, system, U, row, residual, coll, lay) -> tuple:
        """The border rows' coefficients on every interval's interior unknowns ``(m, ntst, .)``
        and on the exterior unknowns ``(m, n_e)``.

        Where every border function is linear (:meth:`~contcore.problem.ProblemBuilder.add_zero`;
        periodicity, the phase condition and the parameters' identities are) they depend on
        the system and the arclength row only, and are kept for the last pair: a step's
        Newton iterations share them (read-only).
        """
        kept = self._border_rows
        if kept is not None and kept[0] is system and np.array_equal(kept[1], row):
            return kept[2]
        rows, cols, vals = system.bordered_triplets(U, row, residual, skip=(coll,))
        m, ntst = lay["border_rows"].size, self.segment.mesh.ntst
        dense = np.bincount(lay["b_index"][rows] * U.size + cols, weights=vals,
                            minlength=m * U.size).reshape(m, U.size)
        borders = (dense[:, self.interior.ravel()].reshape(m, ntst, -1), dense[:, lay["exterior"]])
        linear = all(f.linear for f in system.problem.zeros + system.problem.monitors if f is not coll)
        if linear:
            for part in borders:
                part.setflags(write=False)
            self._border_rows = (system, np.array(row), borders)
        return borders

    def __call__(self, system, U, row, residual=None):
        problem = system.problem
        coll, coll_rows, n_rows, free, pinned, pinned_rows = self._checked(system)
        seg = self.segment
        dim, ntst = seg.dim, seg.mesh.ntst
        lay = self._layout(U.size, n_rows, coll_rows)
        v = U[: problem.dim][self.positions]
        state, tail = seg.jacobian_blocks(v, free)
        m = lay["border_rows"].size
        b_i, on_exterior = self._borders(system, U, row, residual, coll, lay)
        try:
            inverse = interval_inverses(state, dim)
            first = inverse @ np.concatenate([state[:, :, :dim], tail], axis=2)
            n_e = lay["exterior"].size
            b_e = on_exterior - np.bincount(
                lay["scatter"], weights=np.swapaxes(np.swapaxes(b_i, 0, 1) @ first[:, :-dim], 0, 1).ravel(),
                minlength=m * n_e).reshape(m, n_e)
            t = np.zeros((ntst, dim, lay["free"].size))
            t[:, :, lay["tail"]] = first[:, -dim:, dim:]
            chain = ChainReduction.reduce(first[:, -dim:, :dim], np.broadcast_to(np.eye(dim), (ntst, dim, dim)),
                                          t, b_e[:, lay["mesh"]], b_e[:, lay["free"]], rows=DENSE_ROWS)
        except np.linalg.LinAlgError:  # a singular interval or pivot block
            return None
        qr, tau, _, info = lapack.dgeqrf(chain.system())
        if info != 0 or not np.all(np.isfinite(qr)) or not np.all(np.diagonal(qr)):
            return None
        pins = PinnedParameters(
            rows=pinned_rows,
            columns=lambda: seg.parameter_columns(v, pinned).reshape(seg.n_equations, len(pinned)))
        return CondensedSolver(qr=(qr, tau), chain=chain, inverse=inverse, first=first[:, :-dim],
                               b_i=b_i, coll_rows=coll_rows, layout=lay, interior=self.interior,
                               size=U.size, pinned=pins)


class PinnedParameters:
    r"""The inactive parameters of the segment, whose collocation columns the factorisation omits.

    An inactive ``p_j`` is pinned by its monitor row ``e_j^T`` (row ``m_j``).  With ``C`` the
    omitted collocation columns (zero in the monitor rows), the full matrix is
    ``A = (I + C E_m^T) A'`` for the factorised ``A'``, so ``det A = det A'`` and
    ``A^{-1} b = A'^{-1} (b - C b_m)``: the columns are needed only for a right-hand side
    with ``b_m != 0``, and are then evaluated once (``columns()``, ``(n_coll, n_pinned)``).
    Newton steps and tangents have ``b_m = 0`` (the pinned values are exact).
    """

    def __init__(self, rows: np.ndarray, columns):
        self.rows = rows
        self._evaluate = columns
        self._columns = None

    def correction(self, rhs: np.ndarray) -> np.ndarray | None:
        """``C b_m`` on the collocation rows, or ``None`` where ``b_m = 0``."""
        b_m = rhs[self.rows]
        if not np.any(b_m):
            return None
        if self._columns is None:
            self._columns = self._evaluate()
        return self._columns @ b_m


class CondensedSolver:
    r"""``solve(rhs)`` with a condensed factorisation (see the module docstring).

    :meth:`determinant_sign` gives the sign of ``det A`` from the same factors.  With the
    rows ordered (collocation rows, border rows) and the columns (every interval's interior
    points and next mesh point, ``y_0``, the free unknowns), ``A`` is ``[[L, E], [B, G]]``
    with ``L`` block lower bidiagonal, ``det L = prod_i det C_{S,i}``, and
    ``det A = s_R s_C det L det S`` (``s_R``, ``s_C`` the signs of the two orderings, ``S``
    the Schur complement).  ``S`` is also the Schur complement of the mesh-point chain in
    ``y_1 .. y_K`` (unit diagonal blocks), so ``det S = (-1)^{K d} det M`` for the chain
    matrix ``M`` in the natural order ``(y_0, ..., y_K, t)``.  A reduction level multiplies
    each group of ``g`` equations by ``Q^T`` and removes its ``g - 1`` interior points with
    its ``(g - 1) d`` pivot rows, whose block is ``R_1``: moving the pivot rows and interior
    columns of the ``G`` groups to the front and Laplace expansion give
    ``det = (-1)^{(g - 1) d G} prod_j det Q_j det R_{1,j}`` times the next level's, down to
    the remaining system in its natural order (:meth:`ChainReduction.system`), factorised by
    Householder QR: ``det = (-1)^{#reflectors} prod diag R``.  ``(g - 1) G`` is the number of
    points the level removes, so the orderings contribute ``(-1)^{(K - K') d}`` over all levels
    (``K'`` equations remain), whatever the grouping.  The signs of the other orderings depend
    only on the layout and are computed once.
    """

    def __init__(self, qr, chain, inverse, first, b_i, coll_rows, layout, interior, size, pinned):
        self.qr, self.chain, self.inverse, self.first, self.b_i = qr, chain, inverse, first, b_i
        self.coll_rows, self.layout, self.interior, self.size = coll_rows, layout, interior, size
        self.pinned = pinned

    def determinant_sign(self) -> int:
        """Sign (+1/-1) of ``det A`` of the factorised bordered matrix (see the class docstring)."""
        qr, tau = self.qr
        chain = self.chain
        removed = self.inverse.shape[0] - chain.chain_a.shape[0]
        sign = self.layout["structure_sign"] * (-1) ** ((removed * chain.chain_a.shape[1]) % 2)
        # each Householder reflector with tau != 0 has determinant -1
        sign *= int(np.prod(np.sign(np.diag(qr)))) * (-1) ** int(np.count_nonzero(tau) % 2)
        sign *= int(np.prod(np.linalg.slogdet(self.inverse)[0]))  # sign det C_S = sign det C_S^{-1}
        for transform, *_ in chain.levels:
            # the transform [R_1^{-1} Q_1^T; Q_2^T] has the determinant's sign of det Q det R_1
            sign *= int(np.prod(np.linalg.slogdet(transform)[0]))
        return sign

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``A^{-1} rhs``: condensation, cyclic reduction, the remaining QR, back substitution."""
        rhs = np.asarray(rhs, dtype=float)
        lay, dim = self.layout, self.chain.chain_a.shape[1]
        r_c = rhs[self.coll_rows]
        correction = self.pinned.correction(rhs)
        if correction is not None:
            r_c = r_c - correction
        r_c = r_c.reshape(self.inverse.shape[0], -1)
        h_r = (self.inverse @ r_c[:, :, None])[:, :, 0]
        r_b = rhs[lay["border_rows"]] - self.b_i.reshape(self.b_i.shape[0], -1) @ h_r[:, :-dim].ravel()
        z, r_b, pivots = self.chain.forward(h_r[:, -dim:], r_b)
        qr, tau = self.qr
        c, _, _ = lapack.dormqr("L", "T", qr, tau, np.concatenate([z.ravel(), r_b])[:, None], qr.shape[0])
        x, _ = lapack.dtrtrs(qr, c)
        n_kept = (z.shape[0] + 1) * dim
        free = x[n_kept:, 0]
        y_e = np.empty(lay["exterior"].size)
        y_e[lay["mesh"]] = self.chain.back(x[:n_kept, 0].reshape(-1, dim), free, pivots)
        y_e[lay["free"]] = free
        y = np.empty(self.size)
        y[lay["exterior"]] = y_e
        y[self.interior] = h_r[:, :-dim] - (self.first @ y_e[lay["local"]][:, :, None])[:, :, 0]
        return y
