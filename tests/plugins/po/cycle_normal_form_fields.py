"""Vector fields whose cycles have closed-form Poincaré maps, for the codim-2 tests of cycles.

* ``radial(g, k)``: ``r' = r g(r^2), theta' = 1 + k (r^2 - 1/2)``; on the ray through a cycle
  point the Poincaré map is the ``2 pi`` map of ``dr/dtheta = r g(r^2) / theta'``.
* ``twisted``: a cycle ``r = 1, theta' = 1`` in ``(x, y)`` carrying ``w = R(theta / 2) eta``
  with ``eta_1' = alpha eta_1 + beta eta_1^3 - eta_1^5``, ``eta_2' = -eta_2`` (a Möbius band):
  the Poincaré map on ``eta`` is ``-Phi_{2 pi}``, period doubling at ``alpha = 0`` with
  ``c = -2 pi beta`` (``eta -> -eta - 2 pi beta eta^3``); decoupled blocks
  ``z' = (beta + 0.3) z`` (a multiplier +1 at ``beta = -0.3``) and
  ``u' = (beta - 0.2) u + 0.3 J u`` (a pair on the unit circle at ``beta = 0.2``).
* ``rotating``: the unit cycle of ``(x, y)`` and ``w' = (alpha + i omega) w + beta w |w|^2 -
  w |w|^4``: Neimark-Sacker at ``alpha = 0`` with ``theta = 2 pi omega`` and ``d = 4 pi beta``
  (``z -> e^{i theta} z (1 + 4 pi beta |z|^2)`` for ``|q| = 1``); blocks ``z' = (beta + 0.3) z``
  and ``u' = (beta - 0.2) u + 0.3 J u``.
* ``FLIP_PAIR`` and ``FOLD_PAIR``: the unit cycle carrying a Jordan pair
  ``eta' = [[alpha, 1], [beta, alpha]] eta - (eta_1^3, 0)``, on a Möbius band (the 1:2
  resonance where a PD curve meets an NS curve) or untwisted (the 1:1 resonance that ends an
  NS curve).
* ``transformed(f)``: ``f`` in coordinates ``x = y + Q(y)`` with ``Q`` quadratic in the
  transverse coordinates (``DQ = 0`` on the cycle): the normal-form coefficients are unchanged.
"""

import numpy as np

from contcore_model import VectorField


def complex_step_jacobian(f):
    """The exact Jacobian of an analytic numpy field by complex steps."""
    def dfdx(x, p):
        x = np.asarray(x, float)
        cols = []
        for j in range(x.shape[0]):
            xc = x.astype(complex)
            xc[j] = xc[j] + 1e-30j
            cols.append(np.imag(f(xc, p)) / 1e-30)
        return np.stack(cols, axis=1)
    return dfdx


def radial(g, k=0.0, name="radial"):
    """``r' = r g(r^2, p), theta' = 1 + k (r^2 - 1/2)`` in Cartesian coordinates."""
    def f(x, p):
        s = x[0] ** 2 + x[1] ** 2
        gs, w = g(s, p), 1.0 + k * (s - 0.5)
        return np.array([x[0] * gs - w * x[1], x[1] * gs + w * x[0]])
    return VectorField(dim=2, parameters=("mu", "nu"), f=f, dfdx=complex_step_jacobian(f), name=name)


def _blocks(x, beta):
    """``z' = (beta + 0.3) z`` and ``u' = (beta - 0.2) u + 0.3 J u``."""
    return [(beta + 0.3) * x[0], (beta - 0.2) * x[1] - 0.3 * x[2], 0.3 * x[1] + (beta - 0.2) * x[2]]


def _twisted(x, p):
    alpha, beta = p
    th = np.arctan2(x[1], x[0])
    r2 = x[0] ** 2 + x[1] ** 2
    c, s = np.cos(th / 2), np.sin(th / 2)
    e1, e2 = c * x[2] + s * x[3], -s * x[2] + c * x[3]
    g1, g2 = alpha * e1 + beta * e1 ** 3 - e1 ** 5, -e2
    return np.array([x[0] * (1 - r2) - x[1], x[1] * (1 - r2) + x[0],
                     -0.5 * x[3] + c * g1 - s * g2, 0.5 * x[2] + s * g1 + c * g2] + _blocks(x[4:], beta))


TWISTED = VectorField(dim=7, parameters=("alpha", "beta"), f=_twisted, name="twisted cycle")


