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


# equations eliminated together by one level of the reduction: a level removes the
# GROUP - 1 points inside every group of GROUP consecutive equations, so about log_GROUP K
# levels remain (each a fixed number of stacked calls); the QR of a group costs
# O((GROUP d)^3), which for GROUP = 4 is still below the call overhead at d <= 4
GROUP = 4


def _groups(k: int):
    """``(g, groups, used)`` of a level of ``k`` equations: groups of ``g`` equations (all
    ``k`` in one where ``k < GROUP``), ``used = g groups``; the last ``k - used`` wait."""
    g = GROUP if k >= GROUP else k
    return g, k // g, (k // g) * g


def _group_columns(a: np.ndarray, b: np.ndarray, g: int, groups: int) -> np.ndarray:
    """The point columns of every group's ``g d`` rows, interior points first, then the
    group's first and last point: ``(groups, g d, (g + 1) d)``."""
    d = a.shape[1]
    points = np.zeros((groups, g, d, g + 1, d))
    e = np.arange(g)
    points[:, e, :, e, :] = np.swapaxes(a[: g * groups].reshape(groups, g, d, d), 0, 1)
    points[:, e, :, e + 1, :] = np.swapaxes(b[: g * groups].reshape(groups, g, d, d), 0, 1)
    points = points.reshape(groups, g * d, (g + 1) * d)
    return np.concatenate([points[:, :, d : g * d], points[:, :, :d], points[:, :, g * d :]], axis=2)


