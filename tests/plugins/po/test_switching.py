"""Branch switching: Hopf point -> cycles, branch point of cycles -> the second family."""

import numpy as np
import pytest

from contcore.atlas import continuation
from contcore.errors import ProblemSpecError
from contcore.settings import Settings
from contcore.study import Study
from contcore_ep.equilibrium import equilibrium_problem
from contcore_model.vector_field import VectorField
from contcore_po import cycles_from_branch_point, cycles_from_hopf, periodic_orbit
from tests.plugins.po.auto_demos import TOR_START, tor


def _run(start, active, bounds, **settings):
    run = start.continuation(active, bounds=bounds, name="switched",
                             settings=Settings(directions=(1,), **settings))
    for _ in run:
        pass
    return run.branch()


def test_hopf_switch_follows_sqrt_law(sl_field):
    # Stuart-Landau at its Hopf point mu = 0: J = [[0, -omega], [omega, 0]] (+ the w block),
    # eigenvalue i omega with eigenvector (1, -i, 0); cycles r = sqrt(mu), T = 2 pi / (omega - beta mu)
    omega, beta = 2.0, 1.0
    start = cycles_from_hopf(sl_field, x=np.zeros(3), p={"mu": 0.0, "omega": omega, "beta": beta, "lam": 0.5},
                             omega=omega, eigenvector=np.array([1.0, -1j, 0.0]), amplitude=0.05,
                             ntst=20, parent=("equilibria", 3))
    br = _run(start, ("mu", "T"), {"mu": (-1.0, 0.5)}, h0=0.02, hmax=0.2)
    assert br.status == "ok" and br.parent == ("equilibria", 3)
    mu = br.columns["mu"]
    assert mu[-1] == pytest.approx(0.5)
    assert np.max(np.abs(br.columns["max.x0"] - np.sqrt(mu))) < 2e-3  # amp over base points
    radius = [np.max(np.hypot(*u[:-5].reshape(-1, 3)[:, :2].T)) for u in br.solutions]
    assert np.max(np.abs(np.array(radius) - np.sqrt(mu))) < 1e-8
    assert np.max(np.abs(br.columns["T"] - 2 * np.pi / (omega - beta * mu))) < 1e-8


def test_hopf_switch_reads_an_hb_point(sl_field):
    class HopfPoint:  # the fields contcore_ep stores at an HB point
        u = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.5])
        params = {"mu": 0.0, "omega": 1.0, "beta": 0.0, "lam": 0.5}
        columns = {"omega": 1.0}
        metadata = {"ep.hopf_vector": np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])}

    start = cycles_from_hopf(sl_field, HopfPoint(), amplitude=0.1, ntst=10)
    x = start.problem.u0[:-5].reshape(-1, 3)
    assert np.allclose(np.hypot(x[:, 0], x[:, 1]), 0.1)
    assert start.problem.u0[-5] == pytest.approx(2 * np.pi)


def test_hopf_switch_needs_the_state(sl_field):
    with pytest.raises(ProblemSpecError, match="`x`"):
        cycles_from_hopf(sl_field, p=[0.0, 1.0, 0.0, 0.5], omega=1.0)


def test_equilibria_to_cycles_through_the_ep_hopf_point(sl_field, tmp_path):
    """Study.continue_from at the HB label (hook contcore_branch_switch): cycles of radius sqrt(mu),
    the Stuart-Landau normal form's, whose first Lyapunov coefficient is -1."""
    study = Study(tmp_path / "study")
    problem = equilibrium_problem(sl_field, np.zeros(3), {"mu": -0.5, "omega": 2.0, "beta": 1.0, "lam": 0.5})
    equilibria = study.run("ep", problem, active=("mu",), bounds={"mu": (-0.5, 0.5)},
                           settings=Settings(h0=0.1, hmax=0.2, directions=(1,)))
    hb = equilibria.special("HB")
    assert len(hb) == 1 and abs(hb[0].params["mu"]) < 1e-8
    br = study.continue_from("ep", hb[0].label, name="cycles", options={"field": sl_field, "amplitude": 0.05,
                                                                         "ntst": 20},
                             bounds={"mu": (-1.0, 0.5)}, h0=0.02, hmax=0.2)
    assert br.active == ("mu", "T") and br.settings["directions"] == [1]
    radius = [np.max(np.hypot(*u[:-5].reshape(-1, 3)[:, :2].T)) for u in br.solutions]
    assert np.max(np.abs(np.array(radius) - np.sqrt(br.columns["mu"]))) < 1e-8
    assert br.parent == ("ep", hb[0].label) and study.graph.edges["ep", "cycles"]["kind"] == "HB"
    loaded = study.load("cycles")
    assert np.array_equal(loaded.columns["multipliers"], br.columns["multipliers"])


