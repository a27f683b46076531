r"""Condensation of parameters: elimination of the interior unknowns of every mesh interval.

The collocation equations of interval ``i`` (``ncol dim`` rows) read the states at its
``ncol + 1`` base points; the first and the last are mesh points shared with the
neighbours, the ``ncol - 1`` others are *interior* to the interval.  With the columns split
into the first mesh point ``y_i``, the square block ``C_S = [C_I, C_L]`` of the interior
points and the last mesh point, and the parameter columns ``C_P``, the linearised equations
``C_0 y_i + C_S [y_I; y_{i+1}] + C_P t = r`` give

.. math:: [y_I; y_{i+1}] = C_S^{-1} (r - C_0 y_i - C_P t),

whose last ``dim`` rows are the *condensed* equations
``-\Phi_i y_i + y_{i+1} + \Psi_i t = z_i`` between neighbouring mesh points
(``\Phi_i`` the interval's transfer matrix of the variational equation) and whose other rows
give the interior unknowns back (AUTO's condensation of parameters, Doedel et al. 1991).
``C_S`` is the collocation matrix of one short interval (well conditioned while
``h_i T |f_x|`` is moderate); all intervals are inverted by one stacked ``numpy.linalg``
call.

The condensed chain is then reduced by :class:`ChainReduction`, whose orthogonal
eliminations stay stable where ``\Phi_i`` stretch and contract strongly (long periods,
near-homoclinic orbits): the same reduction gives the solves of the Newton corrector
(:mod:`contcore_po.collocation.condensed_solver`) and the Floquet multipliers
(:mod:`contcore_po.floquet`) without forming the product of the ``\Phi_i``.
"""

from __future__ import annotations

import numpy as np
from attrs import frozen


def interval_inverses(state_blocks: np.ndarray, dim: int) -> np.ndarray:
    """``C_S^{-1}`` of every interval, ``(ntst, ncol dim, ncol dim)``, from the state blocks
    ``(ntst, ncol dim, (ncol + 1) dim)``.

    Raises ``numpy.linalg.LinAlgError`` if one is singular.
    """
    return np.linalg.inv(state_blocks[:, :, dim:])


# equations eliminated together by one level of a full reduction (to one equation, the Floquet
# pencil's): a level removes the GROUP - 1 points inside every group of GROUP consecutive
# equations, so about log_GROUP K levels remain (each a fixed number of stacked calls).  The
# groups stay this small there: on the 1000-period test cycle of ``test_floquet`` (transient
# growth e^401 along the orbit) the trivial multiplier of the pencil is accurate to 5e-11 with
# groups of 4 and lost (error 1) with groups of 24 then 8
GROUP = 4
# a partial reduction (the linear solver's, ``rows > 0``) takes groups of at most this many
# rows: its groups are sized to bring the remaining system within ``rows`` rows
GROUP_ROWS = 48


