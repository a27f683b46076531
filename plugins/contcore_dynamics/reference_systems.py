r"""Classical systems with published dynamics, as picklable fields and maps.

They are the independent references of the tests and benchmarks and small examples for
users: every callable is a module-level function or a method of a frozen attrs class, so a
field built here can be sent to a process pool or a dask cluster.

* :func:`lorenz` -- ``x' = sigma (y - x)``, ``y' = x (rho - z) - y``, ``z' = x y - beta z``;
  at (10, 28, 8/3) the maximum Lyapunov exponent is about 0.906 (Sprott, *Chaos and
  Time-Series Analysis*, 2003, table).
* :func:`henon` -- ``(x, y) -> (1 - a x^2 + y, b x)``; at (1.4, 0.3) the exponents are
  about 0.419 and -1.623 (Sprott 2003).
* :func:`rossler` -- ``x' = -y - z``, ``y' = x + a y``, ``z' = b + z (x - c)``; with
  ``a = b = 0.2`` the attractor is a period-1, -2, -4 cycle at ``c = 2.5, 3.5, 4`` and chaotic
  at ``c = 5.7`` (Rossler 1976; Strogatz, *Nonlinear Dynamics and Chaos*, Sect. 12.3).
* :func:`van_der_pol` -- a stable limit cycle (exponents 0 and negative).
* :func:`duffing` -- ``x'' + c x' + k x + alpha x^3 = F cos(Omega t)``, forced; coexisting
  periodic orbits (hysteresis) on the bent resonance peak.
* :func:`stuart_landau_pair` -- two uncoupled Hopf normal forms: a stable 2-torus with
  frequencies ``omega1``, ``omega2`` (exponents 0, 0 and negative).
* :func:`one_to_two_normal_form` -- the Cartesian ROM of a 1:2 internal resonance, spec
  ssm.md section 4.3, with the order-2 and order-3 coefficients of section 4.2.
"""

from __future__ import annotations

import numpy as np
from attrs import frozen

from contcore_dynamics.discrete_map import DiscreteMap
from contcore_model.vector_field import VectorField


def _lorenz_f(x, p):
    sigma, rho, beta = p[0], p[1], p[2]
    return np.stack([sigma * (x[1] - x[0]), x[0] * (rho - x[2]) - x[1], x[0] * x[1] - beta * x[2]])


def _lorenz_dfdx(x, p):
    sigma, rho, beta = p[0], p[1], p[2]
    one = np.ones_like(x[0])
    zero = np.zeros_like(x[0])
    return np.array(
        [
            [-sigma * one, sigma * one, zero],
            [rho - x[2], -one, -x[0]],
            [x[1], x[0], -beta * one],
        ]
    )


def lorenz() -> VectorField:
    """The Lorenz system, parameters ``(sigma, rho, beta)``."""
    return VectorField(
        dim=3, parameters=("sigma", "rho", "beta"), f=_lorenz_f, dfdx=_lorenz_dfdx,
        state_names=("x", "y", "z"), name="Lorenz",
    )


def _henon_g(x, p):
    return np.array([1.0 - p[0] * x[0] ** 2 + x[1], p[1] * x[0]])


def _henon_dgdx(x, p):
    return np.array([[-2.0 * p[0] * x[0], 1.0], [p[1], 0.0]])


def henon() -> DiscreteMap:
    """The Henon map, parameters ``(a, b)``."""
    return DiscreteMap(dim=2, parameters=("a", "b"), g=_henon_g, dgdx=_henon_dgdx, name="Henon")


def _rossler_f(x, p):
    a, b, c = p[0], p[1], p[2]
    return np.stack([-x[1] - x[2], x[0] + a * x[1], b + x[2] * (x[0] - c)])


def _rossler_dfdx(x, p):
    a, c = p[0], p[2]
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, -one, -one], [one, a * one, zero], [x[2], zero, x[0] - c]])


