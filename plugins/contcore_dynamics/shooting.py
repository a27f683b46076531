r"""Shooting for forced periodic orbits at fixed ``(Omega, eps)``.

The orbit's initial state ``u = x(0)`` solves

.. math:: r(u; \Omega, \varepsilon) = \phi_T(u) - u = 0, \qquad T = 2\pi / \Omega,

by Newton's method with ``dr/du = Phi(T) - I``; the monodromy matrix ``Phi(T)`` gives the
Floquet multipliers. Two flows are provided, both exposing the residual/Jacobian triple
``(u, Omega, eps) -> (r, dr/du, dr/dOmega)`` that a continuation problem can use:

* :class:`OdeShooting` -- a forced :class:`VectorField` (small systems, e.g.
  :func:`contcore_dynamics.first_order.first_order_field`) integrated by solve_ivp with its
  variational equations ``Phi' = D_x f Phi``, ``S' = D_x f S + d_Omega f``, and
  ``dr/dOmega = S(T) + f(T, x(T)) dT/dOmega``;
* :class:`StructuralShooting` -- a :class:`MechanicalSystem` with a fixed number of
  generalized-alpha / Newmark steps per period; the derivatives are those of the discrete map
  (:func:`contcore_dynamics.structural_integration.integrate_with_sensitivities`), and since
  the forcing phases per step do not depend on ``Omega``, ``dr/dOmega = d phi / dh * (-h / Omega)``.
"""

from __future__ import annotations

import logging

import numpy as np
from attrs import field, frozen
from scipy.integrate import solve_ivp

from contcore.arrays import readonly
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_dynamics.implicit_schemes import ImplicitScheme, generalized_alpha
from contcore_dynamics.structural_integration import NewtonSettings, integrate_with_sensitivities

logger = logging.getLogger(__name__)


@frozen(kw_only=True, eq=False)
class OdeShooting:
    """Residual of the period-``2 pi / Omega`` map of a forced vector field.

    Parameters
    ----------
    field : VectorField
        Non-autonomous, with ``period_parameter`` (``Omega``) and a forcing-amplitude parameter.
    p : (npar,) array
        Values of all parameters; ``Omega`` and ``eps`` are overwritten at each call.
    amplitude_parameter : str
        Name of ``eps`` among the field's parameters.
    rtol, atol : float
        solve_ivp tolerances of the variational integration.
    method : str
        solve_ivp method.
    """

    field: object
    p: np.ndarray = field(converter=lambda a: readonly(np.asarray(a, float)))
    amplitude_parameter: str = "eps"
    rtol: float = 1e-10
    atol: float = 1e-12
    method: str = "DOP853"

    def __attrs_post_init__(self):
        if self.field.autonomous or self.field.period_parameter is None:
            raise ProblemSpecError(
                f"OdeShooting: {self.field.name} must be forced (autonomous=False) with a "
                "`period_parameter`; autonomous cycles need a phase condition (contcore_po)"
            )
        self.field.parameter_index(self.amplitude_parameter)
        if self.p.shape != (self.field.npar,):
            raise ProblemSpecError(
                f"OdeShooting: `p` has shape {self.p.shape}; {self.field.name} has parameters "
                f"{self.field.parameters}"
            )

    def parameters(self, Omega, eps) -> np.ndarray:
        """The full parameter vector at ``(Omega, eps)``."""
        p = self.p.copy()
        p[self.field.parameter_index(self.field.period_parameter)] = Omega
        p[self.field.parameter_index(self.amplitude_parameter)] = eps
        return p

    def __call__(self, u, Omega, eps):
        """``(r, dr/du, dr/dOmega)`` at ``(u, Omega, eps)``."""
        fld = self.field
        n = fld.dim
        p = self.parameters(Omega, eps)
        k_omega = fld.parameter_index(fld.period_parameter)
        period = 2 * np.pi / Omega

        def rhs(t, y):
            x = y[:n]
            jac = fld.jacobian_x(x, p, t)
            phi = y[n : n + n * n].reshape(n, n)
            s = y[n + n * n :]
            ds = jac @ s + fld.jacobian_p(x, p, t)[:, k_omega]
            return np.concatenate([fld.rhs(x, p, t), (jac @ phi).ravel(), ds])

        y0 = np.concatenate([np.asarray(u, float), np.eye(n).ravel(), np.zeros(n)])
        sol = solve_ivp(rhs, (0.0, period), y0, method=self.method, rtol=self.rtol, atol=self.atol)
        if not sol.success:
            raise ConvergenceError(
                f"integrating {fld.name} over one period failed: {sol.message}; the shooting "
                "guess may be far from a bounded orbit"
            )
        end = sol.y[:, -1]
        x_end = end[:n]
        monodromy = end[n : n + n * n].reshape(n, n)
        d_omega = end[n + n * n :] + fld.rhs(x_end, p, period) * (-period / Omega)
        return x_end - np.asarray(u, float), monodromy - np.eye(n), d_omega