def _rotating(x, p, omega=0.2):
    alpha, beta = p
    r2, w2 = x[0] ** 2 + x[1] ** 2, x[2] ** 2 + x[3] ** 2
    a = alpha + beta * w2 - w2 * w2
    return np.array([x[0] - x[1] - r2 * x[0], x[0] + x[1] - r2 * x[1],
                     a * x[2] - omega * x[3], omega * x[2] + a * x[3]] + _blocks(x[4:], beta))


ROTATING = VectorField(dim=7, parameters=("alpha", "beta"), f=_rotating,
                       dfdx=complex_step_jacobian(_rotating), name="rotating block")

_K = np.array([0.7, -0.4, 0.5, 0.3, -0.6, 0.8])


def _shift(y):
    """``Q(y)``: quadratic in ``w = y[2:4]`` and ``r^2 - 1``, vanishing to second order on the cycle."""
    r2m, w1, w2 = y[0] ** 2 + y[1] ** 2 - 1, y[2], y[3]
    q = [_K[0] * w1 ** 2 + _K[1] * w1 * w2, _K[2] * w2 ** 2 + _K[3] * r2m * w1,
         _K[4] * w1 * w2 + _K[5] * r2m ** 2, _K[1] * w1 ** 2 - _K[3] * r2m * w2]
    return np.array(q + [0.0 * y[0]] * (y.shape[0] - 4))


def _shift_jacobian(y):
    r2m, (a, b, w1, w2) = y[0] ** 2 + y[1] ** 2 - 1, y[:4]
    z = 0.0 * a
    rows = [[z, z, 2 * _K[0] * w1 + _K[1] * w2, _K[1] * w1],
            [2 * _K[3] * a * w1, 2 * _K[3] * b * w1, _K[3] * r2m, 2 * _K[2] * w2],
            [4 * _K[5] * r2m * a, 4 * _K[5] * r2m * b, _K[4] * w2, _K[4] * w1],
            [-2 * _K[3] * a * w2, -2 * _K[3] * b * w2, 2 * _K[1] * w1, -_K[3] * r2m]]
    n = y.shape[0]
    jac = np.zeros((n, n) + np.shape(a))
    jac[:4, :4] = np.array([[np.broadcast_to(e, np.shape(a)) for e in row] for row in rows])
    return jac


def transformed(field: VectorField) -> VectorField:
    """``g(y) = (I + DQ(y))^{-1} f(y + Q(y))``."""
    def g(y, p):
        y = np.asarray(y, float)
        jac = np.eye(y.shape[0]).reshape((y.shape[0],) * 2 + (1,) * (y.ndim - 1)) + _shift_jacobian(y)
        fx = field.f(y + _shift(y), p)
        if y.ndim == 1:
            return np.linalg.solve(jac, fx)
        return np.linalg.solve(np.moveaxis(jac, (0, 1), (-2, -1)), fx.T[..., None])[..., 0].T
    return VectorField(dim=field.dim, parameters=field.parameters, f=g, name=f"transformed {field.name}")


def _cusp(x, p):
    mu, nu = p
    s = x[0] ** 2 + x[1] ** 2
    g = mu + nu * (s - 1) - (s - 1) ** 3
    return np.array([x[0] * g - x[1], x[1] * g + x[0], (nu - 0.48) * x[2],
                     (nu - 0.12) * x[3] - 0.3 * x[4], 0.3 * x[3] + (nu - 0.12) * x[4]])


#: ``r' = r g(r^2)``, ``g = mu + nu (s - 1) - (s - 1)^3``, ``theta' = 1``: folds of cycles on
#: ``nu = 3 sigma^2, mu = -2 sigma^3`` (``sigma = r^2 - 1``), a cusp of cycles at the origin
#: with ``b = -+ 24 pi sigma (1 + sigma)^{3/2}``; blocks ``z' = (nu - 0.48) z`` (a multiplier +1,
#: 1:1 resonance, at ``nu = 0.48``) and ``u' = (nu - 0.12) u + 0.3 J u`` (a pair on the unit
#: circle at ``nu = 0.12``)
CUSP = VectorField(dim=5, parameters=("mu", "nu"), f=_cusp, dfdx=complex_step_jacobian(_cusp),
                   name="cusp of cycles")


