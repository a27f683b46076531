r"""Autonomous SSM ``z = W(p)`` and its reduced dynamics ``p' = R(p)`` (spec ssm.md §2).

Invariance ``B DW(p) R(p) = A W(p) + F(W(p))`` collected at ``p^m``, ``|m| = k >= 2``:

.. math:: (\Lambda_m B - A) W_m = F_m - B \sum_{i} v_i (R_m)_i - B Q_m,
          \qquad Q_m = \sum_{\alpha - e_j + \beta = m,\ |\alpha|, |\beta| \ge 2} \alpha_j (R_\beta)_j W_\alpha,

with ``F_m = (-[f \circ W]_m, 0)``, ``Lambda_m = m . lambda`` and ``(R_m)_i`` nonzero only for the
resonant coordinates of :mod:`contcore_ssm.resonance` (normal-form style).  Each system is solved
gauge-fixed by :mod:`contcore_ssm.homological`.  Conjugate symmetry of a real system,
``W_{\bar m} = \overline{W_m}``, ``R_{\bar m} = P \overline{R_m}`` (spec §2.7), halves the work.
"""

from __future__ import annotations

import logging
import warnings

import numpy as np
import scipy.sparse as sp
from attrs import field, frozen

from contcore.arrays import readonly
from contcore.errors import ProblemSpecError
from contcore_ssm.composition import NonlinearComposition
from contcore_ssm.homological import (
    EXACT_RESONANCE_TOL,
    GAUGES,
    NEAR_EXACT_FACTOR,
    FirstOrderSolver,
    NearExactResonanceWarning,
    SecondOrderSolver,
)
from contcore_ssm.multi_index import MonomialBasis
from contcore_ssm.resonance import check_inner_resonances, coordinate_frequencies, resonant_coordinates

logger = logging.getLogger(__name__)


@frozen(eq=False)
class AutonomousSSM:
    """Coefficients of ``W(p) = sum_m W_m p^m`` and ``R(p) = sum_m R_m p^m``.

    Attributes
    ----------
    basis : MonomialBasis
        Multi-indices of orders ``1..order`` (columns of ``W`` and ``R``).
    W : (2n, basis.size) complex
        ``W_m`` in first-order coordinates ``z = (x, x')``.
    R : (l, basis.size) complex
        ``R_m``; row ``a`` is the equation of coordinate ``p_a``.
    lam : (l,) complex
        Coordinate eigenvalues ``(lambda_1, conj lambda_1, ...)``.
    nu : (l,) int
        Coordinate frequencies ``(m_1, -m_1, ...)`` of the declared resonance.
    gauge : str
        Gauge of the resonant solves (:mod:`contcore_ssm.homological`).
    """

    basis: MonomialBasis
    W: np.ndarray = field(converter=readonly)
    R: np.ndarray = field(converter=readonly)
    lam: np.ndarray = field(converter=readonly)
    nu: np.ndarray = field(converter=readonly)
    gauge: str = "normal-form"

    @property
    def order(self) -> int:
        """Expansion order ``q``."""
        return self.basis.order

    def evaluate(self, p: np.ndarray) -> np.ndarray:
        """``W(p)`` (real part) for ``p`` of shape ``(l,)`` or ``(l, s)``."""
        return (self.W @ self.basis.evaluate(p)).real

    def reduced_dynamics(self, p: np.ndarray) -> np.ndarray:
        """``R(p)`` (complex) for ``p`` of shape ``(l,)`` or ``(l, s)``."""
        return self.R @ self.basis.evaluate(p)


def master_coordinates(spectrum, master):
    """``(phi, theta, lam)`` of the coordinates ``(q_1, conj q_1, ...)`` of the master modes."""
    cols = np.repeat(np.asarray(master, dtype=np.int64), 2)
    conj = np.tile([False, True], len(master))
    phi = np.where(conj, np.conj(spectrum.phi[:, cols]), spectrum.phi[:, cols])
    theta = np.where(conj, np.conj(spectrum.theta[:, cols]), spectrum.theta[:, cols])
    lam = np.where(conj, np.conj(spectrum.eigenvalues[cols]), spectrum.eigenvalues[cols])
    return phi, theta, lam


def _mixed_term_matrix(basis: MonomialBasis, R: np.ndarray, k: int, targets: np.ndarray) -> sp.csr_array:
    """Sparse ``(size, len(targets))`` matrix ``S`` with ``Q_m = W S[:, m]`` (orders 2..k-1 of ``R``)."""
    rows, cols, vals = [], [], []
    live = np.flatnonzero((basis.orders >= 2) & (basis.orders <= k - 1))
    entries = [(b, j, R[j, b]) for b in live for j in np.flatnonzero(R[:, b])]
    for t, col in enumerate(targets):
        m = basis.indices[col]
        for b, j, r in entries:
            alpha = m - basis.indices[b]
            alpha[j] += 1
            if np.all(alpha >= 0) and alpha.sum() >= 2:
                rows.append(basis.position(alpha))
                cols.append(t)
                vals.append(alpha[j] * r)
    return sp.csr_array(
        (np.asarray(vals, dtype=complex), (np.asarray(rows, dtype=np.int64), np.asarray(cols, dtype=np.int64))),
        shape=(basis.size, targets.size),
    )