def _pitchfork_field():
    """Hopf normal form (r = 1) times ``z' = nu z - z^3``: at nu = 0 the cycle z = 0 meets
    the two cycles ``z = +-sqrt(nu)`` in a symmetric branch point."""
    def f(x, p):
        r2 = x[0] ** 2 + x[1] ** 2
        return np.array([x[0] - x[1] - x[0] * r2, x[0] + x[1] - x[1] * r2, p[0] * x[2] - x[2] ** 3])

    return VectorField(dim=3, parameters=("nu",), f=f, name="pitchfork of cycles")


def test_branch_point_of_cycles_and_switch(tmp_path):
    """The second family through a BP of cycles by Study.continue_from: z = sqrt(nu)."""
    study = Study(tmp_path / "study")
    field = _pitchfork_field()
    t = np.linspace(0, 2 * np.pi, 60)
    x = np.array([np.cos(t), np.sin(t), 0 * t])
    problem = periodic_orbit(field, t, x, [-0.5], ntst=10, ncol=4)
    # the multiplier exp(nu T) crosses +1 at nu = 0: the SN test fires, and the rank test
    # relabels it BP (no determinant monitoring by the kernel needed)
    first = study.run("z0", problem, active=("nu", "T"), bounds={"nu": (-0.5, 0.5)},
                      settings=Settings(h0=0.05, hmax=0.2, directions=(1,)))
    bp = first.special("BP")
    assert len(bp) == 1 and abs(bp[0].params["nu"]) < 1e-6
    assert not first.special("SN")
    second = study.continue_from("z0", bp[0].label, options={"field": field, "amplitude": 0.05},
                                 h0=0.02, hmax=0.1)
    z = np.array([np.max(np.abs(u[:-2].reshape(-1, 3)[:, 2])) for u in second.solutions])
    nu = second.columns["nu"]
    assert second.status == "ok" and nu[-1] == pytest.approx(0.5)
    assert np.max(np.abs(z[1:] - np.sqrt(nu[1:]))) < 1e-8


def test_tor_branch_point_switches_onto_the_secondary_family():
    # AUTO demo tor: cycles from the Hopf point have a BP at nu = -0.587029; the secondary
    # family through it has TR (NS) at nu = -0.591650 and PD at -0.614955 (AUTO-07p's values)
    field = tor()
    ep = continuation(equilibrium_problem(field, np.zeros(3), TOR_START), ("nu",), name="ep",
                      bounds={"nu": (-0.9, -0.4)}, settings=Settings(h0=0.01, hmax=0.05, directions=(1,)))
    hb = ep.special("HB")[0]
    primary = _run(cycles_from_hopf(field, hb, amplitude=1e-3, ntst=25), ("nu", "T"),
                   {"nu": (-0.9, -0.4)}, h0=0.01, hmax=0.1, max_steps=40, detect_bp=True)
    bp = primary.special("BP")
    assert len(bp) == 1  # the kernel's determinant and the multiplier test: one label
    assert bp[0].params["nu"] == pytest.approx(-0.587029, abs=1e-6)
    start = cycles_from_branch_point(field, bp[0], ("nu", "T"), amplitude=1e-2)
    secondary = _run(start, ("nu", "T"), {"nu": (-0.62, -0.4)}, h0=0.01, hmax=0.1, max_steps=60)
    assert secondary.status == "ok" and "bound" in secondary.message
    assert [s.kind for s in secondary.special_points if s.kind in ("NS", "PD", "BP", "SN")] == ["NS", "PD"]
    assert secondary.special("NS")[0].params["nu"] == pytest.approx(-0.591650, abs=1e-6)
    assert secondary.special("PD")[0].params["nu"] == pytest.approx(-0.614955, abs=1e-6)
