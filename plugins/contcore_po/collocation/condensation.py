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


@frozen(eq=False)
class ChainReduction:
    r"""Stable block cyclic reduction of a chain ``A_k y_k + B_k y_{k+1} + T_k t = z_k`` with borders.

    The chain has ``K`` equations of ``d`` rows between ``K + 1`` points ``y_k`` (each of
    size ``d``), couples to ``n_F`` free unknowns ``t``, and ``m`` border rows
    ``sum_k W_k y_k + V t = r`` read every point.  One level takes the equations in pairs
    ``(2j, 2j + 1)`` and removes their shared point ``y_{2j+1}`` with a complete QR
    factorisation of its column ``[B_{2j}; A_{2j+1}] = Q [R_1; 0]``: the first ``d`` rows of
    ``Q^T`` (pivot rows) give ``y_{2j+1}`` in terms of its neighbours, the last ``d`` a new
    equation between ``y_{2j}`` and ``y_{2j+2}``; the border rows lose their ``y_{2j+1}``
    coefficients by the pivot rows.  After ``ceil(log2 K)`` levels one equation between
    ``y_0`` and ``y_K`` remains.  Every operation is orthogonal or a back substitution with
    ``R_1``, which keeps the reduction stable for chains with exponentially growing and
    decaying solutions, unlike forward substitution (shooting); each level is a few stacked
    ``numpy.linalg`` calls.

    The pair ``(2j, 2j + 1)`` of a level reads the points ``(y_{2j}, y_{2j+1}, y_{2j+2})``
    and ``t``; all its coefficients are transformed by one stacked product with ``Q^T``, its
    right-hand sides by one stacked matrix-vector product, and the back substitution of the
    level is one more (``R_1^{-1}`` is applied to the pivot rows' coefficients once, in
    :meth:`reduce`).

    Attributes
    ----------
    levels : tuple
        Per level: ``(qt, r1_inv, g, w_mid, odd)`` of its pairs: ``Q^T`` ``(P, 2d, 2d)``,
        ``R_1^{-1}`` ``(P, d, d)``, ``g = R_1^{-1} [L, R, T]`` ``(P, d, 2d + n_F)`` (the pivot
        rows' coefficients on ``y_{2j}``, ``y_{2j+2}`` and ``t``), the border coefficients on the
        removed points ``(m, P d)``, and whether the last equation waits.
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
        n_f = t.shape[2]
        levels = []
        while a.shape[0] > 1:
            k = a.shape[0]
            pairs, odd = k // 2, bool(k % 2)
            end = 2 * pairs
            # the pair's rows on (y_{2j}, y_{2j+2}, t), shared point y_{2j+1} first
            pair = np.zeros((pairs, 2 * d, 3 * d + n_f))
            pair[:, :d, :d], pair[:, d:, :d] = b[0:end:2], a[1:end:2]
            pair[:, :d, d : 2 * d], pair[:, d:, 2 * d : 3 * d] = a[0:end:2], b[1:end:2]
            pair[:, :, 3 * d :] = t[:end].reshape(pairs, 2 * d, n_f)
            q, r = np.linalg.qr(pair[:, :, :d], mode="complete")
            qt = np.swapaxes(q, 1, 2)
            rest = qt @ pair[:, :, d:]  # (pairs, 2d, 2d + n_F): [left, right, tail]
            r1_inv = np.linalg.inv(r[:, :d, :])
            g = r1_inv @ rest[:, :d]
            w_mid = w[1:end:2]  # (pairs, m, d)
            kept = w[0 : end + 1 : 2].copy()
            kept[:pairs] -= w_mid @ g[:, :, :d]
            kept[1:] -= w_mid @ g[:, :, d : 2 * d]
            v = v - np.sum(w_mid @ g[:, :, 2 * d :], axis=0)
            levels.append((qt, r1_inv, g, np.swapaxes(w_mid, 0, 1).reshape(w.shape[1], pairs * d), odd))
            new_a, new_b, new_t = rest[:, d:, :d], rest[:, d:, d : 2 * d], rest[:, d:, 2 * d :]
            if odd:  # the last equation and point wait for the next level
                new_a = np.concatenate([new_a, a[-1:]])
                new_b = np.concatenate([new_b, b[-1:]])
                new_t = np.concatenate([new_t, t[-1:]])
                kept = np.concatenate([kept, w[-1:]])
            a, b, t, w = new_a, new_b, new_t, kept
        return cls(levels=tuple(levels), a=a[0], b=b[0], t=t[0], w0=w[0], wk=w[-1], v=v)

    def forward(self, z: np.ndarray, r: np.ndarray):
        """Right-hand sides ``z: (K, d)`` and ``r: (m,)`` through the reduction.

        Returns ``(z_last, r_reduced, pivots)``: the last equation's and the border rows'
        right-hand sides and ``R_1^{-1}`` times the pivot rows' right-hand sides of every level.
        """
        d = z.shape[1]
        pivots = []
        for qt, r1_inv, _, w_mid, odd in self.levels:
            pairs = qt.shape[0]
            zz = (qt @ z[: 2 * pairs].reshape(pairs, 2 * d, 1))[:, :, 0]
            pivot = (r1_inv @ zz[:, :d, None])[:, :, 0]
            r = r - w_mid @ pivot.ravel()
            pivots.append(pivot)
            z = np.concatenate([zz[:, d:], z[-1:]]) if odd else zz[:, d:]
        return z[0], r, pivots

    def back(self, y0: np.ndarray, yk: np.ndarray, t: np.ndarray, pivots) -> np.ndarray:
        """All points ``(K + 1, d)`` from the end points, the free unknowns and the pivots."""
        y = np.stack([y0, yk])
        d = y.shape[1]
        for (qt, _, g, _, odd), zp in zip(self.levels[::-1], pivots[::-1]):
            pairs = qt.shape[0]
            known = np.empty((pairs, 2 * d + t.size))
            known[:, :d], known[:, d : 2 * d], known[:, 2 * d :] = y[:pairs], y[1 : pairs + 1], t
            full = np.empty((2 * pairs + 1 + odd, d))
            full[0 : 2 * pairs + 1 : 2] = y[: pairs + 1]
            full[1 : 2 * pairs : 2] = zp - (g @ known[:, :, None])[:, :, 0]
            if odd:
                full[-1] = y[-1]
            y = full
        return y


def end_pencil(a: np.ndarray, b: np.ndarray):
    """The last equation ``a y_0 + b y_K = 0`` of the chain ``a_k y_k + b_k y_{k+1} = 0``.

    The same orthogonal eliminations as :meth:`ChainReduction.reduce` (``a, b: (K, d, d)``),
    keeping only the new equations of every level: without borders, free unknowns and back
    substitution, each level is one QR and two products (Floquet multipliers need nothing
    else, :mod:`contcore_po.floquet`).
    """
    d = a.shape[1]
    while a.shape[0] > 1:
        pairs, odd = a.shape[0] // 2, a.shape[0] % 2
        end = 2 * pairs
        q = np.linalg.qr(np.concatenate([b[0:end:2], a[1:end:2]], axis=1), mode="complete")[0]
        qt = np.swapaxes(q[:, :, d:], 1, 2)  # the rows of Q^T that leave the shared point out
        new_a, new_b = qt[:, :, :d] @ a[0:end:2], qt[:, :, d:] @ b[1:end:2]
        if odd:  # the last equation waits for the next level
            new_a, new_b = np.concatenate([new_a, a[-1:]]), np.concatenate([new_b, b[-1:]])
        a, b = new_a, new_b
    return a[0], b[0]
