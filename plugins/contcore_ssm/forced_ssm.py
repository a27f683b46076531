r"""The time-periodic SSM at first order in ``eps`` and up to order ``k`` in ``p`` (spec ssm.md §3.1).

Paper eqs. (8)-(9) expand ``W_eps(p, phi) = W(p) + eps X(p, phi)`` and
``R_eps = R(p) + eps S(p, phi)`` (``phi = Omega t``) and keep only ``X = X_0(phi)``, ``S = S_0``
(the "leading-order" truncation, :mod:`contcore_ssm.non_autonomous`).  Here ``X`` and ``S`` are
expanded in multi-indices and harmonics,

.. math:: X = \sum_{\kappa = \pm 1} \sum_{|m| \le k} X_{m,\kappa}\, p^m e^{i\kappa\phi}, \qquad
          S = \sum_{\kappa = \pm 1} \sum_{|m| \le k} S_{m,\kappa}\, p^m e^{i\kappa\phi},

and the order-``eps`` invariance equation

.. math:: B\,[DW(p)\, S + DX(p)\, R(p) + \Omega\, \partial_\phi X] = A X + DF(W(p))\, X + F_{ext}(\phi)

is solved term by term.  Collecting ``p^m e^{i\kappa\phi}``:

.. math:: ((\Lambda_m + i\kappa\Omega) B - A)\, X_{m,\kappa} + B \sum_{a \in J} v_a (S_{m,\kappa})_a
          = [DF(W) X]_{m,\kappa} + \delta_{m0} F_\kappa - B\,(Q^X_{m,\kappa} + Q^S_{m,\kappa}),

.. math:: Q^X_{m,\kappa} = \sum_{\alpha - e_b + \beta = m,\ |\beta| \ge 2} \alpha_b (R_\beta)_b X_{\alpha,\kappa},
          \qquad
          Q^S_{m,\kappa} = \sum_{\alpha - e_b + \beta = m,\ |\alpha| \ge 2} \alpha_b (S_{\beta,\kappa})_b W_\alpha,

``F_{+1} = (F/2, 0)`` and ``[DF(W)X] = (-[Df(W) X], 0)`` (:mod:`contcore_ssm.truncated_polynomials`).
The right-hand side only reads ``X``, ``S`` of orders ``< |m|`` and ``W``, ``R`` of orders
``<= |m| + 1`` (``W_\alpha`` with ``|\alpha| = |m| + 1`` meets ``S_0 = r``), so ``k <= q - 1``.

*Resonant terms.*  ``p^m e^{i\kappa\phi}`` stays in the equation of coordinate ``a`` iff
``m . nu + kappa = nu_a`` (``nu = (m_1, -m_1, ...)``, :mod:`contcore_ssm.resonance`): exactly the
terms that are autonomous in the rotating frame ``q_i = z_i e^{i m_i phi}``, i.e. near resonant
for ``Omega`` near ``Omega_0`` (``i Omega ~ lambda_1``, ``lambda_2 ~ 2 lambda_1``).  With
``Omega`` near ``omega_1`` the first ones are ``q_2 e^{-i phi}`` in the ``q_1`` equation and
``q_1 e^{i phi}`` in the ``q_2`` equation (``k = 1``), ``q_1 conj(q_1) e^{i phi}`` in the ``q_1``
equation (``k = 2``).  Each system is solved by the bordered solve of
:mod:`contcore_ssm.homological` (gauge ``u_a^* B X_{m,kappa} = 0``, ``S = u_a^* (rhs)``).  Because
the damping enters ``Lambda_m + i kappa Omega`` and ``lambda_a`` differently, the forced
operators are never exactly singular, and for a nonsingular operator the bordered solution is
*the* solution with ``S = u_a^*(rhs)`` (``u_a^* B L^{-1} = u_a^* / (Lambda - lambda_a)``): the
minimum-norm (SSMTool) and normal-form gauges of the autonomous part lead to the same forced
solve, only their ``W``, ``R`` differ.

*Frequency.*  ``X_{m,kappa}``, ``S_{m,kappa}`` depend on ``Omega`` smoothly (through
``X_0(Omega)``).  They are computed once at a reference frequency ``Omega_ref`` (the base frequency
``Omega_0``, where SSMTool also evaluates ``r``); at ``Omega != Omega_ref`` this leaves a residual
``O(eps |Omega - Omega_ref| |p|)`` from orders ``|m| >= 1``, small against ``eps |p|`` inside the
resonance band.  ``S_0 = r`` is ``Omega``-independent and ``X_0(Omega)`` is recomputed at every
``Omega`` when mapping back, as at leading order.

Conjugate symmetry of a real system gives ``X_{\bar m,-1} = \overline{X_{m,+1}}`` and
``S_{\bar m,-1} = P \overline{S_{m,+1}}``: only ``kappa = +1`` is solved and stored.
"""

