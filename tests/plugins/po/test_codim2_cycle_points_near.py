"""Codim-2 points on LPC, PD and NS curves of cycles, by short runs started near them (default run).

The cheap counterparts of ``test_codim2_cycle_points`` (slow): the closed-form fields of
``cycle_normal_form_fields`` (the LPC and NS ones with a twisted block added, whose multiplier
-1 gives the LPPD on the LPC curve and the PDNS on the NS curve) on a coarse mesh
(``ntst = 8``, ``ncol = 3``; ``ncol = 4`` for the LPC curve), each curve started from a
one-parameter run beside its first point and continued only across its points.  Along each
curve the critical multiplier is fixed, decoupled blocks bring a second multiplier to +1 or
-1 and a pair to the unit circle at known parameters, and the curve's normal-form
coefficient is a known linear function whose zero is the cusp of cycles (CPC), the
generalized period doubling (GPD) or the Chenciner point (CH).  The criticality that the GPD
separates is checked independently: the doubled cycles lie on the side of the PD that the
sign of the flip coefficient says.  The strong resonances where a PD or NS curve ends on a
Jordan block (R2 at -1, R1 at +1) come from ``FLIP_PAIR`` and ``FOLD_PAIR``; R1 on an LPC
curve from ``CUSP_FLIP``; R2..R4 on an NS curve are in ``test_codim2_ns_curve``.
"""

import numpy as np
import pytest

from contcore import Settings, continuation
from contcore_po import cycle_fold_curve, doubled_cycles, ns_curve, pd_curve, periodic_orbit
from contcore_po.codim2.cycle_points import normal_form_coefficient
from contcore_po.codim2.extended_orbit import orbit_unknowns
from tests.plugins.po.cycle_normal_form_fields import CUSP_FLIP, FLIP_PAIR, FOLD_PAIR, ROTATING_FLIP, TWISTED

NTST, NCOL = 8, 3


def _circle(field, radius, p, ntst, ncol):
    t = np.linspace(0, 2 * np.pi, 200)
    x = np.zeros((field.dim, t.size))
    x[0], x[1] = radius * np.cos(t), radius * np.sin(t)
    return periodic_orbit(field, t, x, p, ntst=ntst, ncol=ncol)


def _first(field, radius, p, free, window, kind, direction=1, ntst=NTST, ncol=NCOL):
    """The first ``kind`` point of the cycles from the circle at ``p``, continued in ``free``."""
    cycles = continuation(_circle(field, radius, p, ntst, ncol), (free, "T"), bounds={free: window},
                          settings=Settings(h0=0.002, hmax=0.004, directions=(direction,)), name="cycles")
    return cycles.special(kind)[0]


def _run(start, bounds, hmax, directions=(1,)):
    run = start.continuation(name="curve", bounds=bounds, extrema=(),
                             settings=Settings(h0=0.01, hmax=hmax, directions=directions))
    for _ in run:
        pass
    return run.branch()


def _located(curve, kind, name):
    return sorted(s.params[name] for s in curve.special_points if s.kind == kind)


@pytest.fixture(scope="module")
def pd_points():
    pd = _first(TWISTED, 1.0, [-0.004, -0.33], "alpha", (-0.005, 0.005), "PD")
    assert abs(pd.params["alpha"]) < 1e-8
    return _run(pd_curve(TWISTED, pd, ("beta", "alpha")), {"beta": (-0.33, 0.23)}, 0.05)


def test_pd_curve_has_the_fold_flip_and_flip_ns_points(pd_points):
    curve = pd_points
    assert curve.status == "ok" and np.max(np.abs(curve.columns["alpha"])) < 1e-8
    np.testing.assert_allclose(_located(curve, "LPPD", "beta"), [-0.3], atol=1e-8)
    np.testing.assert_allclose(_located(curve, "PDNS", "beta"), [0.2], atol=1e-8)
    assert not _located(curve, "R2", "beta")


