r"""Floquet exponents of a harmonic-balance orbit by Hill's method (spec harmonic_balance.md §2).

The quadratic Hill problem ``(lambda^2 Delta_2 + lambda Delta_1 + Delta_0) P = 0``
(:meth:`contcore_hb.balance.HarmonicBalance.hill_matrices`) is linearised in companion form
``[[0, I], [-Delta_0, -Delta_1]] Y = lambda [[I, 0], [0, Delta_2]] Y``, ``Y = (P, lambda P)``.
Of its ``2 n (2 H + 1)`` eigenvalues only ``2 n`` are Floquet exponents: the others are the
copies ``lambda + i k Omega`` (eigenvector ``P`` shifted by ``k`` harmonics) and truncation
artefacts.  Writing ``P`` in complex harmonics ``p_k`` (``k = -H..H``), the *centre* of an
eigenvector is ``kappa = sum k |p_k|^2 / sum |p_k|^2``; the physical representative of each
family is the copy whose eigenvector is centred on the zeroth harmonic, so

* **dense** (small ``n (2 H + 1)``): all eigenvalues, and the ``2 n`` of smallest ``|kappa|``
  are the exponents (symmetric sorting);
* **shift-invert** (large models): the ``k`` eigenvalues nearest the real shift ``sigma``
  (``scipy.sparse.linalg.eigs`` on ``(A - sigma B)^{-1} B``, one real sparse LU of the
  ``n (2 H + 1)`` matrix ``Delta_0 + sigma Delta_1 + sigma^2 Delta_2``), copies with
  the same multiplier reduced to the one of smallest ``|kappa|``.  Near resonance the exponents
  that can cross the imaginary axis are those of the resonant modes, whose representatives lie
  near ``0``; the others are not computed.

Multipliers are ``mu = exp(2 pi lambda / Omega)``.  Each exponent is classed by its
imaginary part reduced to the fundamental strip ``(-Omega/2, Omega/2]``: real (a crossing is a
fold, SN), ``Omega/2`` (PD) or complex (NS).  The residual
``|Q(lambda) P| / (|Delta_0 P| + |lambda| |Delta_1 P| + |lambda|^2 |Delta_2 P|)`` of each pair
is reported.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from attrs import field, frozen

from contcore.arrays import readonly
from contcore.errors import ConvergenceError

#: Largest Hill problem (``n (2 H + 1)`` unknowns) solved densely.
DENSE_LIMIT = 800


@frozen(kw_only=True, eq=False)
class HillExponents:
    """Floquet exponents of one orbit.

    Attributes
    ----------
    exponents : (k,) complex array
        Floquet exponents ``lambda`` (imaginary parts in the fundamental strip), by decreasing
        real part.
    multipliers : (k,) complex array
        ``exp(2 pi lambda / Omega)``, same order.
    residuals : (k,) array
        Relative residual of each eigenpair of the quadratic problem.
    centres : (k,) array
        ``kappa`` of each eigenvector.
    complete : bool
        Whether all ``2 n`` exponents were computed (dense) or only those near the shift.
    """

    exponents: np.ndarray = field(converter=lambda a: readonly(a, complex))
    multipliers: np.ndarray = field(converter=lambda a: readonly(a, complex))
    residuals: np.ndarray = field(converter=readonly)
    centres: np.ndarray = field(converter=readonly)
    complete: bool

    def count_unstable(self, tol: float = 1e-6) -> int:
        """Number of multipliers with ``|mu| > 1 + tol``."""
        return int(np.sum(np.abs(self.multipliers) > 1.0 + tol))


def harmonic_centres(vectors: np.ndarray, m: int, n: int) -> np.ndarray:
    """``kappa`` of each column of ``vectors`` (``(m n, k)`` real-basis coefficients, complex)."""
    P = vectors.reshape(m, n, -1)
    c, s = P[1::2], P[2::2]
    plus = 0.5 * (c - 1j * s)    # coefficient of e^{+i k tau}
    minus = 0.5 * (c + 1j * s)   # coefficient of e^{-i k tau}
    k = np.arange(1, (m - 1) // 2 + 1)[:, None]
    e_plus = np.sum(np.abs(plus) ** 2, axis=1)
    e_minus = np.sum(np.abs(minus) ** 2, axis=1)
    total = np.sum(np.abs(P[0]) ** 2, axis=0) + np.sum(e_plus + e_minus, axis=0)
    return np.sum(k * (e_plus - e_minus), axis=0) / total


def _reduce_to_strip(lam: np.ndarray, omega: float) -> np.ndarray:
    imag = (lam.imag + 0.5 * omega) % omega - 0.5 * omega
    return lam.real + 1j * imag


def _residuals(products, lam, vectors):
    """``|Q(lambda) p| / (|Delta_0 p| + |lambda| |Delta_1 p| + |lambda|^2 |Delta_2 p|)`` per pair.

    ``products(p)`` returns ``(Delta_0 p, Delta_1 p, Delta_2 p)``.
    """
    out = np.empty(lam.size)
    for i, (l, p) in enumerate(zip(lam, vectors.T)):
        d0, d1, d2 = products(p)
        scale = np.linalg.norm(d0) + abs(l) * np.linalg.norm(d1) + abs(l) ** 2 * np.linalg.norm(d2)
        out[i] = np.linalg.norm(d0 + l * d1 + l**2 * d2) / scale
    return out


def hill_exponents(delta2, delta1, delta0, omega: float, m: int, n: int, *, n_eigs: int = 12,
                   shift: float = 0.0, dense: bool | None = None) -> HillExponents:
    """Floquet exponents of the Hill problem (module docstring).

    Parameters
    ----------
    delta2, delta1, delta0 : sparse ``(m n, m n)``
        The Hill matrices.
    omega : float
        Forcing frequency (``2 pi / Omega`` is the period).
    m, n : int
        Coefficients per DOF (``2 H + 1``) and DOFs.
    n_eigs : int
        Shift-invert path: eigenvalues computed near ``shift``.
    shift : float
        Real shift of the shift-invert path.
    dense : bool or None
        Force the dense (``True``) or shift-invert (``False``) path; default dense up to
        :data:`DENSE_LIMIT` unknowns.
    """
    size = m * n
    if (size <= DENSE_LIMIT) if dense is None else dense:
        lam, vectors = _dense(delta2, delta1, delta0, size)
        complete = True
    else:
        q = sp.csc_matrix(delta0 + shift * delta1 + shift**2 * delta2)
        lu = spla.splu(q, permc_spec="COLAMD")
        shifted = sp.csr_array(delta1 + shift * delta2)
        lam, vectors = shift_invert(lu.solve, lambda y: shifted @ y, lambda y: delta2 @ y, size, n_eigs, shift)
        complete = False
    return exponents_from(lam, vectors, lambda p: (delta0 @ p, delta1 @ p, delta2 @ p), omega, m, n, complete)


def hill_exponents_matrix_free(linearisation, omega: float, m: int, n: int, *, n_eigs: int = 12,
                               shift: float = 0.0, rtol: float = 1e-8) -> HillExponents:
    """The exponents nearest ``shift`` from the products of a :class:`~contcore_hb.linearisation.Linearisation`.

    ``Q(shift)`` is inverted by preconditioned GMRES to ``rtol``; ``Delta_1``, ``Delta_2`` are
    applied as products.
    """
    shape = (m, n)

    def solve(r):
        return linearisation.solve(r.reshape(shape), shift, rtol=rtol).ravel()

    def shifted(p):
        return delta1(p) + shift * delta2(p)

    def delta1(p):
        return linearisation.hill_damping(p.reshape(shape)).ravel()

    def delta2(p):
        return linearisation.balance.mass_product(p.reshape(shape)).ravel()

    def products(p):
        if np.iscomplexobj(p):
            parts = [products(p.real), products(p.imag)]
            return tuple(a + 1j * b for a, b in zip(*parts))
        return linearisation.apply(p.reshape(shape)).ravel(), delta1(p), delta2(p)

    lam, vectors = shift_invert(solve, shifted, delta2, m * n, n_eigs, shift)
    return exponents_from(lam, vectors, products, omega, m, n, complete=False)


def exponents_from(lam, vectors, products, omega, m, n, complete, count=None) -> HillExponents:
    """The exponents among Hill eigenpairs ``(lam, vectors)`` (``(m n, k)``, harmonic-major).

    ``complete``: the ``count`` (default ``2 n``, a second-order system) of smallest
    ``|kappa|``; else one per family.  ``products(p)`` gives ``(Delta_0 p, Delta_1 p,
    Delta_2 p)`` for the residuals.
    """
    centres = harmonic_centres(vectors, m, n)
    if complete:
        keep = np.argsort(np.abs(centres), kind="stable")[: 2 * n if count is None else int(count)]
    else:
        keep = _one_per_family(lam, centres, omega)
    lam, vectors, centres = lam[keep], vectors[:, keep], centres[keep]
    residuals = _residuals(products, lam, vectors)
    lam = _reduce_to_strip(lam, omega)
    order = np.argsort(-lam.real, kind="stable")
    lam = lam[order]
    return HillExponents(exponents=lam, multipliers=np.exp(2 * np.pi * lam / omega),
                         residuals=residuals[order], centres=centres[order], complete=complete)


def _dense(delta2, delta1, delta0, size):
    zero, eye = np.zeros((size, size)), np.eye(size)
    a = np.block([[zero, eye], [-delta0.toarray(), -delta1.toarray()]])
    b = np.block([[eye, zero], [zero, delta2.toarray()]])
    lam, vectors = sla.eig(a, b)
    return lam, vectors[:size]


def shift_invert(solve, shifted, delta2, size, n_eigs, sigma, v0=None, full=False):
    """``n_eigs`` eigenvalues nearest ``sigma`` by Arnoldi on ``(A - sigma B)^{-1} B``.

    Returns the eigenvalues and the ``P`` halves of the eigenvectors (``full``: the whole
    companion vectors ``(P, lambda P)``).  ``v0`` (length ``2 size``) starts the Arnoldi
    iteration (default the normalised ones vector), e.g. from the eigenvectors of a nearby
    orbit.

    ``(A - sigma B) (y1, y2) = (b1, b2)`` reduces to
    ``Q(sigma) y1 = -(b2 + (Delta_1 + sigma Delta_2) b1)``, ``y2 = sigma y1 + b1``; ``solve``
    applies ``Q(sigma)^{-1}``, ``shifted`` the product with ``Delta_1 + sigma Delta_2``.
    """
    def apply(y):
        b1, b2 = y[:size], delta2(y[size:])
        y1 = -solve(b2 + shifted(b1))
        return np.concatenate([y1, sigma * y1 + b1])

    op = spla.LinearOperator((2 * size, 2 * size), matvec=apply, dtype=float)
    start = np.ones(2 * size) / np.sqrt(2 * size) if v0 is None else np.asarray(v0, float)
    try:
        theta, vectors = spla.eigs(op, k=min(n_eigs, 2 * size - 2), which="LM", v0=start)
    except spla.ArpackNoConvergence as exc:
        raise ConvergenceError(f"Hill's method: shift-invert Arnoldi found {len(exc.eigenvalues)} of "
                               f"{n_eigs} eigenvalues near sigma = {sigma:.4g} ({exc})") from None
    return sigma + 1.0 / theta, (vectors if full else vectors[:size])


def _one_per_family(lam, centres, omega, tol=1e-6):
    """Indices of one eigenvalue per family ``lambda + i k Omega``: the one of smallest ``|kappa|``."""
    mu = np.exp(2 * np.pi * lam / omega)
    keep = []
    for i in np.argsort(np.abs(centres), kind="stable"):
        if all(abs(mu[i] - mu[j]) > tol * (1 + abs(mu[i])) for j in keep):
            keep.append(i)
    return np.array(keep, dtype=np.int64)


def crossing_kinds(exponents: np.ndarray, omega: float, imag_tol: float = 1e-6) -> np.ndarray:
    """``"SN"``, ``"PD"`` or ``"NS"`` for each exponent (by its imaginary part in the strip)."""
    imag = np.abs(np.asarray(exponents).imag)
    kinds = np.full(imag.shape, "NS", dtype=object)
    kinds[imag <= imag_tol * omega] = "SN"
    kinds[imag >= (0.5 - imag_tol) * omega] = "PD"
    return kinds


def crossing_tests(exponents: np.ndarray, omega: float, imag_tol: float = 1e-6) -> dict:
    r"""Test values ``{SN, PD, NS}``: the largest ``Re lambda / Omega`` among exponents of each kind.

    A value changes sign where an exponent of that kind crosses the imaginary axis.  A kind
    without exponents gets ``-1`` (far on the stable side); its value then jumps where a real
    pair turns complex or back, which the classification discards (no exponent on the axis).
    """
    kinds = crossing_kinds(exponents, omega, imag_tol)
    out = {}
    for kind in ("PD", "SN", "NS"):
        sel = np.asarray(exponents)[kinds == kind]
        out[kind] = float(np.max(sel.real) / omega) if sel.size else -1.0
    return out
