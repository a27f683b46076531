"""Neimark-Sacker (torus) curves of cycles and the strong resonances on them.

Closed form: the unit cycle of ``z' = (1 + i) z - |z|^2 z`` (period 2 pi) drives nothing, and a
decoupled ``w' = [[alpha, -beta], [beta, alpha]] w`` gives it the multipliers
``exp(2 pi (alpha +- i beta))``: the NS curve is ``alpha = 0`` with ``theta = 2 pi beta``, and
the resonances 1:4, 1:3, 1:2 lie at ``beta = 1/4, 1/3, 1/2``.

AUTO demo tor: the TR point of the secondary family (nu = -0.591650 at beta = 0.5) continued in
``(nu, beta)``, checked against a one-parameter crossing at beta = 0.55.
"""

import numpy as np
import pytest

from contcore import Settings, continuation
from contcore_model import VectorField
from contcore_ep import equilibrium_problem
from contcore_po import cycles_from_branch_point, cycles_from_hopf, ns_curve, orbit_problem, periodic_orbit
from contcore_po.codim2.extended_orbit import orbit_unknowns
from contcore_po.periodic_orbit import OrbitSpec
from tests.plugins.po.auto_demos import TOR_START, tor


def _rotating(x, p):
    alpha, beta = p
    r2 = x[0] ** 2 + x[1] ** 2
    return np.array([x[0] - x[1] - r2 * x[0], x[0] + x[1] - r2 * x[1],
                     alpha * x[2] - beta * x[3], beta * x[2] + alpha * x[3]])


ROTATING = VectorField(dim=4, parameters=("alpha", "beta"), f=_rotating, name="cycle with a rotating block")


@pytest.fixture(scope="module")
def closed_form_curve():
    t = np.linspace(0, 2 * np.pi, 50)
    x = np.array([np.cos(t), np.sin(t), 0 * t, 0 * t])
    cycles = continuation(periodic_orbit(ROTATING, t, x, [-0.1, 0.2], ntst=10, ncol=4), ("alpha", "T"),
                          bounds={"alpha": (-0.1, 0.1)}, name="cycles",
                          settings=Settings(h0=0.05, hmax=0.05, directions=(1,)))
    ns = cycles.special("NS")
    assert len(ns) == 1 and abs(ns[0].params["alpha"]) < 1e-9
    # alpha is constant along the curve: its tangent component is rounding noise, no EX
    run = ns_curve(ROTATING, ns[0], ("beta", "alpha")).continuation(
        bounds={"beta": (0.15, 0.55)}, settings=Settings(h0=0.1, hmax=1.0, directions=(1,)), name="ns",
        extrema=())
    for _ in run:
        pass
    return run.branch()


def test_closed_form_ns_curve(closed_form_curve):
    curve = closed_form_curve
    assert curve.status == "ok" and curve.columns["beta"][-1] == pytest.approx(0.55)
    assert np.max(np.abs(curve.columns["alpha"])) < 1e-10
    np.testing.assert_allclose(curve.columns["ns.theta"], 2 * np.pi * curve.columns["beta"], atol=1e-10)
    assert np.max(curve.columns["critical_error"]) < 1e-9  # the po multipliers are exp(i theta)


def test_strong_resonances_on_the_closed_form_curve(closed_form_curve):
    found = {s.kind: s.params["beta"] for s in closed_form_curve.special_points if s.kind.startswith("R")}
    assert found.keys() == {"R2", "R3", "R4"}
    np.testing.assert_allclose([found["R4"], found["R3"], found["R2"]], [0.25, 1 / 3, 0.5], atol=1e-9)


@pytest.fixture(scope="module")
def tor_curve():
    field = tor()

    def run(start, bounds, **settings):
        cont = start.continuation(("nu", "T"), bounds=bounds, name="run",
                                  settings=Settings(directions=(1,), **settings))
        for _ in cont:
            pass
        return cont.branch()

    ep = continuation(equilibrium_problem(field, np.zeros(3), TOR_START), ("nu",), name="ep",
                      bounds={"nu": (-0.9, -0.4)}, settings=Settings(h0=0.01, hmax=0.05, directions=(1,)))
    primary = run(cycles_from_hopf(field, ep.special("HB")[0], amplitude=1e-3, ntst=25),
                  {"nu": (-0.9, -0.4)}, h0=0.01, hmax=0.1, max_steps=40)
    secondary = run(cycles_from_branch_point(field, primary.special("BP")[0], ("nu", "T"), amplitude=1e-2),
                    {"nu": (-0.6, -0.4)}, h0=0.01, hmax=0.1, max_steps=40)
    ns = secondary.special("NS")[0]
    curve = ns_curve(field, ns, ("nu", "beta")).continuation(
        bounds={"nu": (-0.7, -0.5), "beta": (0.49, 0.56)}, uz={"beta": [0.55]}, name="tr",
        settings=Settings(h0=0.05, hmax=1.0, max_steps=40, directions=(1,)))
    for _ in curve:
        pass
    return field, ns, curve.branch()


def test_tor_ns_curve_starts_at_auto_tr_point(tor_curve):
    _, ns, curve = tor_curve
    assert ns.params["nu"] == pytest.approx(-0.591650, abs=1e-6)
    assert curve.status == "ok" and np.max(curve.columns["critical_error"]) < 1e-9


def test_tor_ns_curve_meets_a_one_parameter_crossing(tor_curve):
    field, _, curve = tor_curve
    uz = curve.special("UZ")[0]
    segment, v = orbit_unknowns(field, uz)
    x, period, p = segment.split(v)
    p = p.copy()
    p[0] += 2e-3  # a cycle beside the curve at beta = 0.55, nu + 0.002
    problem = orbit_problem(OrbitSpec(field=field, ncol=segment.mesh.ncol), segment.mesh, x, period, p)
    cycles = continuation(problem, ("nu", "T"), bounds={"nu": (uz.params["nu"] - 2e-3, uz.params["nu"] + 3e-3)},
                          settings=Settings(h0=1e-3, hmax=5e-3, directions=(-1,)), name="crossing")
    ns = cycles.special("NS")
    assert len(ns) == 1
    assert ns[0].params["nu"] == pytest.approx(uz.params["nu"], abs=1e-8)
    assert ns[0].params["T"] == pytest.approx(uz.params["T"], abs=1e-7)
    theta = np.abs(np.angle(ns[0].columns["multipliers"]))
    assert np.min(np.abs(theta - uz.columns["ns.theta"])) < 1e-6
