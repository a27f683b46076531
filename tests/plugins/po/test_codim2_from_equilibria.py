"""Branch switching from GH, ZH and HH points of equilibria onto the curves of cycles, against closed forms.

* Bautin: ``r' = r (b1 + b2 r^2 - r^4), theta' = 1``: Hopf curve ``b1 = 0``, GH at the origin,
  cycle folds on ``b1 = -b2^2 / 4`` (``b2 > 0``, radius ``r^2 = b2 / 2``).
* Zero-Hopf: ``z' = b1 + z^2 + r^2``, ``r' = r (b2 - z + z^2 / 2)``, rotation ``1``: the cycles
  ``z = xi``, ``r^2 = -b1 - xi^2`` (``b2 = xi - xi^2/2``) have a torus bifurcation where the
  trace ``2 xi`` of the amplitude system vanishes: on ``b2 = 0`` with ``r^2 = -b1`` and the
  multipliers ``exp(+- i 2 pi sqrt(2) r)`` (resonances 1:4 and 1:3 at ``b1 = -1/32, -1/18``).
* Hopf-Hopf: ``r_1' = r_1 (m1 - r_1^2 - 2 r_2^2)``, ``r_2' = r_2 (m2 - r_1^2 / 2 - 1.5 r_2^2)``,
  rotations 1 and 1.618 (``theta = 4/3``, ``delta = 1/2``: nondegenerate, ``theta delta != 1``):
  the cycles ``r_1^2 = m1`` lose stability of ``r_2 = 0`` to a torus on ``m2 = m1 / 2``, the
  cycles ``r_2^2 = m2 / 1.5`` on ``m1 = 4 m2 / 3``.

The slow tests run each curve far from its point; the default-run ones (``_near``) start the
same switches with a coarser mesh and shorter one-parameter runs (``NEAR``) and continue each
curve a few steps, which is all the check of its closed form needs.
"""

import numpy as np
import pytest

from contcore import Settings, continuation
from contcore_ep import equilibrium_problem
from contcore_ep.hopf_curve import hopf_curve
from contcore_model import VectorField
from contcore_po.codim2.from_equilibria import (lpc_curve_from_bautin, ns_curve_from_zero_hopf,
                                                ns_curves_from_hopf_hopf)
from tests.plugins.po.cycle_normal_form_fields import complex_step_jacobian

def _bautin(x, p):
    s = x[0] ** 2 + x[1] ** 2
    g = p[0] + p[1] * s - s * s
    return np.array([x[0] * g - x[1], x[1] * g + x[0]])


def _zero_hopf(x, p):
    r2, z = x[0] ** 2 + x[1] ** 2, x[2]
    h = p[1] - z + 0.5 * z * z
    return np.array([h * x[0] - x[1], h * x[1] + x[0], p[0] + z * z + r2])


def _hopf_hopf(x, p):
    s1, s2 = x[0] ** 2 + x[1] ** 2, x[2] ** 2 + x[3] ** 2
    g1, g2 = p[0] - s1 - 2 * s2, p[1] - 0.5 * s1 - 1.5 * s2
    return np.array([g1 * x[0] - x[1], g1 * x[1] + x[0], g2 * x[2] - 1.618 * x[3], g2 * x[3] + 1.618 * x[2]])


BAUTIN = VectorField(dim=2, parameters=("b1", "b2"), f=_bautin, dfdx=complex_step_jacobian(_bautin), name="Bautin")
ZERO_HOPF = VectorField(dim=3, parameters=("b1", "b2"), f=_zero_hopf, dfdx=complex_step_jacobian(_zero_hopf),
                        name="zero-Hopf")
HOPF_HOPF = VectorField(dim=4, parameters=("m1", "m2"), f=_hopf_hopf, dfdx=complex_step_jacobian(_hopf_hopf),
                        name="Hopf-Hopf")


#: the one-parameter cycle runs of the switches in the default-run tests (the small cycles
#: reach their SN or NS within a few steps; the default 80 steps run on past it)
NEAR = Settings(h0=0.02, hmax=0.05, max_steps=30, directions=(1,))


def _codim2_point(field, x0, p0, first, params, bounds, kind):
    ep = continuation(equilibrium_problem(field, x0, p0), (first,), bounds={first: (-1, 1)},
                      settings=Settings(h0=0.01, hmax=0.05), name="ep")
    run = hopf_curve(field, ep.special("HB")[0], params).continuation(
        bounds=bounds, settings=Settings(h0=0.01, hmax=0.05), name="hopf")
    for _ in run:
        pass
    return run.branch().special(kind)[0]


def _run(start, bounds, directions=(1, -1)):
    run = start.continuation(bounds=bounds, settings=Settings(h0=0.01, hmax=0.1, max_steps=150,
                                                              directions=directions), name="curve")
    for _ in run:
        pass
    return run.branch()


@pytest.mark.slow
def test_bautin_point_starts_the_fold_curve_of_cycles():
    gh = _codim2_point(BAUTIN, [0.0, 0.0], [-0.1, -0.3], "b1", ("b2", "b1"), {"b2": (-0.5, 0.5)}, "GH")
    assert abs(gh.params["b2"]) < 1e-8
    curve = _run(lpc_curve_from_bautin(BAUTIN, gh, ("b1", "b2")), {"b2": (0.005, 0.4)})
    b1, b2 = curve.columns["b1"], curve.columns["b2"]
    assert curve.status == "ok" and b2.max() == pytest.approx(0.4)
    np.testing.assert_allclose(b1, -b2 ** 2 / 4, atol=1e-10)


