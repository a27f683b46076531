"""Codim-2 points on LPC, PD and NS curves of cycles, located against closed forms.

Fields in ``cycle_normal_form_fields``: along each curve the critical multiplier is fixed,
a decoupled block brings a second multiplier to +1 and a pair to the unit circle at known
parameters, and the curve's normal-form coefficient is a known linear function whose zero
is the cusp of cycles (CPC), the generalized period doubling (GPD) or the Chenciner point (CH).
One-parameter check of the criticality: the doubled cycles lie on the side of the PD that the
sign of the flip coefficient says, and change sides across the GPD.
"""

import numpy as np
import pytest

from contcore import Settings, continuation
from contcore_po import cycle_fold_curve, doubled_cycles, ns_curve, pd_curve, periodic_orbit
from contcore_po.codim2.cycle_points import normal_form_coefficient
from contcore_po.codim2.extended_orbit import orbit_unknowns
from tests.plugins.po.cycle_normal_form_fields import CUSP, ROTATING, TWISTED

pytestmark = pytest.mark.slow


def _circle(field, radius, p, ntst=10):
    t = np.linspace(0, 2 * np.pi, 400)
    x = np.zeros((field.dim, t.size))
    x[0], x[1] = radius * np.cos(t), radius * np.sin(t)
    return periodic_orbit(field, t, x, p, ntst=ntst)


def _run(start, **kwargs):
    run = start.continuation(name="curve", **kwargs)
    for _ in run:
        pass
    return run.branch()


def _located(curve, kind, name):
    return sorted(s.params[name] for s in curve.special_points if s.kind == kind)


@pytest.fixture(scope="module")
def pd_points():
    cycles = continuation(_circle(TWISTED, 1.0, [-0.05, 0.45]), ("alpha", "T"), bounds={"alpha": (-0.05, 0.05)},
                          settings=Settings(h0=0.01, hmax=0.02, directions=(1,)), name="cycles")
    pd = cycles.special("PD")[0]
    assert abs(pd.params["alpha"]) < 1e-8
    return _run(pd_curve(TWISTED, pd, ("beta", "alpha")), bounds={"beta": (-0.45, 0.45)},
                settings=Settings(h0=0.05, hmax=0.1), extrema=())


def test_points_on_a_pd_curve(pd_points):
    curve = pd_points
    assert curve.status == "ok" and np.max(np.abs(curve.columns["alpha"])) < 1e-8
    np.testing.assert_allclose(_located(curve, "LPPD", "beta"), [-0.3], atol=1e-7)
    np.testing.assert_allclose(_located(curve, "PDNS", "beta"), [0.2], atol=1e-7)
    np.testing.assert_allclose(_located(curve, "GPD", "beta"), [0.0], atol=1e-6)
    np.testing.assert_allclose(curve.columns["pd.c"], -2 * np.pi * curve.columns["beta"], atol=1e-5)
    assert not _located(curve, "R2", "beta")


@pytest.fixture(scope="module")
def ns_points():
    cycles = continuation(_circle(ROTATING, 1.0, [-0.05, 0.45]), ("alpha", "T"), bounds={"alpha": (-0.05, 0.05)},
                          settings=Settings(h0=0.01, hmax=0.02, directions=(1,)), name="cycles")
    ns = cycles.special("NS")[0]
    assert abs(ns.params["alpha"]) < 1e-8
    return _run(ns_curve(ROTATING, ns, ("beta", "alpha")), bounds={"beta": (-0.45, 0.45)},
                settings=Settings(h0=0.05, hmax=0.1), extrema=())


def test_points_on_an_ns_curve(ns_points):
    curve = ns_points
    assert curve.status == "ok" and np.max(np.abs(curve.columns["alpha"])) < 1e-8
    np.testing.assert_allclose(_located(curve, "LPNS", "beta"), [-0.3], atol=1e-7)
    np.testing.assert_allclose(_located(curve, "NSNS", "beta"), [0.2], atol=1e-7)
    np.testing.assert_allclose(_located(curve, "CH", "beta"), [0.0], atol=1e-6)
    np.testing.assert_allclose(curve.columns["ns.d"], 4 * np.pi * curve.columns["beta"], atol=1e-5)
    assert not _located(curve, "PDNS", "beta")


