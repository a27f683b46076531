r"""Stability of equilibria and the SN / HB test functions.

For ``x' = f(x, p)`` with eigenvalues ``lambda_i`` of ``A = f_x``:

* SN (fold) test: ``psi_SN = det A = prod_i lambda_i``;
* HB test: the bialternate-product determinant ``psi_HB = prod_{i<j} (lambda_i + lambda_j)``,
  which vanishes when a complex pair crosses the imaginary axis (and at neutral saddles,
  which :func:`classify_hopf` discards).

Both are reported as ``sign(product) * min |factor|``: continuous (a minimum of continuous
functions), zero exactly where the product is, linear through a simple zero (so the event
locator converges fast) and free of overflow.  Small systems use a dense eigen-
decomposition; above ``dense_limit`` unknowns the SN test comes from the sign and pivots of
a sparse LU of ``A`` and stability from the few eigenvalues nearest the origin
(shift-invert Arnoldi), so no dense eigenproblem of the whole Jacobian is solved.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contcore.errors import ConvergenceError
from contcore.newton import determinant_sign


def signed_min(factors: np.ndarray) -> float:
    """``sign(prod f) * min |f|`` for real or conjugate-closed complex factors."""
    factors = np.asarray(factors)
    if factors.size == 0:
        return 1.0
    mags = np.abs(factors)
    if np.any(mags == 0):
        return 0.0
    phase = np.prod(factors / mags)
    return float(np.sign(phase.real) * mags.min())


def dense_tests(A: np.ndarray, tol: float = 1e-10):
    """SN and HB test values, unstable count and eigenvalues from a dense ``A``."""
    lam = np.linalg.eigvals(A)
    lam = lam[np.lexsort((-lam.imag, -lam.real))]
    iu = np.triu_indices(lam.size, k=1)
    psi_sn = signed_min(lam)
    psi_hb = signed_min(lam[iu[0]] + lam[iu[1]]) if lam.size > 1 else 1.0
    n_unstable = int(np.sum(lam.real > tol * max(1.0, np.max(np.abs(lam)))))
    return psi_sn, psi_hb, n_unstable, lam


def sparse_tests(A, n_eigs: int = 8):
    """SN and HB tests from a sparse LU and the ``n_eigs`` eigenvalues nearest 0.

    The sign of ``det A`` comes from the LU factors, the magnitudes from shift-invert
    Arnoldi: only eigenvalues near the origin are monitored (for mechanical systems, the
    low modes), which is what makes this usable for thousands of unknowns.
    """
    A = sp.csc_matrix(A)
    lu = spla.splu(A)
    k = min(n_eigs, A.shape[0] - 2)
    ncv = min(A.shape[0] - 1, max(4 * k, 40))  # room for clustered spectra (weakly coupled cells)
    try:
        lam = spla.eigs(spla.aslinearoperator(A), k=k, sigma=0.0, which="LM", ncv=ncv,
                        OPinv=spla.LinearOperator(A.shape, matvec=lu.solve, dtype=float),
                        return_eigenvectors=False, v0=np.ones(A.shape[0]), maxiter=20 * A.shape[0])
    except spla.ArpackNoConvergence as err:
        raise ConvergenceError(
            f"shift-invert Arnoldi found only {len(err.eigenvalues)} of the {k} eigenvalues "
            f"nearest 0 of the {A.shape[0]}-dimensional Jacobian; raise `dense_limit` above "
            "the system size to use a dense eigensolver"
        ) from None
    lam = lam[np.lexsort((-lam.imag, -lam.real))]
    psi_sn = determinant_sign(lu) * float(np.min(np.abs(lam)))
    iu = np.triu_indices(lam.size, k=1)
    psi_hb = signed_min(lam[iu[0]] + lam[iu[1]])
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