def test_pd_curve_has_the_generalized_period_doubling(pd_points):
    curve = pd_points
    np.testing.assert_allclose(_located(curve, "GPD", "beta"), [0.0], atol=1e-8)
    # c = -2 pi beta, to the coarse mesh's error
    np.testing.assert_allclose(curve.columns["pd.c"], -2 * np.pi * curve.columns["beta"], atol=2e-5)


@pytest.fixture(scope="module")
def ns_points():
    ns = _first(ROTATING_FLIP, 1.0, [-0.004, -0.33], "alpha", (-0.005, 0.005), "NS")
    assert abs(ns.params["alpha"]) < 1e-8
    return _run(ns_curve(ROTATING_FLIP, ns, ("beta", "alpha")), {"beta": (-0.33, 0.23)}, 0.05)


def test_ns_curve_has_the_fold_ns_flip_ns_and_double_ns_points(ns_points):
    curve = ns_points
    assert curve.status == "ok" and np.max(np.abs(curve.columns["alpha"])) < 1e-8
    np.testing.assert_allclose(_located(curve, "LPNS", "beta"), [-0.3], atol=1e-8)
    np.testing.assert_allclose(_located(curve, "PDNS", "beta"), [-0.1], atol=1e-8)
    np.testing.assert_allclose(_located(curve, "NSNS", "beta"), [0.2], atol=1e-8)


def test_ns_curve_has_the_chenciner_point(ns_points):
    curve = ns_points
    np.testing.assert_allclose(_located(curve, "CH", "beta"), [0.0], atol=1e-8)
    np.testing.assert_allclose(curve.columns["ns.d"], 4 * np.pi * curve.columns["beta"], atol=2e-5)


@pytest.fixture(scope="module")
def lpc_points():
    # folds of cycles on nu = 3 sigma^2, mu = -2 sigma^3 (sigma = r^2 - 1); start beside the
    # fold at nu = 0.5 (sigma = 0.408) and cross R1 (nu = 0.48), LPPD (0.3), LPNS (0.12) and
    # the CPC (0); ncol = 4: the curve's mu(nu) to 2e-11 (1e-6 with ncol = 3)
    sigma = float(np.max(np.roots([1.0, 0.0, -0.5, 0.13]).real))  # sigma^3 - nu sigma - mu = 0
    sn = _first(CUSP_FLIP, np.sqrt(1 + sigma), [-0.13, 0.5], "mu", (-0.14, -0.12), "SN", direction=-1,
                ncol=4)
    assert sn.params["mu"] == pytest.approx(-2 * (0.5 / 3) ** 1.5, abs=1e-9)
    return _run(cycle_fold_curve(CUSP_FLIP, sn, ("nu", "mu")), {"mu": (-0.14, 2e-4)}, 0.1, directions=(-1,))


def _sigma(curve):
    """``sigma`` from the curve's parameters, ``sqrt(nu / 3)`` with the sign of ``-mu``."""
    return -np.sign(curve.columns["mu"]) * np.sqrt(curve.columns["nu"] / 3)


def test_lpc_curve_has_the_resonance_the_fold_flip_and_the_fold_ns_point(lpc_points):
    curve = lpc_points
    assert curve.status == "ok"
    np.testing.assert_allclose(curve.columns["mu"], -2 * _sigma(curve) ** 3, atol=1e-10)
    np.testing.assert_allclose(_located(curve, "R1", "nu"), [0.48], atol=1e-9)
    np.testing.assert_allclose(_located(curve, "LPPD", "nu"), [0.3], atol=1e-8)
    np.testing.assert_allclose(_located(curve, "LPNS", "nu"), [0.12], atol=1e-9)