def _group_size(k: int, d: int, rows: int, m: int) -> int:
    """Equations per group of a level of ``k`` equations of ``d`` rows with ``m`` border rows.

    ``rows = 0`` (reduction to one equation): :data:`GROUP`, all ``k`` where fewer.  ``rows > 0``
    (reduction to a system of at most ``rows`` rows): the smallest group that brings the
    ``k / g`` new equations (plus those that wait) within ``rows`` (small groups cost fewer
    flops), at most :data:`GROUP_ROWS` rows; always ``2 <= g <= k``.
    """
    if rows == 0:
        return GROUP if k >= GROUP else k
    largest = max(2, GROUP_ROWS // d)
    for g in range(2, min(largest, k) + 1):
        if (k // g + k % g) * d + m <= rows:
            return g
    return min(largest, k)


def _group_points(a: np.ndarray, b: np.ndarray, g: int, groups: int) -> np.ndarray:
    """Every group's ``g d`` rows on its ``g + 1`` points in order: ``(groups, g d, (g + 1) d)``."""
    d = a.shape[1]
    points = np.zeros((groups, g, d, g + 1, d))
    e = np.arange(g)
    points[:, e, :, e, :] = np.swapaxes(a[: g * groups].reshape(groups, g, d, d), 0, 1)
    points[:, e, :, e + 1, :] = np.swapaxes(b[: g * groups].reshape(groups, g, d, d), 0, 1)
    return points.reshape(groups, g * d, (g + 1) * d)


@frozen(eq=False)
class ChainReduction:
    r"""Stable block cyclic reduction of a chain ``A_k y_k + B_k y_{k+1} + T_k t = z_k`` with borders.

    The chain has ``K`` equations of ``d`` rows between ``K + 1`` points ``y_k`` (each of
    size ``d``), couples to ``n_F`` free unknowns ``t``, and ``m`` border rows
    ``sum_k W_k y_k + V t = r`` read every point.  One level takes the equations in groups of
    ``g`` (:func:`_group_size`; the last ``K mod g`` wait for the next level) and removes the
    ``g - 1`` points inside each with a complete QR factorisation of their columns,
    ``C_I = Q [R_1; 0]`` (``g d x (g - 1) d``): the first ``(g - 1) d`` rows of ``Q^T``, solved
    with ``R_1`` (the rows of ``R_1^{-1} Q_1^T``), give the interior points in terms of the
    group's end points and ``t``, the last ``d`` rows (``Q_2^T``) a new equation between the end
    points; the border rows lose their interior coefficients by the pivot rows.  Levels follow
    until one equation between ``y_0`` and ``y_K`` remains (about ``log_4 K`` levels), or
    (``rows > 0``, one or two levels on collocation meshes) until the
    remaining ``K'`` equations and the borders, ``K' d + m`` rows, are at most ``rows``: that
    system is small enough for one dense factorisation (:meth:`system`).  Every operation is
    orthogonal or a back substitution with ``R_1``, which keeps the reduction stable for chains
    with exponentially growing and decaying solutions, unlike forward substitution (shooting).
    A level is a fixed number of stacked ``numpy`` calls: the groups' transforms
    ``[R_1^{-1} Q_1^T; Q_2^T]`` are formed once, and all coefficients of a group (and, in
    :meth:`forward`, its right-hand sides) pass through its transform in one product.

    Attributes
    ----------
    levels : tuple
        Per level: ``(transform, g_mat, w_int, g, used)`` of its groups: the transform
        ``[R_1^{-1} Q_1^T; Q_2^T]`` ``(G, g d, g d)`` (its determinant has the sign of
        ``det Q det R_1``), ``g_mat = R_1^{-1} Q_1^T [L, R, T]`` ``(G, (g - 1) d, 2d + n_F)`` (the
        pivot rows' coefficients on the group's first and last point and on ``t``), the border
        coefficients on the removed points ``(m, G (g - 1) d)``, the group size and the number
        of equations in groups.
    chain_a, chain_b, chain_t : arrays
        The remaining equations ``a_j y'_j + b_j y'_{j+1} + t_j t = z'_j``, ``(K', d, d)``,
        ``(K', d, d)``, ``(K', d, n_F)``, between the kept points ``y'_0 = y_0, ..., y'_{K'} = y_K``.
    borders, v : arrays
        The border rows' coefficients on the kept points, ``(K' + 1, m, d)``, and on ``t``.
    """

    levels: tuple
    chain_a: np.ndarray
    chain_b: np.ndarray
    chain_t: np.ndarray
    borders: np.ndarray
    v: np.ndarray

    @classmethod
    def reduce(cls, a, b, t=None, w=None, v=None, rows: int = 0) -> "ChainReduction":
        """Reduce the chain ``a, b: (K, d, d)``, ``t: (K, d, n_F)``, borders ``w: (m, K + 1, d)``, ``v: (m, n_F)``.

        ``rows = 0``: down to one equation; ``rows > 0``: until the remaining system has at
        most ``rows`` rows (or one equation is left).  Raises ``numpy.linalg.LinAlgError`` when
        a pivot block ``R_1`` is singular.
        """
        k, d = a.shape[0], a.shape[1]
        t = np.zeros((k, d, 0)) if t is None else t
        # border coefficients kept point-major, (K + 1, m, d), so every update is a matmul
        w = np.zeros((k + 1, 0, d)) if w is None else np.ascontiguousarray(np.swapaxes(w, 0, 1))
        v = np.zeros((w.shape[1], t.shape[2])) if v is None else v
        m, n_f = w.shape[1], t.shape[2]
        levels = []
        while a.shape[0] > 1 and (rows == 0 or a.shape[0] * d + m > rows):
            k = a.shape[0]
            g = _group_size(k, d, rows, m)
            groups, n_i = k // g, (g - 1) * d
            used = groups * g
            points = _group_points(a, b, g, groups)
            q, r = np.linalg.qr(points[:, :, d : g * d], mode="complete")
            qt = np.swapaxes(q, 1, 2)
            transform = np.concatenate([np.linalg.inv(r[:, :n_i]) @ qt[:, :n_i], qt[:, n_i:]], axis=1)
            outer = np.concatenate([points[:, :, :d], points[:, :, g * d :], t[:used].reshape(groups, g * d, n_f)],
                                   axis=2)
            coefficients = transform @ outer  # (groups, g d, 2d + n_F): [first, last, t]
            g_mat = coefficients[:, :n_i]
            # the border coefficients on every group's interior points, (groups, m, (g - 1) d)
            w_int = np.swapaxes(w[:used].reshape(groups, g, m, d)[:, 1:], 1, 2).reshape(groups, m, n_i)
            update = w_int @ g_mat
            kept = w[0 : used + 1 : g].copy()
            kept[:groups] -= update[:, :, :d]
            kept[1:] -= update[:, :, d : 2 * d]
            v = v - np.sum(update[:, :, 2 * d :], axis=0)
            levels.append((transform, g_mat, np.swapaxes(w_int, 0, 1).reshape(m, groups * n_i), g, used))
            # the groups' new equations, then those that wait, on the kept points
            new = coefficients[:, n_i:]
            a = np.concatenate([new[:, :, :d], a[used:]])
            b = np.concatenate([new[:, :, d : 2 * d], b[used:]])
            t = np.concatenate([new[:, :, 2 * d :], t[used:]])
            w = np.concatenate([kept, w[used + 1 :]])
        return cls(levels=tuple(levels), chain_a=a, chain_b=b, chain_t=t, borders=w, v=v)

    @property
    def a(self) -> np.ndarray:
        """``a`` of the last equation ``a y_0 + b y_K + t t = z`` of a full reduction."""
        return self._last()[0]

    @property
    def b(self) -> np.ndarray:
        """``b`` of the last equation of a full reduction."""
        return self._last()[1]

    @property
    def t(self) -> np.ndarray:
        """``t`` of the last equation of a full reduction."""
        return self._last()[2]

    @property
    def w0(self) -> np.ndarray:
        """The border rows' coefficients on ``y_0`` after the reduction, ``(m, d)``."""
        return self.borders[0]

    @property
    def wk(self) -> np.ndarray:
        """The border rows' coefficients on ``y_K`` after the reduction, ``(m, d)``."""
        return self.borders[-1]

    def _last(self):
        if self.chain_a.shape[0] != 1:
            raise ValueError(f"ChainReduction: {self.chain_a.shape[0]} equations remain, not one; "
                             "reduce with rows=0 for the last equation")
        return self.chain_a[0], self.chain_b[0], self.chain_t[0]

    def system(self) -> np.ndarray:
        """The remaining system, rows (its ``K'`` equations, the ``m`` border rows) and columns
        (the kept points in order, then ``t``): ``(K' d + m, (K' + 1) d + n_F)``."""
        a, b, tt = self.chain_a, self.chain_b, self.chain_t
        k, d, n_f = a.shape[0], a.shape[1], tt.shape[2]
        m = self.borders.shape[1]
        out = np.zeros((k * d + m, (k + 1) * d + n_f))
        points = out[: k * d, : (k + 1) * d].reshape(k, d, k + 1, d)
        e = np.arange(k)
        points[e, :, e, :] = a
        points[e, :, e + 1, :] = b
        out[: k * d, (k + 1) * d :] = tt.reshape(k * d, n_f)
        out[k * d :, : (k + 1) * d] = np.swapaxes(self.borders, 0, 1).reshape(m, (k + 1) * d)
        out[k * d :, (k + 1) * d :] = self.v
        return out

    def forward(self, z: np.ndarray, r: np.ndarray):
        """Right-hand sides ``z: (K, d)`` and ``r: (m,)`` through the reduction.

        Returns ``(z_rest, r_reduced, pivots)``: the remaining equations' right-hand sides
        ``(K', d)``, the border rows' and ``R_1^{-1} Q_1^T`` times the right-hand sides of every
        level's groups.
        """
        d = z.shape[1]
        pivots = []
        for transform, _, w_int, g, used in self.levels:
            groups, n_i = transform.shape[0], (g - 1) * d
            zz = (transform @ z[:used].reshape(groups, g * d, 1))[:, :, 0]
            pivot = zz[:, :n_i]
            r = r - w_int @ pivot.ravel()
            pivots.append(pivot)
            z = np.concatenate([zz[:, n_i:], z[used:]])
        return z, r, pivots

    def back(self, kept: np.ndarray, t: np.ndarray, pivots) -> np.ndarray:
        """All points ``(K + 1, d)`` from the kept points ``(K' + 1, d)``, the free unknowns and the pivots."""
        y = kept
        d = y.shape[1]
        for (transform, g_mat, _, g, used), zp in zip(self.levels[::-1], pivots[::-1]):
            groups = transform.shape[0]
            known = np.empty((groups, 2 * d + t.size))
            known[:, :d], known[:, d : 2 * d], known[:, 2 * d :] = y[:groups], y[1 : groups + 1], t
            full = np.empty((used + 1 + y.shape[0] - groups - 1, d))
            full[0 : used + 1 : g] = y[: groups + 1]
            full[used + 1 :] = y[groups + 1 :]
            full[:used].reshape(groups, g, d)[:, 1:] = (zp - (g_mat @ known[:, :, None])[:, :, 0]).reshape(groups, g - 1, d)
            y = full
        return y


def end_pencil(a: np.ndarray, b: np.ndarray):
    """The last equation ``a y_0 + b y_K = 0`` of the chain ``a_k y_k + b_k y_{k+1} = 0``.

    The same orthogonal eliminations as :meth:`ChainReduction.reduce` (``a, b: (K, d, d)``),
    keeping only the new equations of every level, each row scaled to unit length: without
    borders, free unknowns and back substitution, each level is one QR and one product
    (Floquet multipliers need nothing else, :mod:`contcore_po.floquet`).
    """
    d = a.shape[1]
    while a.shape[0] > 1:
        k = a.shape[0]
        g = _group_size(k, d, 0, 0)
        groups, n_i = k // g, (g - 1) * d
        used = groups * g
        points = _group_points(a, b, g, groups)
        q = np.linalg.qr(points[:, :, d : g * d], mode="complete")[0]
        # the rows of Q^T that leave the interior points out
        new = np.swapaxes(q[:, :, n_i:], 1, 2) @ np.concatenate([points[:, :, :d], points[:, :, g * d :]], axis=2)
        # every row to unit length (an equation may be scaled freely): over many levels the
        # products of wide spectra would overflow
        size = np.linalg.norm(new, axis=2, keepdims=True)
        new /= np.where(size > 0, size, 1.0)
        a, b = np.concatenate([new[:, :, :d], a[used:]]), np.concatenate([new[:, :, d:], b[used:]])
    return a[0], b[0]
