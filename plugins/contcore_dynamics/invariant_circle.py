r"""Invariant circles of the stroboscopic map: quasi-periodic orbits (2-tori) of a forced system.

A quasi-periodic orbit of ``x' = f(t, x, p)`` with forcing period ``T = 2 pi / Omega`` lies on
an invariant 2-torus; its section ``t = 0 mod T`` is a closed curve invariant under the
period map ``P = phi_T``.  With the curve parametrised so that ``P`` acts on it as a rigid
rotation by the rotation number ``rho``,

.. math:: P(u(\theta)) = u(\theta + \rho), \qquad \theta \in [0, 2\pi),

the torus is the solution of a functional equation for ``u`` (a truncated real Fourier series)
and ``rho``.  This module solves it by Fourier collocation and Newton's method, the
full-system counterpart of COCO's ``Tor`` toolbox used by the paper (Appendix B):

* ``u(theta) = a_0 + sum_{k=1}^m (a_k cos k theta + b_k sin k theta)``, coefficients stored as
  the rows ``(a_0, a_1, b_1, ..., a_m, b_m)`` of a ``(2m+1, d)`` array;
* collocation at ``N = 2m + 1`` angles ``theta_j = 2 pi j / N``:
  ``R_j = P(u(theta_j)) - u(theta_j + rho) = 0`` (``N d`` equations);
* phase condition (the circle's parametrisation is fixed up to a shift of ``theta``): the
  correction is orthogonal to the tangent of the initial circle ``u_0``,
  ``g = sum_j (u(theta_j) - u_0(theta_j)) . u_0'(theta_j) / sum_j |u_0'(theta_j)|^2 = 0``;
* Newton on the ``N d + 1`` unknowns ``(c, rho)`` with the exact Jacobian
  ``dR_j / dc = Phi_j E(theta_j) - E(theta_j + rho)`` and ``dR_j / d rho = -u'(theta_j + rho)``,
  where ``Phi_j = D P(u(theta_j))`` is the monodromy of the ``j``-th shooting integration and
  ``E(theta)`` the Fourier basis row.

Unlike a simulation this converges to unstable tori as well as stable ones.  The maps are
:class:`StroboscopicMap` (all ``N`` points and their variational equations in one batched
``solve_ivp`` call of a vectorized field: fast) or :class:`ShootingMap` (one
:class:`~contcore_dynamics.shooting.OdeShooting` integration per point: the same numbers, for
fields that are not vectorized).
"""

from __future__ import annotations

import logging

import numpy as np
import scipy.sparse as sp
from attrs import field, frozen
from scipy.integrate import solve_ivp

from contcore.arrays import readonly_float
from contcore.errors import ConvergenceError, ProblemSpecError

logger = logging.getLogger(__name__)


def fourier_basis(theta, n_modes: int) -> np.ndarray:
    """Rows ``(1, cos theta, sin theta, ..., cos m theta, sin m theta)``, shape ``(len(theta), 2m+1)``."""
    theta = np.atleast_1d(np.asarray(theta, float))
    k = np.arange(1, n_modes + 1)
    out = np.empty((theta.size, 2 * n_modes + 1))
    out[:, 0] = 1.0
    out[:, 1::2] = np.cos(np.outer(theta, k))
    out[:, 2::2] = np.sin(np.outer(theta, k))
    return out


def fourier_basis_derivative(theta, n_modes: int) -> np.ndarray:
    """``d/dtheta`` of :func:`fourier_basis`: rows ``(0, -sin theta, cos theta, ..., m cos m theta)``."""
    theta = np.atleast_1d(np.asarray(theta, float))
    k = np.arange(1, n_modes + 1)
    out = np.zeros((theta.size, 2 * n_modes + 1))
    out[:, 1::2] = -k * np.sin(np.outer(theta, k))
    out[:, 2::2] = k * np.cos(np.outer(theta, k))
    return out


def collocation_angles(n_modes: int) -> np.ndarray:
    """The ``2m+1`` angles ``theta_j = 2 pi j / (2m+1)``."""
    n = 2 * n_modes + 1
    return 2 * np.pi * np.arange(n) / n


def fit_fourier(points, n_modes: int) -> np.ndarray:
    """Least-squares coefficients ``(2m+1, d)`` of ``points`` ``(d, K)`` sampled at ``theta_k = 2 pi k / K``.

    For ``K >= 2m+1`` uniform samples this is the truncated discrete Fourier series (exact
    interpolation when ``K = 2m+1``).
    """
    points = np.asarray(points, float)
    if points.ndim != 2 or points.shape[1] < 2 * n_modes + 1:
        raise ProblemSpecError(
            f"fit_fourier: `points` must be (d, K) with K >= 2m+1 = {2 * n_modes + 1} uniform samples of "
            f"the circle; got shape {points.shape}"
        )
    theta = 2 * np.pi * np.arange(points.shape[1]) / points.shape[1]
    coefficients, *_ = np.linalg.lstsq(fourier_basis(theta, n_modes), points.T, rcond=None)
    return coefficients


