"""Bifurcation tests of cycles pause where the multipliers are unreliable: a large trivial-
multiplier error, or multipliers so large that the small ones are rounding noise (cycles
near a homoclinic orbit, AUTO demo lor at r = 13.926557)."""

import logging

import numpy as np
import pytest

from contcore import Settings, continuation
from contcore_po import periodic_orbit

# Stuart-Landau cycle r = sqrt(mu), T = 2 pi; the decoupled w' = -lam w has the multiplier
# exp(-2 pi lam): 3.6e9 at lam = -3.5, 1.9e12 at lam = -4.5.  The rounding noise 1e3 eps |mu|
# reaches trivial_tol = 0.05 at |mu| = 2.25e11, lam = -4.16.
P = {"mu": 0.5, "omega": 1.0, "beta": 0.0, "lam": -3.5}
LAM_LIMIT = -np.log(0.05 / (1e3 * np.finfo(float).eps)) / (2 * np.pi)


@pytest.fixture(scope="module")
def run(sl_field, sl_samples):
    t, x = sl_samples(0.5, 1.0, 0.0)
    problem = periodic_orbit(sl_field, t, x, P, ntst=20, ncol=4)
    records = []
    handler = logging.Handler()
    handler.emit = records.append
    logger = logging.getLogger("contcore_po.periodic_orbit")
    logger.addHandler(handler)
    try:
        br = continuation(problem, ("lam", "T"), bounds={"lam": (-4.5, -3.5)}, name="sl",
                          settings=Settings(h0=0.05, hmax=0.05, directions=(-1,)))
    finally:
        logger.removeHandler(handler)
    return problem, br, records


def test_large_multipliers_pause_the_tests(run):
    _, br, _ = run
    lam, error = br.columns["lam"], br.columns["floquet.error"]
    assert np.all(br.columns["floquet.trivial_error"] < 1e-8)  # the mesh is not the reason
    assert np.all((error > 0.05) == (lam < LAM_LIMIT))


def test_pause_is_logged_once(run):
    _, br, records = run
    assert int(np.sum(br.columns["lam"] < LAM_LIMIT)) > 5
    paused = [r for r in records if "detection paused" in r.getMessage()]
    assert len(paused) == 1


def test_unreliable_test_values_are_nan_and_events_there_discarded(run):
    problem, br, _ = run
    test = next(t for t in problem.tests if t.name == "po.floquet")
    for u, lam in zip(br.solutions, br.columns["lam"]):
        values = problem.test_results(u)[0].values[:3]
        assert np.all(np.isnan(values)) == (lam < LAM_LIMIT)
        assert (test.classify(u[test.idx], test.data, "PD") is None) == (lam < LAM_LIMIT)


@pytest.mark.slow
def test_lorenz_cycles_reach_the_homoclinic_orbit_without_spurious_labels():
    # AUTO demo lor: the cycles born at the Hopf point r = 24.7368 end at the homoclinic orbit
    # r = 13.926557, where their multipliers reach 1e13 and the small ones are rounding noise
    from contcore_po.collocation import MeshAdaptation
    from contcore_ep import equilibrium_problem
    from contcore_po import cycles_from_hopf
    from tests.plugins.po.auto_demos import lorenz

    field, b = lorenz(), 8.0 / 3.0
    c = np.sqrt(b * 19.0)
    ep = continuation(equilibrium_problem(field, [c, c, 19.0], [20.0, b, 10.0]), ("r",),
                      bounds={"r": (15.0, 30.0)}, settings=Settings(h0=0.5, hmax=1.0, directions=(1,)))
    hb = ep.special("HB")[0]
    assert hb.params["r"] == pytest.approx(10 * (10 + b + 3) / (10 - b - 1), abs=1e-8)
    start = cycles_from_hopf(field, hb, amplitude=0.1, ntst=60,
                             adaptation=MeshAdaptation(tol=1e-6, ntst_min=20, ntst_max=150))
    run = start.continuation(("r", "T"), bounds={"r": (10.0, 30.0), "T": (0.0, 60.0)},
                             settings=Settings(h0=0.1, hmax=2.0, max_steps=300, directions=(1,)))
    for _ in run:
        pass
    cycles = run.branch()
    assert cycles.columns["T"][-1] > 20.0
    assert cycles.columns["r"][-1] == pytest.approx(13.926557, abs=1e-6)
    assert not [s for s in cycles.special_points if s.kind in ("PD", "SN", "NS", "BP")]
    # the family passes through multipliers of 1e12 (T ~ 8) and beyond that the product-free
    # multipliers are rounding-limited (floquet.error 1): the tests pause from there to the end
    largest = np.array([np.max(np.abs(m)) for m in cycles.columns["multipliers"]])
    assert np.max(largest) > 1e12
    assert np.all(cycles.columns["floquet.error"][np.argmax(largest):] > 0.05)
    assert cycles.columns["floquet.error"][-1] > 0.05


def _bautin_with_a_paused_band(x, p):
    """``z' = (mu + i) z + |z|^2 z - |z|^4 z`` and a decoupled ``w' = g(|z|^2) w``.

    Cycles ``|z|^2 = rho`` with ``mu = rho^2 - rho``, ``T = 2 pi``: a fold at ``mu = -1/4``,
    ``rho = 1/2`` (radial multiplier ``exp(2 pi 2 rho (1 - 2 rho))``).  The multiplier
    ``exp(2 pi g)`` of ``w`` is above 1 everywhere (no second SN) and beyond the rounding limit
    2.25e11 (``g > 4.16``) only on ``0.4700 < rho < 0.4950``: the Floquet tests pause on that
    band of cycles just past the fold, not at the fold.
    """
    r2 = x[0] ** 2 + x[1] ** 2
    a = p[0] + r2 - r2 ** 2
    g = 1.0 + 8.0 * np.exp(-(((r2 - 0.4825) / 0.013) ** 2))
    return np.array([a * x[0] - x[1], x[0] + a * x[1], g * x[2]])


