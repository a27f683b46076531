r"""Linear spectral analysis of ``M x'' + C x' + K x = 0`` (spec ssm.md §1).

First-order form (paper eqs. (4)-(5)): ``B z' = A z`` with ``z = (x, x')``,
``A = [[-K, 0], [0, M]]``, ``B = [[C, M], [M, 0]]``.  For an underdamped mode with eigenvalue
``lambda`` (``Im lambda > 0``) the right and left eigenvectors have the mechanical structure

.. math:: v = (\phi, \lambda \phi), \qquad u = (\theta, \bar\lambda \theta), \qquad
          (\lambda^2 M + \lambda C + K)\phi = 0, \quad \theta^*(\lambda^2 M + \lambda C + K) = 0,

so only ``phi`` and ``theta`` (length ``n``) are stored.

Gauge (deterministic, spec §1.2 [rec]): ``||v||_2 = 1`` in ``C^{2n}`` and the displacement entry
of largest modulus of ``phi`` real positive; the left vector is scaled so that
``u^* B v = theta^* (C + 2 lambda M) phi = 1``.

Three algorithms: ``"dense"`` (QZ on the ``2n`` pencil, small systems), ``"proportional"``
(undamped modes by sparse shift-invert ``K phi = omega^2 M phi`` and the modal damping of a
damping matrix diagonal in those modes, e.g. Rayleigh ``C = a M + b K``), and ``"shift_invert"``
(a few eigenvalues of smallest modulus of the first-order pencil by sparse shift-invert, left
vectors from the transposed pencil).  Modes are sorted by natural frequency ``|Im lambda|``.
"""

from __future__ import annotations

import logging

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from attrs import field, frozen

from contcore.arrays import readonly_complex
from contcore.errors import ConvergenceError, ProblemSpecError

logger = logging.getLogger(__name__)

#: systems with at most this many DOFs use the dense QZ algorithm when ``method="auto"``
DENSE_MAX_DOF = 200


@frozen(eq=False)
class LinearSpectrum:
    r"""Underdamped modes of the linear system, sorted by ``Im lambda`` ascending.

    Attributes
    ----------
    eigenvalues : (k,) complex
        ``lambda_j`` with ``Im lambda_j > 0``.
    phi : (n, k) complex
        Displacement parts of the right eigenvectors, gauge of the module docstring.
    theta : (n, k) complex
        Displacement parts of the left eigenvectors, ``theta_j^*(C + 2 lambda_j M) phi_j = 1``.
    method : str
        Algorithm that produced them.
    """

    eigenvalues: np.ndarray = field(converter=readonly_complex)
    phi: np.ndarray = field(converter=readonly_complex)
    theta: np.ndarray = field(converter=readonly_complex)
    method: str = "dense"

    @property
    def n_modes(self) -> int:
        """Number of modes found."""
        return self.eigenvalues.shape[0]

    @property
    def frequencies(self) -> np.ndarray:
        """Damped natural frequencies ``Im lambda_j`` (rad per time unit)."""
        return self.eigenvalues.imag

    @property
    def damping_ratios(self) -> np.ndarray:
        """``zeta_j = -Re lambda_j / |lambda_j|``."""
        return -self.eigenvalues.real / np.abs(self.eigenvalues)

    def right_vector(self, j: int) -> np.ndarray:
        """First-order right eigenvector ``v_j = (phi_j, lambda_j phi_j)``."""
        return np.concatenate([self.phi[:, j], self.eigenvalues[j] * self.phi[:, j]])

    def left_vector(self, j: int) -> np.ndarray:
        """First-order left eigenvector ``u_j = (theta_j, conj(lambda_j) theta_j)``."""
        return np.concatenate([self.theta[:, j], np.conj(self.eigenvalues[j]) * self.theta[:, j]])


