r"""Dominant Floquet multipliers of a matrix-free monodromy, with a residual bound per multiplier.

The monodromy ``Phi'`` of a shooting orbit is applied exactly (:class:`~contcore_dynamics.period_tangent.PeriodTangent`)
and its eigenvalues of largest modulus are computed by ARPACK's implicitly restarted Arnoldi
method (``scipy.sparse.linalg.eigs`` on a ``LinearOperator``) in the *energy coordinates* of the
linear model,

.. math:: y = E z = \bigl(\Omega_m\, \Phi_m^{T} M x,\; \Phi_m^{T} M x'\bigr),
          \qquad \Omega_m = \operatorname{diag}(\omega_j),

``Phi_m`` the mass-normalised modes (:class:`~contcore_dynamics.krylov_shooting.LinearModes`), in
which ``|y|^2 = x^T K x + x'^T M x'`` is twice the linear energy. Newmark's average-acceleration
rule conserves that energy for the undamped linear model, so there the period map is an
orthogonal matrix, block-diagonal by modes; with modal damping and the nonlinear coupling it
stays close to normal for the lightly damped modes whose multipliers crowd the unit circle.
(The physical state ``(x, x')`` mixes displacements, rotations and velocities: the shell's
monodromy has condition number ``~1e10`` there.)

The bound. For a computed pair ``(mu, v)`` the residual ``rho = |E Phi' E^{-1} v - mu v| / |v|``
(Euclidean norm of the energy coordinates, computed by one extra exact product) is the
*backward error*: ``mu`` is an exact eigenvalue of ``E Phi' E^{-1} + Delta`` with
``|Delta|_2 = rho`` (``Delta = -r v^H / |v|^2``). The products themselves are exact only to
round-off, which the energy coordinates amplify by the ratio of the largest to the resonant
frequency (about ``1e-12`` on unit vectors for the 72-DOF shell panel, ``4e-12`` for the
shell); ``eta``, the largest linearity defect ``|A(v_i + w) - A w - A v_i|`` over the Ritz
vectors ``v_i`` and a random unit ``w`` (``k + 1`` more products), estimates it. One defect can
underestimate it (by up to 2x on the shell panel), so ``bound = rho + 2 eta`` is recorded as
the multiplier's bound: the estimate of its backward error for the exact operator (``eta`` is
1e-13 - 1e-11, far below any stability margin that matters).

What the bound means. By the Bauer-Fike theorem an eigenvalue of ``Phi'`` lies within
``kappa(X) bound`` of ``mu``, ``kappa(X)`` the condition number of the eigenvector matrix in
these coordinates, and to first order (Wilkinson) eigenvalue ``i`` lies within
``kappa_i bound``, ``kappa_i = |x_i| |y_i| / |y_i^H x_i|`` with its right and left
eigenvectors. ``kappa = 1`` for a normal matrix (the undamped linear model); the dense checks
measure the rest: on the full shell's middle sheet at 145.2, ``kappa_i`` is 1.00-1.12 for the
complex multipliers and 5.8 for the two real ones the nonlinear coupling makes (``kappa(X)``
12.8), and one of those real ones was once found at twice its bound from the dense
eigenvalue. So the bound is rigorous for the well-conditioned multipliers and within a small
factor for the others. ARPACK's convergence (all requested pairs with relative Ritz estimate
below ``tol``) is what makes the computed set the *dominant* one; a missed eigenvalue of
larger modulus is not excluded by any bound.

A stability decision uses only multipliers whose bound separates them from the unit circle:
:attr:`FloquetSpectrum.separated` and :attr:`FloquetSpectrum.n_unstable`.

Two eigen-solvers give the same :class:`FloquetSpectrum`: ARPACK, one product per Arnoldi
vector (:func:`dominant_multipliers`), and a thick-restarted block Arnoldi (Krylov-Schur)
method whose products act on blocks of vectors with one multi-column triangular solve per
time step, and which can stop each multiplier once its residual separates it from the unit
circle (:func:`block_dominant_multipliers`). Measured on the shell at 147.1 from the
eigenvectors at 147.0 (one BLAS thread, CPU): ARPACK 86 products, 6.5 s; the block method
with 16-column blocks and a 192-vector basis 216 product columns, 5.7 s, and with the
separation stop (0.1) 120 columns, 3.4 s. On a ring of multipliers (the 72-DOF panel at 20
steps) the block method needs more products than ARPACK (1280 against 596 at ``tol`` 1e-12):
each restart cycle raises the Krylov polynomial's degree by only ``(max_dim - kept) / block``.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla
from attrs import field, frozen

from contcore.arrays import readonly_complex, readonly_float
from contcore.errors import ProblemSpecError


@frozen(kw_only=True, eq=False)
class EnergyCoordinates:
    """``y = E z`` of the module docstring and its inverse, from a model's linear modes.

    Parameters
    ----------
    modes : (n, n) array
        Mass-normalised mode shapes (columns).
    mass_modes : (n, n) array
        ``(M Phi)^T = Phi^{-1}``.
    frequencies : (n,) array
        ``omega_j`` [rad/s] (positive).
    """

    modes: np.ndarray = field(converter=readonly_float)
    mass_modes: np.ndarray = field(converter=readonly_float)
    frequencies: np.ndarray = field(converter=readonly_float)

    @classmethod
    def of(cls, modes) -> "EnergyCoordinates":
        """From :class:`~contcore_dynamics.krylov_shooting.LinearModes` (``K`` positive definite)."""
        if np.min(modes.stiffness) <= 0:
            raise ProblemSpecError(
                f"energy coordinates need a positive definite stiffness; the smallest omega^2 is "
                f"{np.min(modes.stiffness):.3e} (a free-floating or unstable linear model)")
        return cls(modes=modes.modes, mass_modes=modes.mass_modes, frequencies=np.sqrt(modes.stiffness))

    def to_energy(self, z: np.ndarray) -> np.ndarray:
        """``E z`` for ``z = (x, x')`` of shape ``(2n,)`` or ``(2n, m)``."""
        n = self.frequencies.size
        w = self.frequencies if z.ndim == 1 else self.frequencies[:, None]
        return np.concatenate([w * (self.mass_modes @ z[:n]), self.mass_modes @ z[n:]])

    def from_energy(self, y: np.ndarray) -> np.ndarray:
        """``E^{-1} y``."""
        n = self.frequencies.size
        w = self.frequencies if y.ndim == 1 else self.frequencies[:, None]
        return np.concatenate([self.modes @ (y[:n] / w), self.modes @ y[n:]])


@frozen(kw_only=True, eq=False)
class FloquetSpectrum:
    """The dominant multipliers of one orbit and their bounds (module docstring).

    Parameters
    ----------
    multipliers : (k,) complex array
        By decreasing modulus.
    bounds : (k,) array
        ``rho_i + 2 eta``: the residual ``rho_i = |Phi' v_i - mu_i v_i| / |v_i|`` in energy
        coordinates plus the round-off ``eta`` of the products (module docstring).
    converged : bool
        Whether ARPACK converged every requested pair (if not, the pairs it has).
    n_products : int
        Exact monodromy products spent (Arnoldi and bounds).
    noise : float
        ``eta``, the operator's round-off estimate included in every bound.
    vectors : (2n, k) complex array or None
        The unit eigenvectors in energy coordinates.
    """

    multipliers: np.ndarray = field(converter=readonly_complex)
    bounds: np.ndarray = field(converter=readonly_float)
    converged: bool
    n_products: int
    noise: float = 0.0
    vectors: np.ndarray | None = None

    def start_block(self) -> np.ndarray | None:
        """Real start vectors for the next orbit's block method: the real and imaginary parts of
        the eigenvectors (``None`` without vectors)."""
        if self.vectors is None or not self.vectors.shape[1]:
            return None
        parts = np.column_stack([self.vectors.real, self.vectors.imag])
        return parts[:, np.linalg.norm(parts, axis=0) > 1e-12]

    def start_vector(self) -> np.ndarray | None:
        """A real start vector for the next orbit of a continuation: the sum of the unit
        eigenvectors' real and imaginary parts (``None`` without vectors)."""
        if self.vectors is None or not self.vectors.shape[1]:
            return None
        return np.sum(self.vectors.real + self.vectors.imag, axis=1)

    @property
    def margins(self) -> np.ndarray:
        """``||mu_i| - 1| - rho_i``: positive where the bound separates ``mu_i`` from the unit circle."""
        return np.abs(np.abs(self.multipliers) - 1.0) - self.bounds

    @property
    def separated(self) -> bool:
        """Whether ARPACK converged and every multiplier's bound separates it from the unit circle."""
        return bool(self.converged and np.all(self.margins > 0))

    @property
    def n_unstable(self) -> int:
        """Multipliers outside the unit circle by more than their bound."""
        return int(np.sum(np.abs(self.multipliers) - self.bounds > 1.0))


def dominant_multipliers(apply, coordinates: EnergyCoordinates, k: int = 12, *, ncv: int | None = None,
                         tol: float = 1e-10, maxiter: int = 100, v0: np.ndarray | None = None) -> FloquetSpectrum:
    r"""The ``k`` multipliers of largest modulus of the monodromy ``apply`` (module docstring).

    Parameters
    ----------
    apply : callable
        ``P -> Phi' P`` on physical states, ``P`` of shape ``(2n,)`` or ``(2n, m)`` (e.g.
        :meth:`~contcore_dynamics.period_tangent.PeriodTangent.apply`).
    coordinates : EnergyCoordinates
    k : int
        Multipliers wanted (complex pairs count twice; at most ``2n``): the ``k`` of largest
        modulus, and one more where the ``k``-th is complex and its conjugate would be cut off
        (:func:`whole_pairs`).
    ncv : int or None
        Arnoldi basis size (default ``max(3k, k + 20)``): a larger basis separates the
        clustered multipliers of lightly damped modes in fewer restarts. Where it would reach
        ``2n`` (or ``k >= 2n - 1``, which ARPACK refuses), the dense monodromy is formed from
        ``2n`` exact products and diagonalised instead, with the same bounds.
    tol : float
        ARPACK's relative accuracy of the Ritz values.
    maxiter : int
        Implicit restarts allowed.
    v0 : (2n,) array or None
        Start vector in energy coordinates (e.g. a combination of the last orbit's dominant
        eigenvectors along a continuation); default a fixed pseudo-random vector (seed 1), so
        that a run gives the same multipliers every time (ARPACK's own start is random).
    """
    size = 2 * coordinates.frequencies.size
    if int(k) < 1:
        raise ProblemSpecError(f"`k` = {k} must be at least 1")
    k = min(int(k), size)
    ncv = min(size, max(3 * k, k + 20) if ncv is None else int(ncv))
    count = [0]

    def operator(y):
        count[0] += y.shape[1] if y.ndim == 2 else 1
        y = np.asarray(y)
        if np.iscomplexobj(y):
            block = np.column_stack([y.real, y.imag]) if y.ndim == 1 else np.hstack([y.real, y.imag])
            image = coordinates.to_energy(apply(coordinates.from_energy(block)))
            half = image.shape[1] // 2
            out = image[:, :half] + 1j * image[:, half:]
            return out[:, 0] if y.ndim == 1 else out
        return coordinates.to_energy(apply(coordinates.from_energy(y)))

    if ncv >= size or k >= size - 1:
        # the Arnoldi basis would span the whole space: the dense monodromy costs no more
        mu, vectors = np.linalg.eig(operator(np.eye(size)))
        converged = True
    else:
        op = spla.LinearOperator((size, size), matvec=operator, matmat=operator, dtype=float)
        if v0 is None:
            v0 = np.random.default_rng(1).standard_normal(size)
        try:
            mu, vectors = spla.eigs(op, k=k, ncv=ncv, tol=tol, which="LM", maxiter=maxiter, v0=v0)
            converged = True
        except spla.ArpackNoConvergence as failure:
            mu, vectors, converged = failure.eigenvalues, failure.eigenvectors, False
    order = np.argsort(-np.abs(mu))[:k]
    mu, vectors = whole_pairs(mu[order], vectors[:, order])
    bounds, noise = np.zeros(mu.size), 0.0
    if mu.size:
        vectors = vectors / np.linalg.norm(vectors, axis=0)
        # linearity defect A(v + w) - A(w) - A(v) with a fixed random unit w: the round-off of
        # the products (a random w makes the three roundings independent); all 2k + 1 products
        # in one block (one multi-column solve per time step)
        w = np.random.default_rng(0).standard_normal(size)
        w /= np.linalg.norm(w)
        images = operator(np.column_stack([vectors, vectors + w[:, None], w]))
        m = mu.size
        image, shifted = images[:, :m], images[:, m:]
        defect = shifted[:, :-1] - shifted[:, -1:] - image
        noise = float(np.max(np.linalg.norm(defect, axis=0)))
        # one defect can underestimate the products' round-off (by up to 2x on the shell panel)
        bounds = np.linalg.norm(image - vectors * mu, axis=0) + 2.0 * noise
    return FloquetSpectrum(multipliers=mu, bounds=bounds, converged=converged, n_products=count[0],
                           noise=noise, vectors=vectors)


def block_dominant_multipliers(apply, coordinates: EnergyCoordinates, k: int = 12, *, block: int = 16,
                               max_dim: int | None = None, tol: float = 1e-10, separation: float = 0.0,
                               max_products: int = 2000, start: np.ndarray | None = None) -> FloquetSpectrum:
    r"""The ``k`` multipliers of largest modulus by a thick-restarted block Arnoldi method.

    The same operator, coordinates, bounds and result as :func:`dominant_multipliers`, but the
    monodromy is applied to blocks of ``block`` vectors, one multi-column triangular solve per
    time step (on the shell a 16-column block costs 5.3 single products: a third per column).

    The method (block Krylov-Schur, Stewart 2001, with blocks): an orthonormal basis ``Q``
    with its stored images ``A Q`` and a *pending* block ``P``, the orthonormalised part of
    the last images outside ``span Q`` (two passes of classical Gram-Schmidt), so that
    ``A Q = Q H + P B`` is a block Krylov decomposition. Each iteration applies ``A`` to
    ``P``, appends it to ``Q``, and takes the Ritz pairs of ``H = Q^T (A Q)``; a pair
    ``(mu, u = Q y)`` has the residual ``(A Q) y - mu u``, computed from the stored images
    (not from the decomposition, so lost orthogonality cannot make it look small). When
    ``Q`` would exceed ``max_dim`` columns it is restarted on the real Schur vectors of ``H``
    whose eigenvalues have the largest moduli (complex pairs kept whole): ``Q Z``, ``(A Q) Z``,
    and the pending block stays, which keeps the decomposition. Converged when each of the top
    ``k`` residuals is below ``tol |mu_i|`` or below ``separation ||mu_i| - 1|``: a stability
    decision needs a multiplier only to the accuracy that separates it from the unit circle,
    so far from a stability change a few blocks suffice, and the accuracy asked for rises to
    ``tol`` as a multiplier approaches the circle (where an event is located). The bounds are
    those of :func:`dominant_multipliers`:
    the residual of one more product of each Ritz vector, plus twice the round-off ``eta``,
    here the largest difference between that product and the same vector's image formed
    from the stored products (two roundings of one product).

    Parameters
    ----------
    apply, coordinates, k
        As :func:`dominant_multipliers`.
    block : int
        Columns per product (the start block may be wider).
    max_dim : int or None
        Largest basis before a restart (default ``max(6 block, 3 k + block)``).
    tol : float
        Relative residual of the Ritz pairs asked for.
    separation : float
        A pair is also converged when its residual is below ``separation`` times its
        multiplier's distance from the unit circle (0: only ``tol``; below 1, so that such a
        pair's bound still separates it).
    max_products : int
        Product columns allowed (a run that reaches it returns ``converged=False``).
    start : (2n, m) array or None
        Start vectors in energy coordinates (e.g. :meth:`FloquetSpectrum.start_block` of the
        last orbit); filled up to ``block`` columns with fixed pseudo-random ones (seed 1).
    """
    size = 2 * coordinates.frequencies.size
    if int(k) < 1:
        raise ProblemSpecError(f"`k` = {k} must be at least 1")
    if int(block) < 1:
        raise ProblemSpecError(f"`block` = {block} must be at least 1")
    if not 0.0 <= float(separation) < 1.0:
        raise ProblemSpecError(f"`separation` = {separation} must lie in [0, 1) (a fraction of the distance "
                               "from the unit circle)")
    k, block = min(int(k), size), min(int(block), size)
    max_dim = min(size, max(6 * block, 3 * k + block) if max_dim is None else int(max_dim))
    if max_dim < k + 2 * block and max_dim < size:
        raise ProblemSpecError(f"`max_dim` = {max_dim} must hold the k = {k} kept vectors and two blocks "
                               f"of {block} (at least {k + 2 * block})")
    rng = np.random.default_rng(1)
    count = [0]

    def operator(y):
        count[0] += y.shape[1]
        return coordinates.to_energy(apply(coordinates.from_energy(y)))

    Q, AQ = np.zeros((size, 0)), np.zeros((size, 0))
    first = rng.standard_normal((size, block))
    if start is not None:
        start = np.asarray(start, float).reshape(size, -1)
        first = np.column_stack([start, first[:, : max(0, block - start.shape[1])]])
    pending = _orthonormal_block(first, Q, rng)
    converged = False
    while True:
        images = operator(pending)
        Q, AQ = np.column_stack([Q, pending]), np.column_stack([AQ, images])
        H = Q.T @ AQ
        mu, Y = np.linalg.eig(H)
        top = np.argsort(-np.abs(mu))[:k]
        mu, Y = mu[top], Y[:, top]
        U = Q @ Y
        norms = np.linalg.norm(U, axis=0)
        residuals = np.linalg.norm(AQ @ Y - U * mu, axis=0) / norms
        if np.all(residuals <= np.maximum(tol * np.abs(mu), separation * np.abs(np.abs(mu) - 1.0))):
            converged = True
            break
        if count[0] >= max_products or Q.shape[1] >= size:
            break
        pending = _orthonormal_block(images, Q, rng)
        width = pending.shape[1]
        if Q.shape[1] + width > max_dim:
            # keep about half the basis (at least k and half a block), so that a cycle adds blocks
            keep = min(max(k + width // 2, max_dim // 2), max_dim - 2 * width)
            Z = _dominant_schur_vectors(H, max(keep, k))
            Q, AQ = Q @ Z, AQ @ Z
    mu, Y = whole_pairs(mu, Y)
    U = Q @ Y
    norms = np.linalg.norm(U, axis=0)
    U, images_stored = U / norms, (AQ @ Y) / norms
    block_u = np.column_stack([U.real, U.imag])
    image = operator(block_u)
    m = mu.size
    image = image[:, :m] + 1j * image[:, m:]
    noise = float(np.max(np.linalg.norm(image - images_stored, axis=0)))
    bounds = np.linalg.norm(image - U * mu, axis=0) + 2.0 * noise
    return FloquetSpectrum(multipliers=mu, bounds=bounds, converged=converged, n_products=count[0],
                           noise=noise, vectors=U)


def whole_pairs(mu: np.ndarray, vectors: np.ndarray) -> tuple:
    """``(mu, vectors)`` with the conjugate of the last multiplier appended where the cut at
    ``k`` by modulus split a complex pair (its conjugate and conjugate eigenvector are an exact
    eigenpair of the real monodromy, with the same residual).

    The bifurcation tests of cycles (:func:`contcore_model.cycle_stability.bifurcation_tests`)
    are real only on a set closed under conjugation: with one multiplier of a pair left out,
    ``NS = Re prod_{i<j} (mu_i mu_j - 1) / s`` changes sign wherever the phase of the pairs with
    that multiplier turns, with no pair near product 1 (the shell by shooting, issue 19: an NS
    reported at 145.79 on the saddle branch, 12 multipliers with a pair split at the 12th).
    """
    mu = np.asarray(mu, complex)
    if not mu.size:
        return mu, vectors
    last = mu[-1]
    if abs(last.imag) <= 1e-12 * abs(last) or np.any(np.abs(mu[:-1] - np.conj(last)) <= 1e-12 * abs(last)):
        return mu, vectors
    return np.append(mu, np.conj(last)), np.column_stack([vectors, np.conj(vectors[:, -1])])


def _orthonormal_block(W, Q, rng):
    """An orthonormal basis of ``W`` with ``span Q`` removed (two Gram-Schmidt passes); columns
    lost to rank deficiency (an invariant subspace found) are replaced by random ones."""
    W = np.array(W, float)
    for _ in range(2):
        W -= Q @ (Q.T @ W)
    basis, R = np.linalg.qr(W)
    scale = np.max(np.abs(np.diag(R)), initial=0.0)
    weak = np.abs(np.diag(R)) <= 1e-10 * max(scale, np.finfo(float).tiny)
    if np.any(weak):
        basis = basis[:, ~weak]
        fill = rng.standard_normal((W.shape[0], int(np.sum(weak))))
        for _ in range(2):
            fill -= Q @ (Q.T @ fill) + basis @ (basis.T @ fill)
        basis = np.column_stack([basis, np.linalg.qr(fill)[0]])
    return basis


def _dominant_schur_vectors(H, keep: int) -> np.ndarray:
    """Orthonormal real Schur vectors of ``H`` spanning its ``keep`` (or ``keep + 1``, to keep a
    complex pair whole) eigenvalues of largest modulus."""
    moduli = np.sort(np.abs(np.linalg.eigvals(H)))[::-1]
    keep = max(1, min(int(keep), moduli.size - 1))
    # the cut lies between two different moduli (a conjugate pair has one)
    while keep < moduli.size - 1 and moduli[keep - 1] - moduli[keep] <= 1e-14 * moduli[0]:
        keep += 1
    cut = 0.5 * (moduli[keep - 1] + moduli[keep])
    _, Z, kept = sla.schur(H, output="real", sort=lambda re, im: re * re + im * im > cut * cut)
    return Z[:, :kept]