def test_lpc_curve_has_the_cusp_of_cycles(lpc_points):
    curve = lpc_points
    sigma = _sigma(curve)
    assert _located(curve, "CPC", "nu") == pytest.approx([0.0], abs=1e-10)
    b = curve.columns["lpc.b"]
    # at the 1:1 resonance the multiplier +1 is double: no fold normal form, b is NaN there
    double = np.isnan(b)
    assert double.sum() == 1 and np.all(np.isin(curve.columns["nu"][double], _located(curve, "R1", "nu")))
    # sigma = sqrt(nu / 3) turns the curve's 2e-11 in nu into 3e-6 at the CPC: compared apart
    cusp = np.abs(sigma) < 1e-3
    assert cusp.sum() == 1 and abs(b[cusp][0]) < 1e-9
    b, sigma = b[~double & ~cusp], sigma[~double & ~cusp]
    np.testing.assert_allclose(np.abs(b), 24 * np.pi * np.abs(sigma) * (1 + sigma) ** 1.5, rtol=2e-5)
    assert len(set(np.sign(b * sigma))) == 1  # b ~ sigma, one sign on both sides of the CPC


@pytest.mark.parametrize("beta", [0.3, -0.3])
def test_doubled_cycles_lie_on_the_side_the_flip_coefficient_gives(beta):
    # eta -> -(1 + eps) eta + c eta^3 (eps ~ 2 pi alpha) has the period-2 points eta^2 = eps / c:
    # the doubled cycles lie where alpha c > 0, on opposite sides of the PD on either side of
    # the GPD at beta = 0
    pd = _first(TWISTED, 1.0, [-0.004, beta], "alpha", (-0.005, 0.005), "PD")
    segment, v = orbit_unknowns(TWISTED, pd)
    c = normal_form_coefficient(segment, v, "PD")
    assert c == pytest.approx(-2 * np.pi * beta, rel=1e-4)
    doubled = doubled_cycles(TWISTED, pd, amplitude=1e-2).continuation(
        ("alpha", "T"), bounds={"alpha": (-0.01, 0.01)}, name="doubled",
        settings=Settings(h0=1e-3, hmax=0.01, max_steps=6, directions=(1,)))
    for _ in doubled:
        pass
    alpha = doubled.branch().columns["alpha"][1:]
    assert alpha.size >= 3 and np.all(alpha * c > 0)


def test_pd_curve_meets_the_one_to_two_resonance():
    # the PD curve beta = alpha^2 (eigenvalues 0 and 2 alpha of the block) reaches the Jordan
    # block at -1 at the origin, where the NS curve alpha = 0 (beta < 0) begins
    pd = _first(FLIP_PAIR, 1.0, [0.046, 0.0025], "alpha", (0.04, 0.06), "PD")
    curve = _run(pd_curve(FLIP_PAIR, pd, ("alpha", "beta")), {"alpha": (-0.03, 0.06)}, 0.05, directions=(-1,))
    assert curve.status == "ok" and curve.columns["alpha"].min() == pytest.approx(-0.03)
    # the coarse mesh shifts the discrete curve by 1.1e-6 in beta
    np.testing.assert_allclose(curve.columns["beta"], curve.columns["alpha"] ** 2, atol=2e-6)
    r2 = [s for s in curve.special_points if s.kind == "R2"]
    assert len(r2) == 1 and abs(r2[0].params["alpha"]) < 1e-8
    assert np.sort(np.abs(r2[0].columns["multipliers"] + 1))[1] < 1e-5  # -1 twice


def test_ns_curve_ends_at_the_one_to_one_resonance():
    # theta = 2 pi sqrt(-beta) on alpha = 0 falls to 0 at the Jordan block at +1 (beta = 0),
    # where beta turns back and theta changes sign
    ns = _first(FOLD_PAIR, 1.0, [-0.004, -0.0004], "alpha", (-0.005, 0.005), "NS")
    curve = _run(ns_curve(FOLD_PAIR, ns, ("beta", "alpha")), {"beta": (-0.00041, 0.01)}, 0.05)
    assert curve.status == "ok"
    np.testing.assert_allclose(curve.columns["beta"], -(curve.columns["ns.theta"] / (2 * np.pi)) ** 2, atol=1e-8)
    r1 = [s for s in curve.special_points if s.kind == "R1"]
    # alpha at R1 to 1e-6 only: the NS equations are singular there (the pair's eigenfunctions
    # join the flow direction), which Newton's last steps feel
    assert len(r1) == 1 and abs(r1[0].params["beta"]) < 1e-9 and abs(r1[0].params["alpha"]) < 1e-6