def linear_spectrum(system, n_modes: int | None = None, method: str = "auto") -> LinearSpectrum:
    """Underdamped modes of ``system`` (a :class:`~contcore_model.MechanicalSystem`).

    Parameters
    ----------
    system : MechanicalSystem
        Provides ``M, C, K`` (dense or sparse).
    n_modes : int, optional
        Number of lowest-frequency modes wanted; all for ``"dense"`` when omitted, else 6.
    method : {"auto", "dense", "proportional", "shift_invert"}
        ``"auto"``: dense up to :data:`DENSE_MAX_DOF` DOFs, else ``"proportional"`` when the
        damping is diagonal in the undamped modes, else ``"shift_invert"``.

    Returns
    -------
    LinearSpectrum
    """
    if n_modes is not None and (int(n_modes) != n_modes or n_modes < 1):
        raise ProblemSpecError(f"linear_spectrum: `n_modes` = {n_modes!r} must be a positive integer")
    n = system.n
    if method == "auto":
        method = "dense" if n <= DENSE_MAX_DOF else "proportional"
        if method == "proportional":
            spectrum = _proportional(system, n_modes or 6, strict=False)
            return spectrum if spectrum is not None else _shift_invert(system, n_modes or 6)
    if method == "dense":
        return _dense(system, n_modes)
    if method == "proportional":
        return _proportional(system, n_modes or 6, strict=True)
    if method == "shift_invert":
        return _shift_invert(system, n_modes or 6)
    raise ProblemSpecError(
        f"linear_spectrum: unknown `method` {method!r}; use 'auto', 'dense', 'proportional' or 'shift_invert'"
    )


def first_order_matrices(system):
    """``(A, B)`` of the first-order form, sparse CSR if the system is sparse, else dense."""
    M, C, K = system.M, system.C, system.K
    if system.is_sparse:
        Z = sp.csr_array(M.shape)
        A = sp.block_array([[-K, Z], [Z, M]], format="csr")
        B = sp.block_array([[C, M], [M, Z]], format="csr")
        return A, B
    Z = np.zeros_like(M)
    return np.block([[-K, Z], [Z, M]]), np.block([[C, M], [M, Z]])


def _dense_matrix(a) -> np.ndarray:
    return a.toarray() if sp.issparse(a) else np.asarray(a)


def _dense(system, n_modes) -> LinearSpectrum:
    M, C, K = (_dense_matrix(a) for a in (system.M, system.C, system.K))
    n = M.shape[0]
    A = np.block([[-K, np.zeros((n, n))], [np.zeros((n, n)), M]])
    B = np.block([[C, M], [M, np.zeros((n, n))]])
    lam, vl, vr = sla.eig(A, B, left=True, right=True)
    finite = np.isfinite(lam) & (np.abs(lam) < 1e16)
    scale = np.max(np.abs(lam[finite])) if np.any(finite) else 1.0
    keep = np.flatnonzero(finite & (lam.imag > 1e-12 * scale))
    keep = keep[np.argsort(lam[keep].imag, kind="stable")]
    if n_modes is not None:
        keep = keep[:n_modes]
    phi = vr[:n, keep]
    theta = vl[:n, keep]
    return _gauged(lam[keep], phi, theta, M, C, "dense")


def _gauged(lam, phi, theta, M, C, method) -> LinearSpectrum:
    """Apply the gauge of the module docstring to right and left vectors."""
    phi = np.array(phi, dtype=complex)
    theta = np.array(theta, dtype=complex)
    for j in range(lam.shape[0]):
        norm = np.linalg.norm(phi[:, j]) * np.sqrt(1.0 + abs(lam[j]) ** 2)
        top = np.argmax(np.abs(phi[:, j]))
        phase = phi[top, j] / abs(phi[top, j])
        phi[:, j] = phi[:, j] / (norm * phase)
        mu = np.vdot(theta[:, j], C @ phi[:, j] + 2 * lam[j] * (M @ phi[:, j]))
        theta[:, j] = theta[:, j] / np.conj(mu)
    return LinearSpectrum(lam, phi, theta, method)


def _undamped_modes(system, k):
    """``k`` lowest undamped modes, mass-normalised, by shift-invert about 0."""
    n = system.n
    if k >= n - 1:
        raise ProblemSpecError(
            f"linear_spectrum: `n_modes` = {k} too large for sparse eigensolvers on n = {n} DOFs; "
            "use method='dense'"
        )
    K = sp.csc_array(system.K) if system.is_sparse else np.asarray(system.K)
    M = sp.csc_array(system.M) if system.is_sparse else np.asarray(system.M)
    try:
        # a fixed start vector: ARPACK's own random one differs from process to process, and
        # with it every mode, and every model built on them, past about 1e-13
        w2, U = spla.eigsh(K, k=k, M=M, sigma=0.0, which="LM", ncv=min(n - 1, max(2 * k + 1, 4 * k + 20)),
                           v0=np.random.default_rng(0).standard_normal(n))
    except spla.ArpackNoConvergence as exc:
        raise ConvergenceError(f"linear_spectrum: ARPACK did not converge for {k} undamped modes") from exc
    order = np.argsort(w2)
    w2, U = w2[order], U[:, order]
    U = U / np.sqrt(np.einsum("ij,ij->j", U, M @ U))
    return w2, U