def _warn_near_exact(basis: MonomialBasis, nu: np.ndarray, lam: np.ndarray) -> None:
    """Warn where a resonant solve's detuning is just above :data:`EXACT_RESONANCE_TOL`."""
    for col in np.flatnonzero(basis.orders >= 2):
        m = basis.indices[col]
        for a in resonant_coordinates(m, nu):
            detuning = abs(m @ lam - lam[a]) / abs(lam[a])
            if EXACT_RESONANCE_TOL < detuning <= NEAR_EXACT_FACTOR * EXACT_RESONANCE_TOL:
                warnings.warn(
                    f"monomial {tuple(m.tolist())} in the equation of coordinate {a} has relative detuning "
                    f"{detuning:.3g}, just above EXACT_RESONANCE_TOL = {EXACT_RESONANCE_TOL:g}: the 'ssmtool' "
                    "gauge solves it as regular (normal-form gauge), and its coefficients jump to the "
                    "minimum-norm ones if the detuning drops below the tolerance; compare with "
                    "gauge='normal-form' to see how much the predictions depend on it",
                    NearExactResonanceWarning,
                    stacklevel=3,
                )
                return


def _swap_pairs(R: np.ndarray) -> np.ndarray:
    """``P R``: swap the rows of each conjugate pair."""
    l = R.shape[0]
    perm = np.arange(l).reshape(-1, 2)[:, ::-1].reshape(-1)
    return R[perm]


def compute_autonomous_ssm(system, spectrum, master, resonance, order: int, *, formulation: str = "second",
                           use_symmetry: bool = True, reltol: float = 0.5,
                           gauge: str = "normal-form") -> AutonomousSSM:
    """Solve the homological equations of orders ``2..order``.

    Parameters
    ----------
    system : MechanicalSystem
    spectrum : LinearSpectrum
    master : sequence of int
        Mode numbers (positions in ``spectrum``) spanning the master subspace.
    resonance : sequence of int
        Declared internal resonance ``(m_1, ..., m_M)``.
    order : int
        Expansion order ``q >= 1``.
    formulation : {"second", "first"}
        ``n x n`` second-order solves or ``2n x 2n`` first-order solves (same result).
    use_symmetry : bool
        Solve only one multi-index per conjugate pair (``False`` solves all, for checking).
    reltol : float
        Near-resonance tolerance of the undeclared-resonance check (spec §2.3, 0.5).
    gauge : {"normal-form", "ssmtool"}
        Gauge of the resonant solves (:mod:`contcore_ssm.homological`, spec §2.4).
    """
    if gauge not in GAUGES:
        raise ProblemSpecError(f"`gauge` = {gauge!r}; use one of {GAUGES}")
    phi, theta, lam = master_coordinates(spectrum, master)
    nu = coordinate_frequencies(resonance)
    l = lam.size
    basis = MonomialBasis(l, order)
    n = system.n
    W = np.zeros((2 * n, basis.size), dtype=complex)
    R = np.zeros((l, basis.size), dtype=complex)
    first = basis.of_order(1)
    for a in range(l):
        col = first[np.flatnonzero(basis.indices[first, a])[0]]
        W[:, col] = np.concatenate([phi[:, a], lam[a] * phi[:, a]])
        R[a, col] = lam[a]
    if order >= 2:
        check_inner_resonances(basis.indices[basis.orders >= 2], nu, lam, reltol)
        if gauge == "ssmtool":
            _warn_near_exact(basis, nu, lam)
    solver_cls = {"second": SecondOrderSolver, "first": FirstOrderSolver}[formulation]
    solver = solver_cls(system, phi, theta, lam, gauge)
    composition = NonlinearComposition(system, basis)
    for k in range(2, order + 1):
        targets = basis.representatives(k) if use_symmetry else basis.of_order(k)
        Fx = -composition.coefficients(W, k, targets)
        Q = W @ _mixed_term_matrix(basis, R, k, targets)
        for t, col in enumerate(targets):
            m = basis.indices[col]
            J = resonant_coordinates(m, nu)
            W[:, col], R[J, col] = solver.solve(complex(m @ lam), J, Fx[:, t], Q[:, t])
        if use_symmetry:
            conj = basis.conjugate[targets]
            W[:, conj] = np.conj(W[:, targets])
            R[:, conj] = _swap_pairs(np.conj(R[:, targets]))
        logger.info("SSM order %d: %d multi-indices solved", k, targets.size)
    return AutonomousSSM(basis, W, R, lam, nu, gauge)
