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

    Attributes
    ----------
    levels : tuple
        Per level: ``(qt, r1_inv, left, right, tail, x, odd)`` of its pairs.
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
        levels = []
        while a.shape[0] > 1:
            k = a.shape[0]
            pairs, odd = k // 2, bool(k % 2)
            end = 2 * pairs
            q, r = np.linalg.qr(np.concatenate([b[0:end:2], a[1:end:2]], axis=1), mode="complete")
            qt = np.swapaxes(q, 1, 2)
            left = qt[:, :, :d] @ a[0:end:2]
            right = qt[:, :, d:] @ b[1:end:2]
            tail = qt[:, :, :d] @ t[0:end:2] + qt[:, :, d:] @ t[1:end:2]
            r1_inv = np.linalg.inv(r[:, :d, :])
            x = w[1:end:2] @ r1_inv  # W_mid R_1^{-1}, (pairs, m, d)
            kept = w[0 : end + 1 : 2].copy()
            kept[:pairs] -= x @ left[:, :d]
            kept[1:] -= x @ right[:, :d]
            v = v - np.sum(x @ tail[:, :d], axis=0)
            levels.append((qt, r1_inv, left[:, :d], right[:, :d], tail[:, :d], x, odd))
            new_a, new_b, new_t = left[:, d:], right[:, d:], tail[:, d:]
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
        right-hand sides and the pivot rows' right-hand sides of every level.
        """
        d = z.shape[1]
        pivots = []
        for qt, _, _, _, _, x, odd in self.levels:
            end = 2 * qt.shape[0]
            zz = np.einsum("pij,pj->pi", qt[:, :, :d], z[0:end:2]) + \
                np.einsum("pij,pj->pi", qt[:, :, d:], z[1:end:2])
            r = r - np.einsum("pmd,pd->m", x, zz[:, :d])
            pivots.append(zz[:, :d])
            z = np.concatenate([zz[:, d:], z[-1:]]) if odd else zz[:, d:]
        return z[0], r, pivots

    def back(self, y0: np.ndarray, yk: np.ndarray, t: np.ndarray, pivots) -> np.ndarray:
        """All points ``(K + 1, d)`` from the end points, the free unknowns and the pivots."""
        y = np.stack([y0, yk])
        for (qt, r1_inv, left, right, tail, _, odd), zp in zip(self.levels[::-1], pivots[::-1]):
            pairs = qt.shape[0]
            even = y[: pairs + 1]
            rhs = zp - np.einsum("pij,pj->pi", left, even[:-1]) - \
                np.einsum("pij,pj->pi", right, even[1:]) - tail @ t
            mid = np.einsum("pij,pj->pi", r1_inv, rhs)
            full = np.empty((2 * pairs + 1 + odd, y.shape[1]))
            full[0 : 2 * pairs + 1 : 2] = even
            full[1 : 2 * pairs : 2] = mid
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