@pytest.fixture(scope="module")
def lpc_points():
    sigma = np.roots([1.0, 0.0, -0.75, 0.2])  # cycles at mu = -0.2, nu = 0.75: sigma^3 - nu sigma - mu = 0
    sigma = float(np.max(sigma.real))
    cycles = continuation(_circle(CUSP, np.sqrt(1 + sigma), [-0.2, 0.75]), ("mu", "T"),
                          bounds={"mu": (-0.3, -0.1)}, settings=Settings(h0=0.01, hmax=0.02, directions=(-1,)),
                          name="cycles")
    sn = cycles.special("SN")[0]
    assert sn.params["mu"] == pytest.approx(-0.25, abs=1e-8)
    return _run(cycle_fold_curve(CUSP, sn, ("nu", "mu")), bounds={"mu": (-0.3, 0.2)},
                settings=Settings(h0=0.05, hmax=0.1), extrema=())


def test_points_on_an_lpc_curve(lpc_points):
    curve = lpc_points
    mu, nu = curve.columns["mu"], curve.columns["nu"]
    sigma = np.array([u[0] ** 2 + u[1] ** 2 - 1 for u in curve.solutions])  # r^2 - 1 at tau = 0
    assert curve.status == "ok"
    np.testing.assert_allclose(mu, -2 * sigma ** 3, atol=1e-8)
    np.testing.assert_allclose(nu, 3 * sigma ** 2, atol=1e-8)
    np.testing.assert_allclose(_located(curve, "R1", "mu"), sorted(-2 * np.array([0.4, -0.4]) ** 3), atol=1e-7)
    np.testing.assert_allclose(_located(curve, "LPNS", "mu"), sorted(-2 * np.array([0.2, -0.2]) ** 3), atol=1e-7)
    np.testing.assert_allclose(_located(curve, "CPC", "mu"), [0.0], atol=1e-9)
    b = curve.columns["lpc.b"]
    # at the 1:1 resonances the multiplier +1 is double: no fold normal form, b is NaN there
    double = np.isnan(b)
    assert double.sum() == 2 and np.all(np.isin(curve.columns["mu"][double], _located(curve, "R1", "mu")))
    # sigma read from the radius carries the mesh's error (~1e-8 at ntst = 10), times 24 pi
    np.testing.assert_allclose(np.abs(b[~double]), 24 * np.pi * np.abs(sigma[~double]) * (1 + sigma[~double]) ** 1.5,
                               rtol=1e-5, atol=2e-6)
    b, sigma = b[~double], sigma[~double]
    assert len(set(np.sign(b[np.abs(sigma) > 0.05] * sigma[np.abs(sigma) > 0.05]))) == 1  # b ~ sigma, one sign


@pytest.mark.parametrize("beta", [0.3, -0.3])
def test_sign_of_the_flip_coefficient_puts_the_doubled_cycles_on_its_side(beta):
    # eta -> -(1 + eps) eta + c eta^3 (eps ~ 2 pi alpha) has the period-2 points eta^2 = eps / c:
    # the doubled cycles lie where alpha c > 0, on opposite sides of the PD on either side of
    # the GPD at beta = 0 (here eta_1' = alpha eta_1 + beta eta_1^3 - eta_1^5 at eta_1^2 ~ -alpha / beta)
    cycles = continuation(_circle(TWISTED, 1.0, [-0.05, beta]), ("alpha", "T"), bounds={"alpha": (-0.05, 0.05)},
                          settings=Settings(h0=0.01, hmax=0.02, directions=(1,)), name="cycles")
    pd = cycles.special("PD")[0]
    segment, v = orbit_unknowns(TWISTED, pd)
    c = normal_form_coefficient(segment, v, "PD")
    assert c == pytest.approx(-2 * np.pi * beta, rel=1e-4)
    doubled = doubled_cycles(TWISTED, pd, amplitude=1e-2).continuation(
        ("alpha", "T"), bounds={"alpha": (-0.02, 0.02)}, name="doubled",
        settings=Settings(h0=1e-3, hmax=0.02, max_steps=15, directions=(1,)))
    for _ in doubled:
        pass
    alpha = doubled.branch().columns["alpha"][1:]
    assert alpha.size >= 5 and np.all(alpha * c > 0)
