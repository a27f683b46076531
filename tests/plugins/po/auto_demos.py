"""Vector fields of AUTO-07p's demos (equations from the demos' public descriptions, coded
here), with the special values AUTO-07p reports for them.

* ``tor``: an electronic oscillator with a torus bifurcation (Freire, Rodriguez-Luis,
  Gamero, Ponce); cycles from the Hopf point in ``nu`` have a branch point at
  ``nu = -0.587029``; the secondary family has TR at ``-0.591650`` and PD at ``-0.614955``.
* ``lor``: the Lorenz equations; the cycles from ``r = 280`` towards the homoclinic orbit
  at ``r = 13.926557`` (AUTO stops at ``r = 200``; the period grows without bound).
* ``pen``: two coupled damped pendula driven by a torque ``I``; rotations (each angle grows
  by 2 pi per period) have a period doubling at ``I = 0.179163``, ``T = 3.70528``.
* ``plp``: a substrate-inhibition reaction; its first family of cycles from the Hopf point in
  ``rho`` has a fold (LP) at ``rho = 2.75968``, ``T = 10.0064``.
"""

import numpy as np

from contcore_model.vector_field import VectorField

TOR_START = {"nu": -0.9, "beta": 0.5, "gamma": -0.6, "r": 0.6, "a3": 0.328578, "b3": 0.933578}


def _tor(u, p):
    nu, be, ga, r, a3, b3 = p
    x, y, z = u
    return np.array([(-(be + nu) * x + be * y - a3 * x ** 3 + b3 * (y - x) ** 3) / r,
                     be * x - (be + ga) * y - z - b3 * (y - x) ** 3, y])


def _tor_dfdx(u, p):
    nu, be, ga, r, a3, b3 = p
    x, y, z = u
    d = 3 * b3 * (y - x) ** 2
    zero = 0 * x
    return np.array([[(-(be + nu) - 3 * a3 * x ** 2 - d) / r, (be + d) / r, zero],
                     [be + d, -(be + ga) - d, zero - 1], [zero, zero + 1, zero]])


def tor() -> VectorField:
    """AUTO's ``tor`` demo field, parameters ``(nu, beta, gamma, r, a3, b3)``."""
    return VectorField(dim=3, parameters=tuple(TOR_START), f=_tor, dfdx=_tor_dfdx, name="tor")


def _lorenz(u, p):
    r, b, s = p
    return np.array([s * (u[1] - u[0]), r * u[0] - u[1] - u[0] * u[2], u[0] * u[1] - b * u[2]])


def _lorenz_dfdx(u, p):
    r, b, s = p
    zero = 0 * u[0]
    return np.array([[zero - s, zero + s, zero], [r - u[2], zero - 1, -u[0]], [u[1], u[0], zero - b]])


def lorenz() -> VectorField:
    """AUTO's ``lor`` demo field, parameters ``(r, b, sigma)``."""
    return VectorField(dim=3, parameters=("r", "b", "sigma"), f=_lorenz, dfdx=_lorenz_dfdx, name="lor")


def _pendula(u, p):
    gamma, eps, torque = p
    ph1, ph2, ps1, ps2 = u
    return np.array([ps1, ps2, -eps * ps1 - np.sin(ph1) + torque + gamma * (ph2 - ph1),
                     -eps * ps2 - np.sin(ph2) + torque + gamma * (ph1 - ph2)])


def _pendula_dfdx(u, p):
    gamma, eps, torque = p
    ph1, ph2 = u[0], u[1]
    zero = 0 * ph1
    one = zero + 1
    return np.array([[zero, zero, one, zero], [zero, zero, zero, one],
                     [-np.cos(ph1) - gamma, zero + gamma, zero - eps, zero],
                     [zero + gamma, -np.cos(ph2) - gamma, zero, zero - eps]])


def pendula() -> VectorField:
    """AUTO's ``pen`` demo field, parameters ``(gamma, eps, I)``."""
    return VectorField(dim=4, parameters=("gamma", "eps", "I"), f=_pendula, dfdx=_pendula_dfdx,
                       name="pen")


def _plp(x, p):
    s0, a0, al, rh, rk = p
    r = x[0] * x[1] / (1 + x[0] + rk * x[0] ** 2)
    return np.array([(s0 - x[0]) - rh * r, al * (a0 - x[1]) - rh * r])


def _plp_dfdx(x, p):
    s0, a0, al, rh, rk = p
    s, a = x
    d = 1 + s + rk * s ** 2
    drds, drda = (a * d - s * a * (1 + 2 * rk * s)) / d ** 2, s / d
    return np.array([[-1 - rh * drds, -rh * drda], [-rh * drds, -al - rh * drda]])


def _plp_dfdp(x, p):
    s0, a0, al, rh, rk = p
    s, a = x
    d = 1 + s + rk * s ** 2
    r, drdk = s * a / d, -s ** 3 * a / d ** 2
    one, zero = np.ones_like(s), np.zeros_like(s)
    return np.array([[one, zero, zero, -r, -rh * drdk], [zero, al * one, a0 - a, -r, -rh * drdk]])


def plp() -> VectorField:
    """AUTO's ``plp`` demo field (with its analytic ``df/dp``), parameters ``(S0, A0, alpha, rho, K)``."""
    return VectorField(dim=2, parameters=("S0", "A0", "alpha", "rho", "K"), f=_plp, dfdx=_plp_dfdx,
                       dfdp=_plp_dfdp, name="plp")