@frozen(kw_only=True, eq=False)
class InvariantCircle:
    """An invariant circle ``u(theta)`` of the period map with rotation number ``rho``.

    Parameters
    ----------
    coefficients : (2m+1, d) array
        Rows ``(a_0, a_1, b_1, ..., a_m, b_m)`` of ``u(theta) = a_0 + sum a_k cos k theta + b_k sin k theta``.
    rho : float
        Rotation number in radians per forcing period: ``P(u(theta)) = u(theta + rho)``.
    residual_history : tuple of float
        ``max_j |P(u(theta_j)) - u(theta_j + rho)|`` at each Newton iterate (the last one is
        the converged circle's).
    points : (d, 2m+1) array
        The Poincare points ``u(theta_j)`` at the collocation angles.
    Omega, eps : float or None
        Parameters of the map, if it carries them.
    """

    coefficients: np.ndarray = field(converter=readonly_float)
    rho: float
    residual_history: tuple = field(converter=tuple)
    points: np.ndarray = field(converter=readonly_float)
    Omega: float | None = None
    eps: float | None = None

    @property
    def n_modes(self) -> int:
        """``m``, the number of Fourier harmonics."""
        return (self.coefficients.shape[0] - 1) // 2

    @property
    def dim(self) -> int:
        """State dimension ``d``."""
        return self.coefficients.shape[1]

    @property
    def residual(self) -> float:
        """Final collocation residual (``max`` norm)."""
        return self.residual_history[-1]

    def __call__(self, theta) -> np.ndarray:
        """``u(theta)``, shape ``(d, len(theta))``."""
        return (fourier_basis(theta, self.n_modes) @ self.coefficients).T

    def derivative(self, theta) -> np.ndarray:
        """``u'(theta)``, shape ``(d, len(theta))``."""
        return (fourier_basis_derivative(theta, self.n_modes) @ self.coefficients).T

    def sample(self, n: int = 400) -> np.ndarray:
        """``u`` at ``n`` uniform angles (a closed curve without its repeated end), ``(d, n)``."""
        return self(2 * np.pi * np.arange(n) / n)

    def harmonic_amplitudes(self) -> np.ndarray:
        """``sqrt(|a_k|^2 + |b_k|^2)`` for ``k = 0..m`` (``|a_0|`` first): the spectrum's decay."""
        c = self.coefficients
        return np.concatenate([[np.linalg.norm(c[0])], np.hypot(np.linalg.norm(c[1::2], axis=1),
                                                                np.linalg.norm(c[2::2], axis=1))])


def _dense_jacobians(jac, d: int, k: int) -> np.ndarray:
    """A field's batched ``df/dx`` as a dense ``(d, d, k)`` array (sparse tuples are densified)."""
    if isinstance(jac, (tuple, list)):
        return np.stack([j.toarray() if sp.issparse(j) else np.asarray(j) for j in jac], axis=2)
    jac = jac.toarray() if sp.issparse(jac) else np.asarray(jac)
    if jac.shape == (d, d) and k == 1:
        return jac[:, :, None]
    if jac.shape != (d, d, k):
        raise ProblemSpecError(f"the field's `dfdx` returned shape {jac.shape} for {k} states; a vectorized "
                               f"field must return ({d}, {d}, {k}) (or use ShootingMap)")
    return jac