def test_a_fold_of_cycles_is_located_past_trial_points_where_the_tests_pause():
    # one step from rho = 0.6 over the fold; its first trial point lies in the paused band.
    # The old locator took the NaN there for the sign of the step's end and labelled the SN
    # at the step's start, mu = -0.24 (the beam isola's SN 2e-6 off its turning point)
    from contcore.atlas import Continuation
    from contcore_model.vector_field import VectorField

    field = VectorField(dim=3, parameters=("mu",), f=_bautin_with_a_paused_band, name="paused Bautin")
    t = np.linspace(0.0, 2 * np.pi, 64)
    rho = 0.6
    problem = periodic_orbit(field, t, np.sqrt(rho) * np.array([np.cos(t), np.sin(t), 0 * t]), [rho * rho - rho],
                             ntst=10, ncol=4)
    run = Continuation(problem, ("mu", "T"), settings=Settings(h0=1.0, hmax=1.0, max_steps=2, directions=(-1,)))
    for _ in run:
        pass
    (sn,) = run.branch().special("SN")
    assert sn.params["mu"] == pytest.approx(-0.25, abs=1e-10)  # closed form; measured 1e-12


def test_the_trivial_error_at_a_jordan_block_is_first_order_in_the_perturbation():
    # M = [[1, 1], [0, 1]] (+ a decoupled 0.3) perturbed by eps E: the pair nearest 1 splits to
    # 1 +- sqrt(eps E_21) = 1 +- 1e-4, while the pair's trace and the deflated multiplier
    # (the quotient by the flow direction e_1) move by O(eps) = 1e-8
    from contcore_po.floquet import floquet_multipliers

    eps = 1e-8
    e = np.random.default_rng(3).uniform(0.5, 1.0, (3, 3))
    m = np.array([[1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.3]]) + eps * e
    single = np.min(np.abs(np.linalg.eigvals(m) - 1.0))
    res = floquet_multipliers(m, flow_direction=np.array([1.0, 0.0, 0.0]))
    assert single > 5e-5  # AUTO's indicator |mu_1 - 1|: the square root
    assert res.trivial_error < 5 * eps


def _sheared_bautin(x, p):
    """``r' = r (mu + r^2 - r^4)``, ``theta' = 1 + 3 r^2 + 0.95 cos(theta)`` in Cartesian form.

    Cycles ``r^2 = rho`` with ``mu = rho^2 - rho``: a fold at ``mu = -1/4``, ``rho = 1/2``.
    The period ``2 pi / sqrt((1 + 3 rho)^2 - 0.95^2)`` changes along the family (shear), so
    the fold's multiplier pair at 1 is a Jordan block; the phase speed varies by a factor
    39 over the cycle, so a coarse mesh leaves a discretisation error in the monodromy.
    """
    r2 = x[0] ** 2 + x[1] ** 2
    a = p[0] + r2 - r2 ** 2
    w = 1.0 + 3.0 * r2 + 0.95 * x[0] / np.sqrt(r2)
    return np.array([a * x[0] - w * x[1], a * x[1] + w * x[0]])


def test_a_jordan_fold_of_cycles_is_located_under_a_tight_trivial_tol(caplog):
    # on a 10 x 4 mesh the trivial multiplier's own error is 1e-10 - 1e-8 along the family but
    # sqrt-sized (1e-6 - 1e-5) at the fold's Jordan block; with trivial_tol = 1e-6 between the two
    # the per-multiplier indicator paused the tests at the fold and left the SN unlocated
    # (2026-12-18); the pair's estimate keeps them on and the SN is located at the closed form
    from scipy.integrate import solve_ivp

    from contcore.atlas import Continuation
    from contcore_model.vector_field import VectorField
    from contcore_po.periodic_orbit import multipliers_at, segment_of

    field = VectorField(dim=2, parameters=("mu",), f=_sheared_bautin, name="sheared Bautin")
    rho = 0.6
    period = 2 * np.pi / np.sqrt((1 + 3 * rho) ** 2 - 0.95 ** 2)
    phase = solve_ivp(lambda t, th: 1 + 3 * rho + 0.95 * np.cos(th), (0, period), [0.0], dense_output=True,
                      rtol=1e-12, atol=1e-12)
    t = np.linspace(0, period, 200)
    theta = phase.sol(t)[0]
    problem = periodic_orbit(field, t, np.sqrt(rho) * np.array([np.cos(theta), np.sin(theta)]), [rho * rho - rho],
                             ntst=10, ncol=4, trivial_tol=1e-6)
    run = Continuation(problem, ("mu", "T"), settings=Settings(h0=0.04, hmax=0.04, max_steps=18, directions=(-1,)))
    with caplog.at_level(logging.WARNING):
        for _ in run:
            pass
    branch = run.branch()
    (sn,) = branch.special("SN")
    assert sn.params["mu"] == pytest.approx(-0.25, abs=1e-9)  # measured 4.2e-10 (the mesh's fold)
    assert not [r for r in caplog.records if "not located" in r.getMessage() or "paused" in r.getMessage()]
    assert np.all(branch.column("floquet.trivial_error") < 1e-7)  # measured at most 5.1e-9
    # at the fold the monodromy's multiplier nearest 1, AUTO's indicator, is above trivial_tol
    floquet = multipliers_at(segment_of(field, branch.special_points[0].metadata), branch.solutions[sn.index])
    assert np.min(np.abs(np.linalg.eigvals(floquet.monodromy) - 1.0)) > 1e-6
