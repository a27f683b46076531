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
"""

from __future__ import annotations

import numpy as np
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
        Multipliers wanted (complex pairs count twice; ARPACK may return one more to keep a
        pair whole, and the extra one is dropped); at most ``2n``.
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
    mu, vectors = mu[order], vectors[:, order]
    bounds, noise = np.zeros(mu.size), 0.0
    if mu.size:
        vectors = vectors / np.linalg.norm(vectors, axis=0)
        image = operator(vectors)
        # linearity defect A(v + w) - A(w) - A(v) with a fixed random unit w: the round-off of
        # the products (a random w makes the three roundings independent)
        w = np.random.default_rng(0).standard_normal(size)
        w /= np.linalg.norm(w)
        shifted = operator(np.column_stack([vectors + w[:, None], w]))
        defect = shifted[:, :-1] - shifted[:, -1:] - image
        noise = float(np.max(np.linalg.norm(defect, axis=0)))
        # one defect can underestimate the products' round-off (by up to 2x on the shell panel)
        bounds = np.linalg.norm(image - vectors * mu, axis=0) + 2.0 * noise
    return FloquetSpectrum(multipliers=mu, bounds=bounds, converged=converged, n_products=count[0],
                           noise=noise, vectors=vectors)