def _proportional(system, k, strict: bool) -> LinearSpectrum | None:
    r"""Modal damping shortcut: ``lambda = (-beta + i sqrt(4 omega^2 - beta^2)) / 2``.

    Valid when ``C phi_j = beta_j M phi_j`` for the undamped modes (checked to 1e-8 relative).
    """
    w2, U = _undamped_modes(system, k)
    M, C = system.M, system.C
    CU = C @ U
    beta = np.einsum("ij,ij->j", U, CU)
    mismatch = np.linalg.norm(CU - (M @ U) * beta, axis=0)
    tol = 1e-8 * max(np.linalg.norm(CU, axis=0).max(), np.finfo(float).tiny)
    if np.any(mismatch > tol):
        if strict:
            raise ProblemSpecError(
                "linear_spectrum: method='proportional' needs a damping matrix diagonal in the "
                f"undamped modes; the residual |C phi - beta M phi| reaches {mismatch.max():.3e}. "
                "Use method='shift_invert'"
            )
        return None
    disc = 4 * w2 - beta**2
    if np.any(disc <= 0):
        raise ProblemSpecError(
            f"linear_spectrum: mode(s) {np.flatnonzero(disc <= 0).tolist()} are overdamped; "
            "SSM master modes must be underdamped"
        )
    lam = (-beta + 1j * np.sqrt(disc)) / 2
    for j, zeta in enumerate(beta / (2 * np.sqrt(w2))):
        logger.info("mode %d: omega = %.8g, modal damping ratio %.4g", j, np.sqrt(w2[j]), zeta)
    # with C phi = beta M phi the left vector is a multiple of phi (symmetric M, K assumed by eigsh)
    return _gauged(lam, U, U, M, C, "proportional")


def _shift_invert(system, k) -> LinearSpectrum:
    """``2k`` eigenvalues of smallest modulus of the pencil ``(A, B)``, left vectors from its transpose."""
    A, B = first_order_matrices(system)
    A, B = sp.csc_array(A), sp.csc_array(B)
    n = system.n
    lam, V = _smallest_eigenpairs(A, B, 2 * k + 2)
    lamt, U = _smallest_eigenpairs(sp.csc_array(A.T), sp.csc_array(B.T), 2 * k + 2)
    keep = np.flatnonzero(lam.imag > 0)
    keep = keep[np.argsort(lam[keep].imag, kind="stable")][:k]
    phi = V[:n, keep]
    theta = np.empty_like(phi)
    for c, j in enumerate(keep):
        # u^* A = lambda u^* B  <=>  A^T u = conj(lambda) B^T u  (A, B real)
        match = np.argmin(np.abs(lamt - np.conj(lam[j])))
        if abs(lamt[match] - np.conj(lam[j])) > 1e-6 * abs(lam[j]):
            raise ConvergenceError(
                f"linear_spectrum: no left eigenvector found for lambda = {lam[j]:.8g}"
            )
        theta[:, c] = U[:n, match]
    return _gauged(lam[keep], phi, theta, system.M, system.C, "shift_invert")


def _smallest_eigenpairs(A, B, k):
    """Eigenpairs of ``A v = lambda B v`` nearest 0 via ``A^{-1} B v = v / lambda``."""
    lu = spla.splu(A)
    op = spla.LinearOperator(A.shape, matvec=lambda x: lu.solve(B @ x), dtype=float)
    try:
        mu, V = spla.eigs(op, k=k, which="LM", ncv=min(A.shape[0] - 1, max(2 * k + 1, 4 * k + 20)),
                          v0=np.random.default_rng(0).standard_normal(A.shape[0]))  # reproducible (above)
    except spla.ArpackNoConvergence as exc:
        raise ConvergenceError(f"linear_spectrum: ARPACK did not converge for {k} eigenvalues") from exc
    return 1.0 / mu, V