@frozen(kw_only=True, eq=False)
class StroboscopicMap:
    """The period-``2 pi / Omega`` map of a forced vector field with its derivative, batched.

    All ``k`` points and their variational equations ``Phi' = D_x f Phi`` are integrated in one
    ``solve_ivp`` call; the field must be vectorized (``f(t, x (d, k), p)`` returns
    ``(d, k)`` and ``dfdx`` ``(d, d, k)``), as ``MechanicalSystem.first_order_field()`` is.

    Parameters
    ----------
    field : VectorField
        Forced (``autonomous=False``) with a ``period_parameter``.
    p : (npar,) array
        Parameter values (``Omega`` among them).
    rtol, atol : float
        solve_ivp tolerances.
    method : str
        solve_ivp method.
    """

    field: object
    p: np.ndarray = field(converter=readonly_float)
    rtol: float = 1e-10
    atol: float = 1e-12
    method: str = "DOP853"

    def __attrs_post_init__(self):
        if self.field.autonomous or self.field.period_parameter is None:
            raise ProblemSpecError(f"StroboscopicMap: {self.field.name} must be forced with a `period_parameter`")
        if self.p.shape != (self.field.npar,):
            raise ProblemSpecError(
                f"StroboscopicMap: `p` has shape {self.p.shape}; {self.field.name} has parameters "
                f"{self.field.parameters}"
            )

    @property
    def Omega(self) -> float:
        """The forcing frequency."""
        return float(self.p[self.field.parameter_index(self.field.period_parameter)])

    @property
    def eps(self) -> float | None:
        """The forcing amplitude, if the field has a parameter ``eps``."""
        return float(self.p[self.field.parameters.index("eps")]) if "eps" in self.field.parameters else None

    @property
    def period(self) -> float:
        """``T = 2 pi / Omega``."""
        return 2 * np.pi / self.Omega

    def __call__(self, points):
        """``(P(points) (d, k), monodromies (k, d, d))`` for ``points`` of shape ``(d, k)``."""
        fld, p = self.field, self.p
        points = np.asarray(points, float)
        d, k = points.shape
        if d != fld.dim:
            raise ProblemSpecError(f"StroboscopicMap: points have {d} components; {fld.name} has dim {fld.dim}")

        def rhs(t, y):
            x = y[: d * k].reshape(d, k)
            phi = y[d * k :].reshape(d, d, k)
            jac = _dense_jacobians(fld.jacobian_x(x, p, t), d, k)
            return np.concatenate([np.asarray(fld.rhs(x, p, t)).reshape(d, k).ravel(),
                                   np.einsum("ijk,jlk->ilk", jac, phi).ravel()])

        y0 = np.concatenate([points.ravel(), np.repeat(np.eye(d)[:, :, None], k, axis=2).ravel()])
        sol = solve_ivp(rhs, (0.0, self.period), y0, method=self.method, rtol=self.rtol, atol=self.atol)
        if not sol.success:
            raise ConvergenceError(f"integrating {fld.name} over one forcing period failed: {sol.message}")
        end = sol.y[:, -1]
        return end[: d * k].reshape(d, k), np.moveaxis(end[d * k :].reshape(d, d, k), 2, 0)

    def flow(self, points, n_times: int = 64) -> np.ndarray:
        """States ``(d, k, n_times)`` of the orbits of ``points`` at ``n_times`` uniform times over ``[0, T]``.

        The union over a dense set of points of an invariant circle is the torus.
        """
        fld, p = self.field, self.p
        points = np.asarray(points, float)
        d, k = points.shape
        times = np.linspace(0.0, self.period, n_times)
        sol = solve_ivp(lambda t, y: np.asarray(fld.rhs(y.reshape(d, k), p, t)).reshape(d, k).ravel(),
                        (0.0, self.period), points.ravel(), t_eval=times, method=self.method,
                        rtol=self.rtol, atol=self.atol)
        if not sol.success:
            raise ConvergenceError(f"integrating {fld.name} over one forcing period failed: {sol.message}")
        return sol.y.reshape(d, k, n_times)


@frozen(kw_only=True, eq=False)
class ShootingMap:
    """The period map from :class:`~contcore_dynamics.shooting.OdeShooting`, one integration per point.

    ``OdeShooting(u, Omega, eps)`` returns ``(phi_T(u) - u, Phi(T) - I, ...)``; this map
    returns ``(phi_T(u_j), Phi_j(T))`` for each column ``u_j``.
    """

    shooting: object
    Omega: float
    eps: float

    @property
    def period(self) -> float:
        """``T = 2 pi / Omega``."""
        return 2 * np.pi / self.Omega

    def __call__(self, points):
        """``(P(points) (d, k), monodromies (k, d, d))``."""
        points = np.asarray(points, float)
        images, monodromies = [], []
        for u in points.T:
            r, jac, _ = self.shooting(u, self.Omega, self.eps)
            images.append(u + r)
            monodromies.append(jac + np.eye(u.size))
        return np.stack(images, axis=1), np.stack(monodromies)


