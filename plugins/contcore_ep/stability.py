r"""Stability of equilibria and the SN / HB test functions.

For ``x' = f(x, p)`` with eigenvalues ``lambda_i`` of ``A = f_x``:

* SN (fold) test: ``psi_SN = det A = prod_i lambda_i``;
* HB test: the bialternate-product determinant ``psi_HB = prod_{i<j} (lambda_i + lambda_j)``,
  which vanishes when a complex pair crosses the imaginary axis (and at neutral saddles,
  which :func:`classify_hopf` discards).

Both are reported as ``sign * exp(mean log |factor|)`` (a geometric mean): continuous, zero
exactly where the product is, and free of overflow.  Small systems use a dense eigen-
decomposition; above ``dense_limit`` unknowns the SN test comes from the sign and pivots of
a sparse LU of ``A`` and stability from the few eigenvalues nearest the origin
(shift-invert Arnoldi), so no dense eigenproblem of the whole Jacobian is solved.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contcore.newton import determinant_sign


def geometric_sign_mean(factors: np.ndarray) -> float:
    """``sign(prod f) * exp(mean log|f|)`` for real or complex-conjugate-closed factors."""
    factors = np.asarray(factors)
    if factors.size == 0:
        return 1.0
    mags = np.abs(factors)
    if np.any(mags == 0):
        return 0.0
    prod_phase = np.prod(factors / mags)
    return float(np.sign(prod_phase.real) * np.exp(np.mean(np.log(mags))))


def dense_tests(A: np.ndarray, tol: float = 1e-10):
    """SN and HB test values, unstable count and eigenvalues from a dense ``A``."""
    lam = np.linalg.eigvals(A)
    lam = lam[np.lexsort((-lam.imag, -lam.real))]
    iu = np.triu_indices(lam.size, k=1)
    psi_sn = geometric_sign_mean(lam)
    psi_hb = geometric_sign_mean(lam[iu[0]] + lam[iu[1]]) if lam.size > 1 else 1.0
    n_unstable = int(np.sum(lam.real > tol * max(1.0, np.max(np.abs(lam)))))
    return psi_sn, psi_hb, n_unstable, lam


def sparse_tests(A, n_eigs: int = 8):
    """SN test from a sparse LU and the ``n_eigs`` eigenvalues nearest 0 (shift-invert)."""
    A = sp.csc_matrix(A)
    lu = spla.splu(A)
    diag = np.abs(lu.U.diagonal())
    psi_sn = determinant_sign(lu) * float(np.exp(np.mean(np.log(np.maximum(diag, 1e-300)))))
    k = min(n_eigs, A.shape[0] - 2)
    lam = spla.eigs(spla.aslinearoperator(A), k=k, sigma=0.0, which="LM",
                    OPinv=spla.LinearOperator(A.shape, matvec=lu.solve, dtype=float),
                    return_eigenvectors=False, v0=np.ones(A.shape[0]))
    lam = lam[np.lexsort((-lam.imag, -lam.real))]
    iu = np.triu_indices(lam.size, k=1)
    psi_hb = geometric_sign_mean(lam[iu[0]] + lam[iu[1]])
    n_unstable = int(np.sum(lam.real > 1e-10 * max(1.0, np.max(np.abs(lam)))))
    return psi_sn, psi_hb, n_unstable, lam


def critical_pair(lam: np.ndarray):
    """The pair ``(lambda_i, lambda_j)`` with ``|lambda_i + lambda_j|`` smallest."""
    iu = np.triu_indices(lam.size, k=1)
    k = int(np.argmin(np.abs(lam[iu[0]] + lam[iu[1]])))
    return lam[iu[0][k]], lam[iu[1][k]]


def classify_hopf(lam: np.ndarray, tol: float = 1e-6):
    """``("HB", omega)`` if the critical pair is ``+- i omega``, else ``(None, 0)`` (neutral saddle)."""
    a, b = critical_pair(lam)
    scale = max(1.0, abs(a), abs(b))
    if abs(a.imag) > tol * scale and abs(a.real) < 1e-4 * scale:
        return "HB", float(abs(a.imag))
    return None, 0.0