@frozen(kw_only=True, eq=False)
class StructuralShooting:
    """Residual of the discrete period map of a finite-element system.

    Each period starts with the acceleration consistent with the equation of motion. A long
    Newmark run meets that at every step, so its stroboscopic points repeat the shooting
    orbit exactly; a generalized-alpha run carries ``a_N`` (which satisfies the
    alpha-weighted balance only) into the next period, and its stroboscopic points settle
    ``O(h^2)`` away from this orbit. Both are ``O(h^2)`` approximations of the true orbit.

    Parameters
    ----------
    system : MechanicalSystem
        Sparse or dense model; ``u = (x(0), x'(0))`` of length ``2 n``.
    steps_per_period : int
        Fixed steps per forcing period (the paper's shell reference used Newmark with 200).
    scheme : ImplicitScheme or None
        Default generalized-alpha with ``rho_inf = 0.9``.
    newton : NewtonSettings
        Per-step iteration settings.
    """

    system: object
    steps_per_period: int = 200
    scheme: ImplicitScheme | None = None
    newton: NewtonSettings = NewtonSettings()

    def __call__(self, u, Omega, eps):
        """``(r, dr/du, dr/dOmega)`` at ``(u, Omega, eps)``."""
        n = self.system.n
        u = np.asarray(u, float)
        if u.shape != (2 * n,):
            raise ProblemSpecError(f"`u` has shape {u.shape}; expected (x, x') of shape ({2 * n},)")
        flow = integrate_with_sensitivities(
            self.system, u[:n], u[n:], Omega=Omega, steps_per_period=self.steps_per_period,
            eps=eps, scheme=generalized_alpha(0.9) if self.scheme is None else self.scheme,
            newton=self.newton,
        )
        return (flow.final - u, flow.jacobian - np.eye(2 * n),
                flow.step_derivative * (-flow.h / Omega))


@frozen(kw_only=True, eq=False)
class PeriodicOrbit:
    """A forced periodic orbit found by shooting.

    Parameters
    ----------
    u : (dim,) array
        State at ``t = 0`` (forcing phase 0), on the orbit.
    Omega, eps : float
        Forcing frequency and amplitude.
    monodromy : (dim, dim) array
        ``Phi(T)``.
    multipliers : (dim,) complex array
        Floquet multipliers, by decreasing modulus.
    residual_history : tuple of float
        ``max |r|`` at each Newton iterate.
    """

    u: np.ndarray = field(converter=readonly)
    Omega: float
    eps: float
    monodromy: np.ndarray = field(converter=readonly)
    multipliers: np.ndarray = field(converter=readonly)
    residual_history: tuple = field(converter=tuple)

    @property
    def period(self) -> float:
        """``T = 2 pi / Omega``."""
        return 2 * np.pi / self.Omega

    @property
    def stable(self) -> bool:
        """Whether every multiplier lies strictly inside the unit circle."""
        return bool(np.max(np.abs(self.multipliers)) < 1.0)


def shoot(residual, u0, Omega: float, eps: float, *, tol: float = 1e-10,
          max_iter: int = 20) -> PeriodicOrbit:
    """Newton's method on ``r(u; Omega, eps) = 0``.

    Parameters
    ----------
    residual : callable
        ``(u, Omega, eps) -> (r, dr/du, dr/dOmega)``, e.g. :class:`OdeShooting` or
        :class:`StructuralShooting`.
    u0 : (dim,) array
        Initial guess of the state at forcing phase 0.
    Omega, eps : float
        Fixed forcing frequency and amplitude.
    tol : float
        Converged when ``max|du| <= tol * (1 + max|u|)``.
    max_iter : int
        Newton iterations allowed.

    Raises
    ------
    ConvergenceError
        With the residual history, if Newton does not converge.
    """
    u = np.array(u0, dtype=float)
    history = []
    for it in range(max_iter):
        r, jac, _ = residual(u, Omega, eps)
        history.append(float(np.max(np.abs(r))))
        du = np.linalg.solve(jac, -r)
        u = u + du
        logger.debug("shooting iteration %d: |r| = %.3e, |du| = %.3e", it, history[-1], np.max(np.abs(du)))
        if np.max(np.abs(du)) <= tol * (1 + np.max(np.abs(u))):
            r, jac, _ = residual(u, Omega, eps)
            history.append(float(np.max(np.abs(r))))
            monodromy = jac + np.eye(u.size)
            mu = np.linalg.eigvals(monodromy)
            return PeriodicOrbit(u=u, Omega=float(Omega), eps=float(eps), monodromy=monodromy,
                                 multipliers=mu[np.argsort(-np.abs(mu))], residual_history=history)
    raise ConvergenceError(
        f"shooting at Omega = {Omega}, eps = {eps} did not converge in {max_iter} iterations "
        f"(last |r| = {history[-1]:.3e}); start closer, e.g. from a long simulation or a "
        "continuation neighbour",
        history=tuple(history),
    )