@pytest.mark.slow
def test_zero_hopf_point_starts_the_torus_curve():
    zh = _codim2_point(ZERO_HOPF, [0.0, 0.0, 0.2], [-0.04, 0.1], "b2", ("b1", "b2"), {"b1": (-0.1, 0.1)}, "ZH")
    assert abs(zh.params["b1"]) < 1e-8 and abs(zh.params["b2"]) < 1e-8
    curve = _run(ns_curve_from_zero_hopf(ZERO_HOPF, zh, ("b1", "b2")), {"b1": (-0.1, -0.001)})
    assert curve.status == "ok" and curve.columns["b1"].min() == pytest.approx(-0.1)
    assert np.max(np.abs(curve.columns["b2"])) < 1e-8
    radius = np.sqrt(-curve.columns["b1"])
    np.testing.assert_allclose(curve.columns["ns.theta"], 2 * np.pi * np.sqrt(2) * radius, atol=1e-8)
    # strong resonances where sqrt(2) r = 1/4, 1/3
    resonances = {s.kind: s.params["b1"] for s in curve.special_points if s.kind in ("R3", "R4")}
    assert resonances["R4"] == pytest.approx(-1 / 32, abs=1e-9)
    assert resonances["R3"] == pytest.approx(-1 / 18, abs=1e-9)


@pytest.mark.slow
def test_hopf_hopf_point_starts_both_torus_curves():
    hh = _codim2_point(HOPF_HOPF, [0.0] * 4, [-0.1, 0.05], "m1", ("m2", "m1"), {"m2": (-0.2, 0.2)}, "HH")
    assert abs(hh.params["m1"]) < 1e-8 and abs(hh.params["m2"]) < 1e-8
    first, second = ns_curves_from_hopf_hopf(HOPF_HOPF, hh, ("m1", "m2"), ntst=10)
    one = _run(first, {"m1": (0.001, 0.05), "m2": (-0.5, 0.5)})
    two = _run(second, {"m1": (-0.5, 0.5), "m2": (0.001, 0.05)})
    assert one.status == "ok" and two.status == "ok"
    np.testing.assert_allclose(one.columns["m2"], one.columns["m1"] / 2, atol=1e-9)
    np.testing.assert_allclose(two.columns["m1"], 4 * two.columns["m2"] / 3, atol=1e-9)


def test_bautin_point_starts_the_fold_curve_of_cycles_near():
    gh = _codim2_point(BAUTIN, [0.0, 0.0], [-0.1, -0.3], "b1", ("b2", "b1"), {"b2": (-0.5, 0.5)}, "GH")
    curve = _run(lpc_curve_from_bautin(BAUTIN, gh, ("b1", "b2"), ntst=10, settings=NEAR), {"b2": (0.005, 0.05)})
    b1, b2 = curve.columns["b1"], curve.columns["b2"]
    assert curve.status == "ok" and b2.min() == pytest.approx(0.005) and b2.max() == pytest.approx(0.05)
    np.testing.assert_allclose(b1, -b2 ** 2 / 4, atol=1e-10)


def test_zero_hopf_point_starts_the_torus_curve_near():
    zh = _codim2_point(ZERO_HOPF, [0.0, 0.0, 0.2], [-0.04, 0.1], "b2", ("b1", "b2"), {"b1": (-0.1, 0.1)}, "ZH")
    # b1 fixed first: the cycles of the Hopf points at b1 = -+ 0.01 have the NS (module docstring)
    curve = _run(ns_curve_from_zero_hopf(ZERO_HOPF, zh, ("b2", "b1"), ntst=10, settings=NEAR),
                 {"b1": (-0.02, -0.005)})
    assert curve.status == "ok" and np.max(np.abs(curve.columns["b2"])) < 1e-8
    assert curve.columns["b1"].min() == pytest.approx(-0.02)
    radius = np.sqrt(-curve.columns["b1"])
    np.testing.assert_allclose(curve.columns["ns.theta"], 2 * np.pi * np.sqrt(2) * radius, atol=1e-8)


def test_hopf_hopf_point_starts_both_torus_curves_near():
    hh = _codim2_point(HOPF_HOPF, [0.0] * 4, [-0.1, 0.05], "m1", ("m2", "m1"), {"m2": (-0.2, 0.2)}, "HH")
    assert hh.columns["nf.hh.nondegenerate"] == 1.0
    first, second = ns_curves_from_hopf_hopf(HOPF_HOPF, hh, ("m1", "m2"), ntst=10, settings=NEAR)
    one = _run(first, {"m1": (0.015, 0.03), "m2": (-0.5, 0.5)}, directions=(1,))
    two = _run(second, {"m1": (-0.5, 0.5), "m2": (0.0075, 0.02)}, directions=(1,))
    assert one.status == "ok" and two.status == "ok" and min(len(one.columns["m1"]), len(two.columns["m1"])) >= 3
    np.testing.assert_allclose(one.columns["m2"], one.columns["m1"] / 2, atol=1e-9)
    np.testing.assert_allclose(two.columns["m1"], 4 * two.columns["m2"] / 3, atol=1e-9)
    assert not [s for s in one.special_points + two.special_points if s.kind == "CH"]  # d != 0 on both