def rossler() -> VectorField:
    """The Rossler system, parameters ``(a, b, c)``."""
    return VectorField(
        dim=3, parameters=("a", "b", "c"), f=_rossler_f, dfdx=_rossler_dfdx,
        state_names=("x", "y", "z"), name="Rossler",
    )


def _vdp_f(x, p):
    mu = p[0]
    return np.stack([x[1], mu * (1 - x[0] ** 2) * x[1] - x[0]])


def _vdp_dfdx(x, p):
    mu = p[0]
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, one], [-2 * mu * x[0] * x[1] - one, mu * (1 - x[0] ** 2)]])


def van_der_pol() -> VectorField:
    """``x'' - mu (1 - x^2) x' + x = 0`` in first-order form, parameter ``mu``."""
    return VectorField(
        dim=2, parameters=("mu",), f=_vdp_f, dfdx=_vdp_dfdx, state_names=("x", "v"),
        name="van der Pol",
    )


def _duffing_f(t, x, p):
    c, k, alpha, omega, force = p[0], p[1], p[2], p[3], p[4]
    return np.stack([x[1], force * np.cos(omega * t) - c * x[1] - k * x[0] - alpha * x[0] ** 3])


def _duffing_dfdx(t, x, p):
    c, k, alpha = p[0], p[1], p[2]
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, one], [-k - 3 * alpha * x[0] ** 2, -c * one]])


def duffing() -> VectorField:
    """The forced Duffing oscillator, parameters ``(c, k, alpha, Omega, F)``."""
    return VectorField(
        dim=2, parameters=("c", "k", "alpha", "Omega", "F"), f=_duffing_f, dfdx=_duffing_dfdx,
        autonomous=False, period_parameter="Omega", state_names=("x", "v"), name="Duffing",
    )


def _stuart_landau_block(x, y, omega):
    r2 = x**2 + y**2
    return (1 - r2) * x - omega * y, (1 - r2) * y + omega * x


def _stuart_landau_jac(x, y, omega):
    r2 = x**2 + y**2
    return np.array([[1 - r2 - 2 * x**2, -2 * x * y - omega], [-2 * x * y + omega, 1 - r2 - 2 * y**2]])


def _pair_f(x, p):
    a = _stuart_landau_block(x[0], x[1], p[0])
    b = _stuart_landau_block(x[2], x[3], p[1])
    return np.stack([a[0], a[1], b[0], b[1]])


def _pair_dfdx(x, p):
    shape = (4, 4) + np.shape(x[0])
    jac = np.zeros(shape)
    jac[:2, :2] = _stuart_landau_jac(x[0], x[1], p[0])
    jac[2:, 2:] = _stuart_landau_jac(x[2], x[3], p[1])
    return jac


def stuart_landau_pair() -> VectorField:
    r"""Two uncoupled ``z' = (1 + i omega - |z|^2) z``: the stable torus ``|z_1| = |z_2| = 1``."""
    return VectorField(
        dim=4, parameters=("omega1", "omega2"), f=_pair_f, dfdx=_pair_dfdx,
        state_names=("x1", "y1", "x2", "y2"), name="Stuart-Landau pair",
    )


