r"""One-step implicit schemes for ``M a + C v + K x + f(x, v) = F(t)``: Newmark and
generalized-alpha (Chung and Hulbert, J. Appl. Mech. 60, 1993).

With step ``h`` and the acceleration ``a_{n+1}`` as unknown,

.. math::

    x_{n+1} &= x_n + h v_n + h^2 \bigl((\tfrac12 - \beta) a_n + \beta a_{n+1}\bigr), \\
    v_{n+1} &= v_n + h \bigl((1 - \gamma) a_n + \gamma a_{n+1}\bigr), \\
    0 &= (1 - \alpha_m) M a_{n+1} + \alpha_m M a_n
         + (1 - \alpha_f) g_{n+1} + \alpha_f g_n,
    \qquad g = C v + K x + f(x, v) - F(t),

i.e. the balance holds at the intermediate points ``n + 1 - alpha_m`` (inertia) and
``n + 1 - alpha_f`` (internal and external forces, interpolated between the end points as
in Erlicher, Bonaventura and Bursi, Comput. Mech. 28, 2002, which keeps second order for
nonlinear forces). ``alpha_m = alpha_f = 0`` is Newmark's method.

:class:`ImplicitScheme` evaluates these updates, the balance residual and its tangent in
``a_{n+1}``; every marcher of this package (:mod:`contcore_dynamics.structural_integration`,
:mod:`contcore_dynamics.period_map`) builds its step from them, so there is one copy of the
step equations.
"""

from __future__ import annotations

from attrs import frozen

from contcore.errors import ProblemSpecError


@frozen(kw_only=True)
class ImplicitScheme:
    """Coefficients of a Newmark-family scheme (see the module docstring).

    Parameters
    ----------
    alpha_m, alpha_f : float
        Weights of the previous step in the inertia and in the force balance.
    beta, gamma : float
        Newmark coefficients of the displacement and velocity updates.
    name : str
        Label recorded in results.
    """

    alpha_m: float
    alpha_f: float
    beta: float
    gamma: float
    name: str

    @property
    def second_order(self) -> bool:
        """Whether ``gamma = 1/2 - alpha_m + alpha_f`` (the second-order condition)."""
        return abs(self.gamma - (0.5 - self.alpha_m + self.alpha_f)) < 1e-14

    def predict(self, x, v, a, h: float):
        """``(x_p, v_p)``: the parts of ``x_{n+1}, v_{n+1}`` known before ``a_{n+1}``."""
        return x + h * v + h * h * (0.5 - self.beta) * a, v + h * (1 - self.gamma) * a

    def correct(self, xp, vp, a1, h: float):
        """``(x_{n+1}, v_{n+1})`` of the predictor ``(x_p, v_p)`` and an iterate ``a_{n+1}``."""
        return xp + h * h * self.beta * a1, vp + h * self.gamma * a1

    def history(self, inertia, g):
        """``alpha_m M a_n + alpha_f g_n`` from ``inertia = M a_n``: the old step's share of the balance."""
        return self.alpha_m * inertia + self.alpha_f * g

    def residual(self, inertia, history, g1):
        """The balance ``(1 - alpha_m) M a_{n+1} + history + (1 - alpha_f) g_{n+1}``.

        ``inertia = M a_{n+1}``, ``history`` from :meth:`history`, ``g1 = C v + K x + f - F``
        at step ``n + 1``.
        """
        return (1 - self.alpha_m) * inertia + history + (1 - self.alpha_f) * g1

    def tangent(self, M, C, K, h: float):
        """``d residual / d a_{n+1} = (1 - alpha_m) M + (1 - alpha_f)(h gamma C + h^2 beta K)``.

        ``C`` and ``K`` are the tangent damping and stiffness ``C + f_v``, ``K + f_x``.
        """
        return (1 - self.alpha_m) * M + (1 - self.alpha_f) * (h * self.gamma * C + h * h * self.beta * K)


def generalized_alpha(rho_inf: float = 0.9) -> ImplicitScheme:
    r"""Chung-Hulbert generalized-alpha with spectral radius ``rho_inf`` at infinite frequency.

    .. math::

        \alpha_m = \frac{2\rho_\infty - 1}{\rho_\infty + 1}, \quad
        \alpha_f = \frac{\rho_\infty}{\rho_\infty + 1}, \quad
        \gamma = \tfrac12 - \alpha_m + \alpha_f, \quad
        \beta = \tfrac14 (1 - \alpha_m + \alpha_f)^2 .

    Second order, unconditionally stable for linear problems, and ``rho_inf = 1`` gives the
    trapezoidal rule (no numerical dissipation); smaller ``rho_inf`` damps high frequencies.

    Parameters
    ----------
    rho_inf : float
        In ``[0, 1]``.
    """
    if not 0.0 <= rho_inf <= 1.0:
        raise ProblemSpecError(f"`rho_inf` = {rho_inf} must lie in [0, 1]")
    alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    alpha_f = rho_inf / (rho_inf + 1.0)
    return ImplicitScheme(
        alpha_m=alpha_m,
        alpha_f=alpha_f,
        gamma=0.5 - alpha_m + alpha_f,
        beta=0.25 * (1.0 - alpha_m + alpha_f) ** 2,
        name=f"generalized-alpha(rho_inf={rho_inf:g})",
    )


def newmark(beta: float = 0.25, gamma: float = 0.5) -> ImplicitScheme:
    """Newmark's method; the default (1/4, 1/2) is the average-acceleration rule.

    Parameters
    ----------
    beta, gamma : float
        ``gamma = 1/2`` for second order; ``2 beta >= gamma >= 1/2`` for unconditional
        stability of linear problems.
    """
    if not (beta > 0 and gamma >= 0.5):
        raise ProblemSpecError(
            f"Newmark `beta` = {beta} must be > 0 and `gamma` = {gamma} >= 1/2 (implicit, stable)"
        )
    return ImplicitScheme(alpha_m=0.0, alpha_f=0.0, beta=beta, gamma=gamma,
                          name=f"Newmark(beta={beta:g}, gamma={gamma:g})")