@frozen(eq=False)
class ChainReduction:
    r"""Stable block cyclic reduction of a chain ``A_k y_k + B_k y_{k+1} + T_k t = z_k`` with borders.

    The chain has ``K`` equations of ``d`` rows between ``K + 1`` points ``y_k`` (each of
    size ``d``), couples to ``n_F`` free unknowns ``t``, and ``m`` border rows
    ``sum_k W_k y_k + V t = r`` read every point.  One level takes the equations in groups of
    ``g`` (:data:`GROUP`; the last ``K mod g`` wait for the next level) and removes the
    ``g - 1`` points inside each with a complete QR factorisation of their columns,
    ``C_I = Q [R_1; 0]`` (``g d x (g - 1) d``): the first ``(g - 1) d`` rows of ``Q^T`` (pivot
    rows) give the interior points in terms of the group's end points and ``t``, the last
    ``d`` a new equation between the end points; the border rows lose their interior
    coefficients by the pivot rows.  After about ``log_g K`` levels one equation between
    ``y_0`` and ``y_K`` remains.  Every operation is orthogonal or a back substitution with
    ``R_1``, which keeps the reduction stable for chains with exponentially growing and
    decaying solutions, unlike forward substitution (shooting).  A level is a fixed number
    of stacked ``numpy`` calls: all coefficients of a group are transformed by one product
    with ``Q^T``, its right-hand sides by one matrix-vector product, and its back
    substitution is one more (``R_1^{-1}`` is applied to the pivot rows' coefficients once,
    in :meth:`reduce`).

    Attributes
    ----------
    levels : tuple
        Per level: ``(qt, r1_inv, g_mat, w_int, g, used)`` of its groups: ``Q^T``
        ``(G, g d, g d)``, ``R_1^{-1}`` ``(G, (g - 1) d, (g - 1) d)``, ``g_mat = R_1^{-1}
        [L, R, T]`` ``(G, (g - 1) d, 2d + n_F)`` (the pivot rows' coefficients on the group's
        first and last point and on ``t``), the border coefficients on the removed points
        ``(m, G (g - 1) d)``, the group size and the number of equations in groups.
    a, b, t : arrays
        The last equation ``a y_0 + b y_K + t t = z`` (``(d, d)``, ``(d, d)``, ``(d, n_F)``).
    w0, wk, v : arrays
        The border rows' coefficients on ``y_0``, ``y_K`` and ``t`` after the reduction.
    """

    levels: tuple
    a: np.ndarray
    b: np.ndarray
    t: np.ndarray
    w0: np.ndarray
    wk: np.ndarray
    v: np.ndarray

    @classmethod
    def reduce(cls, a, b, t=None, w=None, v=None) -> "ChainReduction":
        """Reduce the chain ``a, b: (K, d, d)``, ``t: (K, d, n_F)``, borders ``w: (m, K + 1, d)``, ``v: (m, n_F)``.

        Raises ``numpy.linalg.LinAlgError`` when a pivot block ``R_1`` is singular.
        """
        k, d = a.shape[0], a.shape[1]
        t = np.zeros((k, d, 0)) if t is None else t
        # border coefficients kept point-major, (K + 1, m, d), so every update is a matmul
        w = np.zeros((k + 1, 0, d)) if w is None else np.ascontiguousarray(np.swapaxes(w, 0, 1))
        v = np.zeros((w.shape[1], t.shape[2])) if v is None else v
        m, n_f = w.shape[1], t.shape[2]
        levels = []
        while a.shape[0] > 1:
            g, groups, used = _groups(a.shape[0])
            n_i = (g - 1) * d
            block = np.concatenate([_group_columns(a, b, g, groups), t[:used].reshape(groups, g * d, n_f)], axis=2)
            q, r = np.linalg.qr(block[:, :, :n_i], mode="complete")
            qt = np.swapaxes(q, 1, 2)
            rest = qt @ block[:, :, n_i:]  # (groups, g d, 2d + n_F): [first, last, t]
            r1_inv = np.linalg.inv(r[:, :n_i, :])
            g_mat = r1_inv @ rest[:, :n_i]
            # the border coefficients on every group's interior points, (groups, m, (g - 1) d)
            w_int = np.swapaxes(w[:used].reshape(groups, g, m, d)[:, 1:], 1, 2).reshape(groups, m, n_i)
            kept = w[0 : used + 1 : g].copy()
            kept[:groups] -= w_int @ g_mat[:, :, :d]
            kept[1:] -= w_int @ g_mat[:, :, d : 2 * d]
            v = v - np.sum(w_int @ g_mat[:, :, 2 * d :], axis=0)
            levels.append((qt, r1_inv, g_mat, np.swapaxes(w_int, 0, 1).reshape(m, groups * n_i), g, used))
            # the groups' new equations, then those that wait, on the kept points
            a = np.concatenate([rest[:, n_i:, :d], a[used:]])
            b = np.concatenate([rest[:, n_i:, d : 2 * d], b[used:]])
            t = np.concatenate([rest[:, n_i:, 2 * d :], t[used:]])
            w = np.concatenate([kept, w[used + 1 :]])
        return cls(levels=tuple(levels), a=a[0], b=b[0], t=t[0], w0=w[0], wk=w[-1], v=v)

    def forward(self, z: np.ndarray, r: np.ndarray):
        """Right-hand sides ``z: (K, d)`` and ``r: (m,)`` through the reduction.

        Returns ``(z_last, r_reduced, pivots)``: the last equation's and the border rows'
        right-hand sides and ``R_1^{-1}`` times the pivot rows' right-hand sides of every level.
        """
        d = z.shape[1]
        pivots = []
        for qt, r1_inv, _, w_int, g, used in self.levels:
            groups, n_i = qt.shape[0], (g - 1) * d
            zz = (qt @ z[:used].reshape(groups, g * d, 1))[:, :, 0]
            pivot = (r1_inv @ zz[:, :n_i, None])[:, :, 0]
            r = r - w_int @ pivot.ravel()
            pivots.append(pivot)
            z = np.concatenate([zz[:, n_i:], z[used:]])
        return z[0], r, pivots

    def back(self, y0: np.ndarray, yk: np.ndarray, t: np.ndarray, pivots) -> np.ndarray:
        """All points ``(K + 1, d)`` from the end points, the free unknowns and the pivots."""
        y = np.stack([y0, yk])
        d = y.shape[1]
        for (qt, _, g_mat, _, g, used), zp in zip(self.levels[::-1], pivots[::-1]):
            groups = qt.shape[0]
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
        g, groups, used = _groups(a.shape[0])
        n_i = (g - 1) * d
        block = _group_columns(a, b, g, groups)
        q = np.linalg.qr(block[:, :, :n_i], mode="complete")[0]
        # the rows of Q^T that leave the interior points out
        new = np.swapaxes(q[:, :, n_i:], 1, 2) @ block[:, :, n_i:]
        # every row to unit length (an equation may be scaled freely): over many levels the
        # products of wide spectra would overflow
        size = np.linalg.norm(new, axis=2, keepdims=True)
        new /= np.where(size > 0, size, 1.0)
        a, b = np.concatenate([new[:, :, :d], a[used:]]), np.concatenate([new[:, :, d:], b[used:]])
    return a[0], b[0]