@frozen(kw_only=True)
class OneToTwoNormalForm:
    r"""Cartesian 1:2 resonant ROM (spec ssm.md 4.3), ``z_i = x_i + i y_i``.

    .. math::

        \dot z_1 &= (\lambda_1 - i\Omega) z_1 + \gamma_1 \bar z_1 z_2 + \gamma_2 z_1^2 \bar z_1
                    + \gamma_3 z_1 z_2 \bar z_2 + \varepsilon r, \\
        \dot z_2 &= (\lambda_2 - 2i\Omega) z_2 + \gamma_4 z_1^2 + \gamma_5 z_1 \bar z_1 z_2
                    + \gamma_6 z_2^2 \bar z_2,

    state ``(x1, y1, x2, y2)``, parameters ``(Omega, eps)``. Defaults: the order-2 ROM of
    the two-DOF oscillator of the paper (eq. (10), c1 = 0.005, c2 = 0.01, b1 = b2 = 1), spec
    ssm.md section 9.
    """

    lambda1: complex = -0.0025 + 0.99999688j
    lambda2: complex = -0.005 + 1.99999375j
    gamma: tuple = (0.2236075j, 0.0, 0.0, 0.2795094j, 0.0, 0.0)
    r: complex = -0.3535545j

    def _split(self, x, p):
        z1, z2 = x[0] + 1j * x[1], x[2] + 1j * x[3]
        return z1, z2, p[0], p[1]

    def rhs(self, x, p):
        """``(x1', y1', x2', y2')``."""
        z1, z2, omega, eps = self._split(np.asarray(x, float), np.asarray(p, float))
        g1, g2, g3, g4, g5, g6 = self.gamma
        dz1 = (self.lambda1 - 1j * omega) * z1 + g1 * np.conj(z1) * z2 + g2 * z1 * z1 * np.conj(z1)
        dz1 = dz1 + g3 * z1 * z2 * np.conj(z2) + eps * self.r
        dz2 = (self.lambda2 - 2j * omega) * z2 + g4 * z1 * z1 + g5 * z1 * np.conj(z1) * z2
        dz2 = dz2 + g6 * z2 * z2 * np.conj(z2)
        return np.stack([dz1.real, dz1.imag, dz2.real, dz2.imag])

    def jacobian_state(self, x, p):
        r"""Real 4x4 Jacobian from :math:`\partial_{x_k} = \partial_z + \partial_{\bar z}`,
        :math:`\partial_{y_k} = i(\partial_z - \partial_{\bar z})`."""
        z1, z2, omega, _ = self._split(np.asarray(x, float), np.asarray(p, float))
        c1, c2 = np.conj(z1), np.conj(z2)
        g1, g2, g3, g4, g5, g6 = self.gamma
        # d F_i / d z_k and d F_i / d conj(z_k), k = 1, 2
        dz = [
            [(self.lambda1 - 1j * omega) + 2 * g2 * z1 * c1 + g3 * z2 * c2, g1 * c1 + g3 * z1 * c2],
            [2 * g4 * z1 + g5 * c1 * z2, (self.lambda2 - 2j * omega) + g5 * z1 * c1 + 2 * g6 * z2 * c2],
        ]
        dzbar = [
            [g1 * z2 + g2 * z1 * z1, g3 * z1 * z2],
            [g5 * z1 * z2, g6 * z2 * z2],
        ]
        jac = np.empty((4, 4) + np.shape(z1))
        for i in range(2):
            for k in range(2):
                dx = dz[i][k] + dzbar[i][k]
                dy = 1j * (dz[i][k] - dzbar[i][k])
                jac[2 * i, 2 * k], jac[2 * i + 1, 2 * k] = np.real(dx), np.imag(dx)
                jac[2 * i, 2 * k + 1], jac[2 * i + 1, 2 * k + 1] = np.real(dy), np.imag(dy)
        return jac

    def jacobian_parameters(self, x, p):
        """``d/d(Omega, eps)``: ``(-i z1, r)`` and ``(-2 i z2, 0)``."""
        z1, z2, _, _ = self._split(np.asarray(x, float), np.asarray(p, float))
        d1, d2 = -1j * z1, -2j * z2
        jac = np.zeros((4, 2) + np.shape(z1))
        jac[0, 0], jac[1, 0], jac[2, 0], jac[3, 0] = d1.real, d1.imag, d2.real, d2.imag
        jac[0, 1], jac[1, 1] = self.r.real, self.r.imag
        return jac


def one_to_two_normal_form(**coefficients) -> VectorField:
    """The :class:`OneToTwoNormalForm` (keyword coefficients override the defaults) as a field."""
    form = OneToTwoNormalForm(**coefficients)
    return VectorField(
        dim=4, parameters=("Omega", "eps"), f=form.rhs, dfdx=form.jacobian_state,
        dfdp=form.jacobian_parameters, period_parameter="Omega",
        state_names=("Rez1", "Imz1", "Rez2", "Imz2"), name="1:2 resonant normal form",
    )