def _jordan_pair(x, p, twisted):
    """The unit cycle carrying ``eta' = [[alpha, 1], [beta, alpha]] eta - (eta_1^3, 0)``, twisted
    into a Möbius band (``w = R(theta / 2) eta``) or not (``w = eta``)."""
    alpha, beta = p
    r2 = x[0] ** 2 + x[1] ** 2
    if twisted:
        th = np.arctan2(x[1], x[0])
        c, s = np.cos(th / 2), np.sin(th / 2)
    else:
        c, s = 1.0 + 0.0 * x[0], 0.0 * x[0]
    e1, e2 = c * x[2] + s * x[3], -s * x[2] + c * x[3]
    g1, g2 = alpha * e1 + e2 - e1 ** 3, beta * e1 + alpha * e2
    turn = 0.5 if twisted else 0.0
    return np.array([x[0] * (1 - r2) - x[1], x[1] * (1 - r2) + x[0],
                     -turn * x[3] + c * g1 - s * g2, turn * x[2] + s * g1 + c * g2])


#: ``eta' = A eta``, ``A = [[alpha, 1], [beta, alpha]]`` (eigenvalues ``alpha +- sqrt(beta)``) on
#: a Möbius band: the multipliers ``-exp(2 pi (alpha +- sqrt(beta)))``; PD curve ``beta = alpha^2``
#: (one eigenvalue 0, the other ``2 alpha``), meeting the NS curve ``alpha = 0, beta < 0`` at the
#: 1:2 resonance (a Jordan block at -1) at the origin
FLIP_PAIR = VectorField(dim=4, parameters=("alpha", "beta"), f=lambda x, p: _jordan_pair(x, p, True),
                        name="Jordan pair on a Möbius band")
#: the same block untwisted: the multipliers ``exp(2 pi (alpha +- sqrt(beta)))``; NS curve
#: ``alpha = 0, beta < 0`` with ``theta = 2 pi sqrt(-beta)``, ending at the 1:1 resonance (a
#: Jordan block at +1) at the origin, where ``theta`` passes through 0
FOLD_PAIR = VectorField(dim=4, parameters=("alpha", "beta"), f=lambda x, p: _jordan_pair(x, p, False),
                        name="Jordan pair beside a cycle")


def _flip_block(x, rate):
    """``w' = J w / 2 + R(theta / 2) diag(rate, -1) R(-theta / 2) w`` on the unit cycle of ``x[:2]``
    (``theta' = 1``; ``eta = R(-theta / 2) w`` obeys ``eta' = diag(rate, -1) eta``): a multiplier
    ``-exp(2 pi rate)``.  The conjugated matrix is ``(rate - 1) / 2 I + (rate + 1) / 2
    [[cos theta, sin theta], [sin theta, -cos theta]]``, analytic in ``x`` (complex steps apply)."""
    r = np.sqrt(x[0] ** 2 + x[1] ** 2)
    cos, sin = x[0] / r, x[1] / r
    w1, w2 = x[-2], x[-1]
    mean, half = 0.5 * (rate - 1.0), 0.5 * (rate + 1.0)
    return [-0.5 * w2 + mean * w1 + half * (cos * w1 + sin * w2),
            0.5 * w1 + mean * w2 + half * (sin * w1 - cos * w2)]


def _cusp_flip(x, p):
    return np.concatenate([_cusp(x[:5], p), _flip_block(x, p[1] - 0.3)])


def _rotating_flip(x, p):
    return np.concatenate([_rotating(x[:7], p), _flip_block(x, p[1] + 0.1)])


#: ``CUSP`` with a twisted block of multiplier ``-exp(2 pi (nu - 0.3))``: fold-flip (LPPD) on its
#: LPC curve at ``nu = 0.3`` (``sigma = +- sqrt(0.1)``)
CUSP_FLIP = VectorField(dim=7, parameters=("mu", "nu"), f=_cusp_flip, dfdx=complex_step_jacobian(_cusp_flip),
                        name="cusp of cycles with a flip block")
#: ``ROTATING`` with a twisted block of multiplier ``-exp(2 pi (beta + 0.1))``: flip-NS (PDNS) on its
#: NS curve at ``beta = -0.1``
ROTATING_FLIP = VectorField(dim=9, parameters=("alpha", "beta"), f=_rotating_flip,
                            dfdx=complex_step_jacobian(_rotating_flip), name="rotating block with a flip block")
