"""Normal-form coefficients of cycle bifurcations from the Poincaré map's jets, against closed forms.

The fields are in ``cycle_normal_form_fields``; the cycles are the exact circles on the
collocation mesh (their discretisation error, ~1e-10, is far below the tolerances).
"""

import math

import numpy as np
import pytest
from numpy.polynomial import polynomial as poly
from scipy.integrate import solve_ivp

from contcore.errors import ProblemSpecError
from contcore_po.collocation.mesh import Mesh
from contcore_po.collocation.segment import CollocationSegment
from contcore_po.codim2.cycle_normal_forms import (flip_coefficient, fold_coefficient,
                                                   neimark_sacker_coefficient)
from contcore_po.codim2.poincare_map import PoincareMap
from tests.plugins.po.cycle_normal_form_fields import ROTATING, TWISTED, radial, transformed


def _jets_at(field, radius, period, p, ntst=32):
    """The map's jets at the circle ``x_0 = radius (cos, sin)`` sampled exactly at the base points."""
    mesh = Mesh.uniform(ntst, 4)
    x = np.zeros((mesh.npoints, field.dim))
    x[:, 0], x[:, 1] = radius * np.cos(2 * np.pi * mesh.base_times), radius * np.sin(2 * np.pi * mesh.base_times)
    segment = CollocationSegment(field, mesh)
    return PoincareMap.at(segment, np.concatenate([x.ravel(), [period], p]))


def _series(coefficients, at, order=4):
    """Taylor coefficients in ``rho`` of the polynomial ``coefficients`` at ``at + rho``."""
    out = np.zeros(max(order, len(coefficients)))
    for j, c in enumerate(coefficients):
        for i in range(j + 1):
            out[i] += c * math.comb(j, i) * at ** (j - i)
    return out[:order]


def test_poincare_map_jets_match_the_ray_map_with_varying_return_time():
    # r' = r g(r^2), theta' = 1 + k (r^2 - 1/2): the map on the ray is the 2 pi map of
    # dr/dtheta = G(r) = r g / theta', whose variational equations are integrated by DOP853
    mu, nu, k = -0.2, 1.0, 0.8
    field = radial(lambda s, p: p[0] + p[1] * s - s * s, k=k)
    s0 = (nu + np.sqrt(nu * nu + 4 * mu)) / 2
    r0 = np.sqrt(s0)
    jets = _jets_at(field, r0, 2 * np.pi / (1 + k * (s0 - 0.5)), [mu, nu])
    num = _series(poly.polymul([0, 1], [mu, 0, nu, 0, -1]), r0)
    den = _series([1 - k / 2, 0, k], r0)
    g = np.zeros(4)
    for n in range(4):  # G = num / den as a series
        g[n] = (num[n] - sum(g[i] * den[n - i] for i in range(n))) / den[0]
    g1, g2, g3 = g[1], 2 * g[2], 6 * g[3]
    ref = solve_ivp(lambda th, y: [g1 * y[0], g1 * y[1] + g2 * y[0] ** 2,
                                   g1 * y[2] + 3 * g2 * y[0] * y[1] + g3 * y[0] ** 3],
                    (0, 2 * np.pi), [1.0, 0.0, 0.0], rtol=1e-13, atol=1e-15, method="DOP853").y[:, -1]
    outward = np.sign(jets.basis[:, 0] @ jets.x0)  # the section coordinate along the ray
    d1, d2, d3 = (float(d[0]) for d in jets.jets(np.array([1.0])))
    np.testing.assert_allclose([d1, outward * d2, d3], ref, rtol=2e-6)


def test_fold_coefficient_of_the_radial_fold():
    # at the fold of r' = r (mu + nu r^2 - r^4) (mu = -nu^2/4, r0^2 = nu/2) the ray map is
    # rho -> rho + pi F''(r0) rho^2 with F'' = 4 r0^3 g''(s0) = -8 r0^3: b = -8 pi r0^3
    nu = 1.2
    field = radial(lambda s, p: p[0] + p[1] * s - s * s)
    r0 = np.sqrt(nu / 2)
    jets = _jets_at(field, r0, 2 * np.pi, [-nu * nu / 4, nu])
    outward = jets.x0
    assert fold_coefficient(jets, outward) == pytest.approx(-8 * np.pi * r0 ** 3, rel=1e-7)
    assert fold_coefficient(jets, -outward) == pytest.approx(8 * np.pi * r0 ** 3, rel=1e-7)


@pytest.mark.parametrize("beta", [0.3, -0.2])
def test_flip_coefficient_of_the_twisted_cycle(beta):
    jets = _jets_at(TWISTED, 1.0, 2 * np.pi, [0.0, beta])
    assert flip_coefficient(jets) == pytest.approx(-2 * np.pi * beta, rel=1e-7)


@pytest.mark.parametrize("beta", [0.5, -0.3])
def test_neimark_sacker_coefficient_of_the_rotating_block(beta):
    jets = _jets_at(ROTATING, 1.0, 2 * np.pi, [0.0, beta])
    assert neimark_sacker_coefficient(jets) == pytest.approx(4 * np.pi * beta, rel=1e-7)


# x = y + Q(y) with DQ = 0 on the cycle brings quadratic terms (and a second-order change of the
# return time) that the formulas must absorb; the bent fields have no analytic Jacobian


def test_flip_coefficient_is_invariant_under_a_change_of_coordinates():
    flip = flip_coefficient(_jets_at(transformed(TWISTED), 1.0, 2 * np.pi, [0.0, 0.3], ntst=12))
    assert flip == pytest.approx(-2 * np.pi * 0.3, rel=1e-5)


def test_neimark_sacker_coefficient_is_invariant_under_a_change_of_coordinates():
    ns = neimark_sacker_coefficient(_jets_at(transformed(ROTATING), 1.0, 2 * np.pi, [0.0, 0.5], ntst=12))
    assert ns == pytest.approx(4 * np.pi * 0.5, rel=1e-5)


class _FoldFlipMap:
    """A Poincaré map with the multipliers -1 and +1: a fold-flip point."""

    def linear(self):
        return np.diag([-1.0, 1.0])

    def jets(self, q, order):
        return q, np.array([0.0, 1.0]), np.array([1.0, 0.0])


def test_flip_coefficient_at_a_fold_flip_point_raises_a_named_error():
    with pytest.raises(ProblemSpecError, match="fold-flip"):
        flip_coefficient(_FoldFlipMap())