from __future__ import annotations

import logging

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly
from contcore.errors import ProblemSpecError
from contcore_ssm.autonomous_ssm import master_coordinates
from contcore_ssm.homological import FirstOrderSolver, SecondOrderSolver
from contcore_ssm.multi_index import conjugate_multi_index
from contcore_ssm.truncated_polynomials import TruncatedProduct, linearised_force

logger = logging.getLogger(__name__)


@frozen(eq=False)
class ForcedSSM:
    """Coefficients ``X_{m,+1}``, ``S_{m,+1}`` of the ``e^{+i phi}`` harmonic, orders ``0..k``.

    Attributes
    ----------
    indices : (size, l) int
        Multi-indices of orders ``0..k`` (row 0 is ``m = 0``).
    X : (2n, size) complex
        ``X_{m,+1}`` in first-order coordinates ``z = (x, x')``.
    S : (l, size) complex
        ``S_{m,+1}``; row ``a`` is the equation of coordinate ``p_a`` (zero off the resonant set).
    Omega : float
        Reference forcing frequency ``Omega_ref`` of the solves.
    """

    indices: np.ndarray = field(converter=readonly)
    X: np.ndarray = field(converter=readonly)
    S: np.ndarray = field(converter=readonly)
    Omega: float

    @property
    def order(self) -> int:
        """Forcing order ``k`` (highest ``|m|``)."""
        return int(self.indices.sum(axis=1).max())

    def monomials(self, p: np.ndarray) -> np.ndarray:
        """``p^m`` of shape ``(size, s)`` for ``p`` of shape ``(l, s)``."""
        p = np.asarray(p)
        out = np.ones((self.indices.shape[0],) + p.shape[1:], dtype=complex)
        for a in range(self.indices.shape[1]):
            out = out * p[a][None] ** self.indices[:, a].reshape((-1,) + (1,) * (p.ndim - 1))
        return out

    def evaluate(self, p: np.ndarray, phase: np.ndarray, x0: np.ndarray | None = None) -> np.ndarray:
        r"""``X(p, phi) = 2 Re \sum_m X_{m,+1} p^m e^{i phi}`` (real, ``(2n, s)``).

        ``x0`` replaces the ``m = 0`` coefficient (``X_0(Omega)`` recomputed at the orbit's ``Omega``).
        """
        X = np.array(self.X)
        if x0 is not None:
            X[:, 0] = x0
        return 2 * ((X @ self.monomials(p)) * np.exp(1j * np.asarray(phase))).real

    def reduced_dynamics(self, p: np.ndarray, phase: np.ndarray) -> np.ndarray:
        r"""``S(p, phi) = \sum_m (S_{m,+1} p^m e^{i phi} + P conj(S_{m,+1}) p^{\bar m} e^{-i phi})``."""
        mono = self.monomials(p)
        e = np.exp(1j * np.asarray(phase))
        plus = (self.S @ mono) * e
        l = self.S.shape[0]
        perm = np.arange(l).reshape(-1, 2)[:, ::-1].reshape(-1)
        conj_mono = self.monomials(np.asarray(p)[perm])  # p^{m-bar} = (P p)^m
        minus = (np.conj(self.S)[perm] @ conj_mono) * np.conj(e)
        return plus + minus

    def rotating_terms(self):
        r"""State-dependent forced terms of the ``q_i`` equations in the rotating frame.

        Returns ``(mode, exponents, sigma)`` for all orders ``|m| >= 1``: the ``q_i`` equation gets
        ``eps sigma z^{exponents}`` (``z`` over ``(z_1, conj z_1, ...)``), from ``S_{m,+1}`` in row
        ``2i`` (exponents ``m``) and from ``conj S_{m,+1}`` in row ``2i + 1`` (exponents ``m-bar``, the
        ``e^{-i phi}`` harmonic).
        """
        mode, exps, sigma = [], [], []
        orders = self.indices.sum(axis=1)
        for col in np.flatnonzero(orders >= 1):
            for a in np.flatnonzero(self.S[:, col]):
                if a % 2 == 0:
                    mode.append(a // 2), exps.append(self.indices[col]), sigma.append(self.S[a, col])
                else:
                    mode.append(a // 2)
                    exps.append(conjugate_multi_index(self.indices[col]))
                    sigma.append(np.conj(self.S[a, col]))
        l = self.indices.shape[1]
        mode = np.asarray(mode, dtype=np.int64)
        exps = np.asarray(exps, dtype=np.int64).reshape(-1, l)
        sigma = np.asarray(sigma, dtype=complex)
        order = np.lexsort((exps.sum(axis=1), mode))  # by equation, then by order
        return mode[order], exps[order], sigma[order]


def _mixed_candidates(basis, R, k):
    """``(beta, b, R_beta_b)`` of the nonzero ``R`` entries with ``2 <= |beta| <= k``."""
    cols = np.flatnonzero((basis.orders >= 2) & (basis.orders <= k))
    entries = [(basis.indices[c], b, R[b, c]) for c in cols for b in np.flatnonzero(R[:, c])]
    if not entries:
        return np.zeros((0, basis.l), dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=complex)
    beta, b, val = zip(*entries)
    return np.asarray(beta), np.asarray(b), np.asarray(val)


def compute_forced_ssm(system, spectrum, master, ssm, order: int, Omega: float, *,
                       formulation: str = "second") -> ForcedSSM:
    """Solve the forced homological equations of the module docstring for ``|m| = 0..order``.

    Parameters
    ----------
    system : MechanicalSystem
    spectrum : LinearSpectrum
    master : sequence of int
        Master modes (as for the autonomous SSM ``ssm``).
    ssm : AutonomousSSM
        Autonomous coefficients ``W``, ``R`` (any gauge) of order ``q >= order + 1``.
    order : int
        Forcing order ``k >= 0`` (``0`` is the leading-order truncation).
    Omega : float
        Reference forcing frequency ``Omega_ref``.
    formulation : {"second", "first"}
        ``n x n`` or ``2n x 2n`` bordered solves (same result).
    """
    k = int(order)
    if k != order or k < 0 or k > ssm.order - 1:
        raise ProblemSpecError(
            f"forcing order {order!r} must be an integer in [0, order - 1] = [0, {ssm.order - 1}]: the "
            "order-k forced terms meet W of order k + 1; raise `order` or lower `forcing_order`"
        )
    phi, theta, lam = master_coordinates(spectrum, master)
    nu, n, l = ssm.nu, system.n, lam.size
    product = TruncatedProduct(l, k)
    size = product.size
    basis = ssm.basis
    # W on orders 0..k (constant term zero) for the linearised force
    Wk = np.zeros((2 * n, size), dtype=complex)
    low = product.orders >= 1
    Wk[:, low] = ssm.W[:, [basis.position(m) for m in product.indices[low]]]
    X = np.zeros((2 * n, size), dtype=complex)
    S = np.zeros((l, size), dtype=complex)
    solver = {"second": SecondOrderSolver, "first": FirstOrderSolver}[formulation](system, phi, theta, lam)
    F_half = system.forcing.complex_amplitude().astype(complex) / 2
    beta_R, b_R, val_R = _mixed_candidates(basis, ssm.R, k)
    alpha_cols = np.flatnonzero((basis.orders >= 2) & (basis.orders <= k + 1))
    alpha_W = basis.indices[alpha_cols]
    eye = np.eye(l, dtype=np.int64)
    for j in range(k + 1):
        DfX = linearised_force(system, product, Wk, X) if j >= 1 else np.zeros((n, size), dtype=complex)
        for col in product.of_order(j):
            m = product.indices[col]
            Q = np.zeros(2 * n, dtype=complex)
            if beta_R.size:
                # Q^X: alpha = m - beta + e_b, needs alpha >= 0 (then alpha_b >= 1)
                alpha = m[None] - beta_R + eye[b_R]
                ok = np.all(alpha >= 0, axis=1)
                if np.any(ok):
                    pos = product.positions(alpha[ok])
                    Q += X[:, pos] @ (alpha[ok, b_R[ok]] * val_R[ok])
            for b in range(l):
                # Q^S: beta = m - alpha + e_b >= 0 with alpha_b >= 1, |alpha| >= 2
                beta = m[None] - alpha_W + eye[b]
                ok = np.all(beta >= 0, axis=1) & (alpha_W[:, b] >= 1)
                if np.any(ok):
                    coef = alpha_W[ok, b] * S[b, product.positions(beta[ok])]
                    Q += ssm.W[:, alpha_cols[ok]] @ coef
            J = np.flatnonzero(nu == int(m @ nu) + 1)
            Fx = -DfX[:, col] + (F_half if j == 0 else 0.0)
            X[:, col], S[J, col] = solver.solve(complex(m @ lam) + 1j * Omega, J, Fx, Q)
        logger.info("forced SSM order %d: %d multi-indices solved", j, product.of_order(j).size)
    return ForcedSSM(product.indices, X, S, float(Omega))