def invariant_circle(period_map, guess, rho: float, *, n_modes: int | None = None, tol: float = 1e-8,
                     max_iter: int = 12) -> InvariantCircle:
    r"""Solve ``P(u(theta_j)) = u(theta_j + rho)`` + phase condition by Newton's method.

    Parameters
    ----------
    period_map : callable
        ``points (d, k) -> (P(points) (d, k), D P (k, d, d))``: :class:`StroboscopicMap` or
        :class:`ShootingMap`.
    guess : (d, K) array or InvariantCircle
        The initial circle: ``K >= 2m+1`` points at uniform angles ``2 pi k / K`` (e.g. the SSM
        prediction on the section), or a circle (a continuation neighbour), resampled to ``n_modes``.
    rho : float
        Initial rotation number (radians per forcing period); for a ROM limit cycle of period
        ``T_s`` it is ``2 pi T / T_s``.
    n_modes : int or None
        Harmonics ``m`` (default: those of a circle ``guess``; required for point guesses).
    tol : float
        Converged when ``max_j |R_j| <= tol * max_j |u(theta_j)|``.
    max_iter : int
        Newton iterations allowed.

    Raises
    ------
    ProblemSpecError
        For a guess of the wrong shape, too few samples or ``n_modes < 1``.
    ConvergenceError
        If Newton does not converge (``history`` holds the residuals).
    """
    if isinstance(guess, InvariantCircle):
        m = guess.n_modes if n_modes is None else int(n_modes)
        c0 = fit_fourier(guess.sample(max(2 * m + 1, 4 * guess.n_modes + 2)), m) if m != guess.n_modes \
            else np.array(guess.coefficients)
    else:
        if n_modes is None:
            raise ProblemSpecError("invariant_circle: give `n_modes` for a guess of sampled points")
        m = int(n_modes)
        guess = np.asarray(guess, float)
        if guess.ndim != 2:
            raise ProblemSpecError(
                f"invariant_circle: `guess` must be (d, K) points on the circle; got shape {guess.shape}")
        if m < 1:
            raise ProblemSpecError(f"invariant_circle: `n_modes` = {m} must be >= 1")
        c0 = fit_fourier(guess, m)
    if not np.isfinite(rho):
        raise ProblemSpecError(f"invariant_circle: `rho` = {rho} must be finite")
    n, d = c0.shape
    theta = collocation_angles(m)
    E = fourier_basis(theta, m)
    tangent0 = fourier_basis_derivative(theta, m) @ c0  # (N, d)
    phase_row = np.einsum("jl,ji->li", E, tangent0).ravel() / np.sum(tangent0**2)
    phase_ref = phase_row @ c0.ravel()
    eye = np.eye(d)
    c, rho = c0.copy(), float(rho)
    history = []
    for it in range(max_iter + 1):
        u = E @ c  # (N, d)
        images, monodromies = period_map(u.T)
        S = fourier_basis(theta + rho, m)
        R = images.T - S @ c  # (N, d)
        history.append(float(np.max(np.abs(R))))
        logger.debug("invariant circle iteration %d: |R| = %.3e, rho = %.12f", it, history[-1], rho)
        if not np.isfinite(history[-1]):
            break
        if history[-1] <= tol * np.max(np.abs(u)):
            return InvariantCircle(coefficients=c, rho=rho, residual_history=history, points=u.T,
                                   Omega=getattr(period_map, "Omega", None), eps=getattr(period_map, "eps", None))
        if it == max_iter:
            break
        jac_c = (np.einsum("jl,jik->jilk", E, monodromies) - np.einsum("jl,ik->jilk", S, eye)).reshape(n * d, n * d)
        jac_rho = -(fourier_basis_derivative(theta + rho, m) @ c).ravel()
        J = np.zeros((n * d + 1, n * d + 1))
        J[: n * d, : n * d] = jac_c
        J[: n * d, -1] = jac_rho
        J[-1, : n * d] = phase_row
        F = np.concatenate([R.ravel(), [phase_row @ c.ravel() - phase_ref]])
        try:
            step = np.linalg.solve(J, -F)
        except np.linalg.LinAlgError:
            break
        c = c + step[:-1].reshape(n, d)
        rho += step[-1]
    raise ConvergenceError(
        f"invariant circle (m = {m}) did not converge in {max_iter} Newton iterations (residuals "
        f"{', '.join(f'{h:.2e}' for h in history)}); start closer (a better predicted torus or a "
        "continuation neighbour), or check that rho is not near a resonance",
        history=tuple(history),
    )


def invariance_error(period_map, circle: InvariantCircle, n_test: int | None = None) -> float:
    """``max |P(u(theta)) - u(theta + rho)|`` at angles between the collocation angles.

    The collocation residual vanishes by construction; off the grid this measures the error of
    the truncated Fourier series (it falls with ``m`` like the circle's spectrum).
    """
    n = 2 * circle.n_modes + 1 if n_test is None else int(n_test)
    theta = 2 * np.pi * (np.arange(n) + 0.5) / n
    images, _ = period_map(circle(theta))
    return float(np.max(np.abs(images - circle(theta + circle.rho))))
