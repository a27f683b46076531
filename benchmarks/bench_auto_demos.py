"""Benchmark: AUTO-07p demo analyses with contcore, checked against AUTO's published output.

Each demo reproduces the analysis of one of AUTO-07p's demo scripts (equations, parameter
values, NTST/NCOL and step limits from its ``<demo>.f90`` and ``c.<demo>.*`` files; the
code here is our own) and checks the special points against the values AUTO prints in its
test log (``test/hyper.all`` of AUTO-07p, 6 significant digits).  Printed per demo: wall
and CPU seconds of the analysis; apart, the CPU seconds of making its start data (AUTO reads
them from a file; the Lorenz cycle at r = 280 comes here from a simulation); points, Newton
iterations and factorisations, and every checked value with its relative difference from
AUTO's.

Implemented, all seven: ``ab`` (the A -> B reaction: HB and LP of equilibria for B = 8, 14,
..., 18, cycles from every HB to D = 0.25 or T = 1000), ``lor`` (Lorenz cycles from r = 280
down to r = 200 with the period-doubling cascade on NTST 20 / 40 / 80; AUTO uses 20 / 40 / 60),
``chu`` (Chua's circuit: HB of the nontrivial equilibria, cycles from it to their PD), ``pp2``
(predator-prey with a harvesting quota: BP, BP, LP and HB of equilibria with switching at both
BPs, cycles from the HB to the period 36), ``abc`` (the A -> B -> C reactor: 4 HB of
equilibria, cycles from each to D = 0.25 with their 3 folds), ``tor`` (runs 1-3 of AUTO's
script: HB and BP of equilibria, LP and BP of the cycles from the HB, TR and PD of the
secondary family from that BP) and ``plp`` (runs ss, ps, hb, plp of AUTO's script: 2 HB,
cycles with their LP, the Hopf curve and the curve of folds of cycles; not its isola run).
AUTO's IAD = 3 adapts the mesh at fixed NTST; the runs here use AUTO's NTST on a fixed
uniform mesh, except ab (see :func:`ab`).  AUTO measures the steps of cycles in the L2 norm
of the orbit, ``contcore`` in the Euclidean norm of all base-point values, about
``sqrt(NTST NCOL + 1)`` times larger: ab, abc, tor and plp scale AUTO's DS and DSMAX of cycles
by that factor (:data:`AUTO_NORM`).

Run: ``python benchmarks/bench_auto_demos.py [demo ...]``.  ``CONTCORE_TREE=/path`` imports
contcore from another checkout (same-process before/after comparisons of two versions).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

ROOT = Path(os.environ.get("CONTCORE_TREE", Path(__file__).resolve().parents[1]))
sys.path[:0] = [str(ROOT), str(ROOT / "plugins")]

import attrs  # noqa: E402
import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

from contcore.atlas import Continuation, continuation  # noqa: E402
from contcore.settings import Settings  # noqa: E402
from contcore.switching import switch_at_branch_point  # noqa: E402
from contcore_ep import equilibrium_problem, hopf_curve  # noqa: E402
from contcore_model.vector_field import VectorField  # noqa: E402
from contcore_po.collocation.mesh_adaptation import MeshAdaptation  # noqa: E402
from contcore_po import cycle_fold_curve, cycles_from_branch_point, cycles_from_hopf, doubled_cycles, periodic_orbit  # noqa: E402

# AUTO-07p's published values (test/hyper.all): (what, AUTO value)
AUTO_LOR = [("PD1 r", 229.407), ("PD1 T", 0.480867), ("PD2 r", 218.210), ("PD2 T", 0.987949),
            ("PD3 r", 215.966), ("PD3 T", 1.98675)]
AUTO_CHU = [("HB alpha", 6.80443), ("PD alpha", 8.19600), ("PD T", 2.28355)]
AUTO_PP2 = [("BP quota", 0.600000), ("BP2 quota", 0.821904), ("LP quota", 0.832929), ("HB quota", 0.671594),
            ("UZ(T=36) quota", 0.707941), ("UZ T", 35.9999)]
AUTO_ABC = [("HB1 D", 0.204185), ("HB2 D", 0.229836), ("HB3 D", 0.259957), ("HB4 D", 0.346208),
            ("LP1 D", 0.213697), ("LP2 D", 0.211903), ("LP3 D", 0.224962)]
AUTO_AB = [("HB D (B=14)", 0.165042), ("HB D (B=15)", 0.146882), ("HB D (B=16)", 0.132538),
           ("HB1 D (B=17)", 0.120866), ("LP1 D (B=17)", 0.121901), ("LP2 D (B=17)", 0.117015),
           ("HB2 D (B=17)", 0.217079), ("HB1 D (B=18)", 0.111153), ("LP1 D (B=18)", 0.111565),
           ("LP2 D (B=18)", 0.0995741), ("HB2 D (B=18)", 0.183833),
           ("T at D=0.25 (B=14)", 2.22034), ("T at D=0.25 (B=15)", 1.72637), ("T at D=0.25 (B=16)", 1.23162),
           ("D at T=1000 (B=17, HB1)", 0.120102), ("D at T=1000 (B=17, HB2)", 0.119455),
           ("D at T=1000 (B=18, HB1)", 0.110829), ("D at T=1000 (B=18, HB2)", 0.110114)]
AUTO_PLP = [("HB1 rho", 3.49995), ("HB2 rho", 4.65046), ("LP(cycles HB1) rho", 2.75969), ("LP(cycles HB1) T", 10.0064),
            ("LP(cycles HB2) rho", 5.00784), ("LP(cycles HB2) T", 5.67658), ("rho=4 T (from HB1)", 6.73966),
            ("rho=4 T (from HB2)", 6.73966), ("HB curve at S0=109 rho", 5.10967), ("HB curve at S0=109 rho (-)", 3.10386),
            ("LPC curve at S0=109 rho", 5.24332), ("LPC curve at S0=109 T", 5.35315),
            ("LPC curve at S0=109 rho (-)", 2.58264), ("LPC curve at S0=109 T (-)", 10.5394)]
AUTO_TOR = [("HB nu", -0.589337), ("BP nu", -0.5), ("LP nu", -0.584335), ("BP(cycles) nu", -0.587029),
            ("TR nu", -0.591650), ("PD nu", -0.614955)]


# AUTO's demos leave the period out of the step norm of their cycle runs (THL = {11: 0.0} in
# c.lor.*, c.chu, c.abc.*, c.ab.*, c.plp.ps, c.tor.*; c.pp2 has it commented out and c.plp.plp,
# the LPC curve, sets none): the same runs here weigh T by 0 (:mod:`contcore.step_norm`), except
# tor's (see :func:`tor`)
PERIOD_OUT = {"T": 0.0}


def _lorenz(x, p):
    r, b, s = p
    return np.array([s * (x[1] - x[0]), r * x[0] - x[1] - x[0] * x[2], x[0] * x[1] - b * x[2]])


def _lorenz_dfdx(x, p):
    r, b, s = p
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[-s * one, s * one, zero], [r - x[2], -one, -x[0]], [x[1], x[0], -b * one]])


LORENZ = VectorField(dim=3, parameters=("r", "b", "s"), f=_lorenz, dfdx=_lorenz_dfdx, name="lor")


def _section(t, x):
    return x[0]


_section.direction = 1.0


def _lor_start():
    """The stable cycle at r = 280 by simulation (AUTO reads it from its file ``lor.dat``)."""
    p = np.array([280.0, 8.0 / 3.0, 10.0])
    sol = solve_ivp(lambda t, x: _lorenz(x, p), (0, 30), [1.0, 1.0, 250.0], method="DOP853",
                    rtol=1e-11, atol=1e-10, dense_output=True, events=_section)
    t0, t1 = sol.t_events[0][-2], sol.t_events[0][-1]
    t = np.linspace(t0, t1, 400)
    return p, t, sol.sol(t)


def lor(start):
    """AUTO demo lor: cycles from r = 280 (DS < 0) to the UZ stop r = 200, PD twice doubled."""
    p, t, x = start
    settings = Settings(h0=0.5, hmax=25.0, hmin=1e-4, max_steps=50, directions=(-1,))
    bounds = {"r": (200.0, 281.0)}
    first = continuation(periodic_orbit(LORENZ, t, x, p, ntst=20, ncol=4),
                         active=("r", "T"), bounds=bounds, settings=settings, name="lor1",
                         parameter_weights=PERIOD_OUT)
    runs, found = [first], []
    for k in range(2):
        pd = runs[-1].special("PD")[0]
        found.append(pd)
        start = doubled_cycles(LORENZ, pd, amplitude=1e-2)
        run = Continuation(start.problem, active=("r", "T"), bounds=bounds, name=f"lor{k + 2}",
                           settings=Settings(h0=0.1, hmax=25.0, hmin=1e-4, max_steps=50),
                           start_tangent=start.start_tangent(("r", "T")), parameter_weights=PERIOD_OUT)
        for _ in run:
            pass
        runs.append(run.branch())
        if k == 1:
            found.append(runs[-1].special("PD")[0])
    values = []
    for pt in found:
        values += [pt.params["r"], pt.params["T"]]
    return runs, values


def _chua_h(x, p):
    _, _, k, a0, a1 = p
    ab = lambda y: 2 * y * np.arctan(k * y) / np.pi  # noqa: E731
    return a1 * x + 0.5 * (a0 - a1) * (ab(x + 1) - ab(x - 1))


def _chua(x, p):
    alpha, beta = p[0], p[1]
    return np.array([alpha * (x[1] - _chua_h(x[0], p)), x[0] - x[1] + x[2], -beta * x[1]])


def _chua_dfdx(x, p):
    alpha, beta, k, a0, a1 = p
    dab = lambda y: 2 / np.pi * (np.arctan(k * y) + k * y / (1 + (k * y) ** 2))  # noqa: E731
    dh = a1 + 0.5 * (a0 - a1) * (dab(x[0] + 1) - dab(x[0] - 1))
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[-alpha * dh, alpha * one, zero], [one, -one, one], [zero, -beta * one, zero]])


CHUA = VectorField(dim=3, parameters=("alpha", "beta", "K", "a0", "a1"), f=_chua,
                   dfdx=_chua_dfdx, name="chu")


def chu(start):
    """AUTO demo chu: HB on the nontrivial equilibria, cycles (100 steps) to their PD (no start data)."""
    p = np.array([1.0, 14.3, 10.0, -1.0 / 7.0, 2.0 / 7.0])
    x = 1.5  # h(x) = 0 near 1.4994: equilibria (x, 0, -x) for every alpha
    for _ in range(20):
        x -= _chua_h(x, p) / (_chua_dfdx(np.array([x, 0.0, -x]), p)[0, 0] / -p[0])
    eq = continuation(equilibrium_problem(CHUA, np.array([x, 0.0, -x]), p), active=("alpha",),
                      bounds={"alpha": (0.5, 9.5)}, name="chu1",
                      settings=Settings(h0=0.01, hmax=0.1, hmin=1e-4, max_steps=100, directions=(1,)))
    hb = eq.special("HB")[0]
    start = cycles_from_hopf(CHUA, hb, amplitude=1e-3, ntst=25, ncol=4)
    run = Continuation(start.problem, active=("alpha", "T"), name="chu2", parameter_weights=PERIOD_OUT,
                       settings=Settings(h0=0.01, hmax=0.5, hmin=1e-4, max_steps=100, directions=(1,)),
                       start_tangent=start.start_tangent(("alpha", "T")))
    for _ in run:
        pass
    cycles = run.branch()
    pd = cycles.special("PD")[0]
    return [eq, cycles], [hb.params["alpha"], pd.params["alpha"], pd.params["T"]]


def _pp2(x, p):
    q, a, c, d = p
    return np.array([a * x[0] * (1 - x[0]) - x[0] * x[1] - q * (1 - np.exp(-c * x[0])), -x[1] + d * x[0] * x[1]])


def _pp2_dfdx(x, p):
    q, a, c, d = p
    zero = np.zeros_like(x[0])
    return np.array([[a * (1 - 2 * x[0]) - x[1] - q * c * np.exp(-c * x[0]), -x[0]],
                     [d * x[1] + zero, -1 + d * x[0]]])


PP2 = VectorField(dim=2, parameters=("quota", "a", "c", "d"), f=_pp2, dfdx=_pp2_dfdx, name="pp2")


def pp2(start):
    """AUTO demo pp2: equilibria in ``quota`` with switching at both BPs (ISW = 1, MXBF = 10), cycles
    from the HB to the period 36 (UZSTOP); DS 0.02, DSMIN 0.01, DSMAX 0.06, NMX 100, NTST 90."""
    p0 = np.array([0.0, 3.0, 5.0, 3.0])
    bounds = {"quota": (0.0, 1.0)}
    settings = Settings(h0=0.02, hmin=0.01, hmax=0.06, max_steps=100, detect_bp=True)
    base = equilibrium_problem(PP2, np.zeros(2), p0)
    trivial = continuation(base, ("quota",), bounds=bounds, name="pp2_1",
                           settings=attrs.evolve(settings, directions=(1,)))
    bp1 = trivial.special("BP")[0]
    problem, tangent = switch_at_branch_point(base, bp1, ("quota",), step=0.02)
    fish = continuation(problem, ("quota",), bounds=bounds, start_tangent=tangent, settings=settings, name="pp2_2")
    bp2 = [b for b in fish.special("BP") if abs(b.params["quota"] - bp1.params["quota"]) > 1e-3][0]
    lp = fish.special("SN")[0]
    problem, tangent = switch_at_branch_point(base, bp2, ("quota",), step=0.02)
    sharks = continuation(problem, ("quota",), bounds=bounds, start_tangent=tangent, settings=settings, name="pp2_3")
    hb = sharks.special("HB")[0]
    cycles = cycles_from_hopf(PP2, hb, amplitude=1e-3, ntst=90, ncol=4)
    run = Continuation(cycles.problem, active=("quota", "T"), bounds={**bounds, "T": (0.0, 36.0)}, name="pp2_4",
                       settings=Settings(h0=0.02, hmin=1e-4, hmax=0.5, max_steps=100, directions=(1,)),
                       start_tangent=cycles.start_tangent(("quota", "T")))
    for _ in run:
        pass
    orbits = run.branch()
    end = orbits.special("EP")[-1]
    values = [bp1.params["quota"], bp2.params["quota"], lp.params["quota"], hb.params["quota"],
              end.params["quota"], end.params["T"]]
    return [trivial, fish, sharks, orbits], values


def _abc(x, p):
    d, alpha, beta, b, s = p
    e, xc = np.exp(x[2]), 1 - x[0]
    return np.array([-x[0] + d * xc * e, -x[1] + d * e * (xc - s * x[1]),
                     -x[2] - beta * x[2] + d * b * e * (xc + alpha * s * x[1])])


def _abc_dfdx(x, p):
    d, alpha, beta, b, s = p
    e, xc, zero = np.exp(x[2]), 1 - x[0], np.zeros_like(x[0])
    return np.array([[-1 - d * e, zero, d * xc * e],
                     [-d * e, -1 - d * e * s, d * e * (xc - s * x[1])],
                     [-d * b * e, d * b * e * alpha * s, -1 - beta + d * b * e * (xc + alpha * s * x[1])]])


ABC = VectorField(dim=3, parameters=("D", "alpha", "beta", "B", "S"), f=_abc, dfdx=_abc_dfdx, name="abc")


# AUTO measures steps of cycles in the L2 norm of the orbit over [0, 1]; the Euclidean norm of
# the N = NTST NCOL + 1 base-point values is about sqrt(N) times that: AUTO's DS, DSMAX scaled by
# sqrt(25 * 4 + 1)
AUTO_NORM = np.sqrt(101.0)


def abc(start):
    """AUTO demo abc: equilibria in D to 0.4 (4 HB; DS 0.02, DSMIN 0.001, DSMAX 0.1, NMX 130),
    cycles from every HB to D = 0.25 (NTST 25, NMX 200) with their folds (LP)."""
    p0 = np.array([0.0, 1.0, 1.55, 8.0, 0.04])
    eq = continuation(equilibrium_problem(ABC, np.zeros(3), p0), ("D",), bounds={"D": (0.0, 0.4)}, name="abc1",
                      settings=Settings(h0=0.02, hmin=1e-3, hmax=0.1, max_steps=130, directions=(1,)))
    runs, folds = [eq], []
    for k, hb in enumerate(eq.special("HB")):
        cycles = cycles_from_hopf(ABC, hb, amplitude=1e-3, ntst=25, ncol=4)
        run = Continuation(cycles.problem, active=("D", "T"), stop={"D": 0.25}, name=f"abc{k + 2}",
                           parameter_weights=PERIOD_OUT,
                           settings=Settings(h0=0.02 * AUTO_NORM, hmin=1e-3, hmax=0.1 * AUTO_NORM, max_steps=200,
                                             directions=(1,)),
                           start_tangent=cycles.start_tangent(("D", "T")))
        for _ in run:
            pass
        runs.append(run.branch())
        folds += [pt.params["D"] for pt in runs[-1].special("SN")]
    return runs, [hb.params["D"] for hb in eq.special("HB")] + folds


def _ab(x, p):
    d, b, beta = p
    e = np.exp(x[1])
    return np.array([-x[0] + d * (1 - x[0]) * e, -x[1] + d * b * (1 - x[0]) * e - beta * x[1]])


def _ab_dfdx(x, p):
    d, b, beta = p
    e, zero = np.exp(x[1]), np.zeros_like(x[0])
    return np.array([[-1 - d * e, d * (1 - x[0]) * e], [-d * b * e + zero, -1 - beta + d * b * (1 - x[0]) * e]])


def _ab_dfdp(x, p):
    d, b, _ = p
    g, zero = (1 - x[0]) * np.exp(x[1]), np.zeros_like(x[0])
    return np.array([[g, zero, zero], [b * g, d * g, -x[1]]])


AB = VectorField(dim=2, parameters=("D", "B", "beta"), f=_ab, dfdx=_ab_dfdx, dfdp=_ab_dfdp, name="ab")


def ab(start):
    """AUTO demo ab: equilibria in D from 0 to D = 0.25 for B = 8, 14, ..., 18 (AUTO's first run
    labels them along the trivial solution at D = 0; DS 0.1, DSMAX 0.05, NMX 400: DS clipped to
    DSMAX here), then cycles from every HB to D = 0.25 or T = 1000 (NTST 70, DS 0.01, DSMAX 0.5,
    NMX 500; EPSL = EPSU = 1e-7 in both, the corrector's tolerance here).

    AUTO's IAD = 3 re-equidistributes the fixed NTST 70 every 3 steps; here the mesh is adapted
    every 3 steps from NTST 70 up to at most 400 (:class:`MeshAdaptation`, tolerance 1e-7): on a
    re-equidistributed fixed NTST 70 (every 1 or 3 steps) the corrector fails on the last family
    at T = 333 and T = 663 (hmin reached).  AUTO leaves the period out of its step norm
    (THL = {11: 0}), and so do the runs here (``parameter_weights={"T": 0.0}``,
    :mod:`contcore.step_norm`).  AUTO's cycle runs detect no bifurcations (ILP = 0,
    ISP = 1: Floquet multipliers computed, no LP, PD or TR located), and neither do the runs
    here (``Settings(detect_tests=False)``): the multipliers, their reliability and the
    stability columns are computed at every point, no SN/PD/NS of the cycles is located.
    """
    n = np.sqrt(70 * 4 + 1)  # AUTO_NORM of NTST 70
    adaptation = MeshAdaptation(ntst_min=70, ntst_max=400, every=3)
    runs, hbs, folds = [], [], []
    for b in (8.0, 14.0, 15.0, 16.0, 17.0, 18.0):
        eq = continuation(equilibrium_problem(AB, np.zeros(2), np.array([0.0, b, 3.0])), ("D",), stop={"D": 0.25},
                          name=f"ab_B{b:g}",
                          settings=Settings(h0=0.05, hmin=1e-3, hmax=0.05, max_steps=400, directions=(1,),
                                            newton_tol=1e-7))
        runs.append(eq)
        hbs += eq.special("HB")
        folds += [pt.params["D"] for pt in eq.special("SN")]
    ends = []
    for k, hb in enumerate(hbs):
        cycles = cycles_from_hopf(AB, hb, amplitude=1e-3, ntst=70, ncol=4, adaptation=adaptation)
        run = _finished(cycles.continuation(("D", "T"), stop={"D": 0.25, "T": 1000.0}, name=f"ab_cycles{k}",
                                            parameter_weights=PERIOD_OUT,
                                            settings=Settings(h0=0.01 * n, hmin=1e-3, hmax=0.5 * n, max_steps=500,
                                                              newton_tol=1e-7, directions=(1,),
                                                              detect_tests=False)))
        runs.append(run)
        ends.append(run.special("EP")[-1])  # the stop at D = 0.25 or T = 1000 (a failed run: its start)
    hb_d = [pt.params["D"] for pt in hbs]
    # AUTO's order: the HB and LP of each B in the order they are met along D
    values = hb_d[:3] + [hb_d[3], folds[0], folds[1], hb_d[4], hb_d[5], folds[2], folds[3], hb_d[6]]
    values += [pt.params["T"] for pt in ends[:3]] + [pt.params["D"] for pt in ends[3:]]
    return runs, values


def _plp(x, p):
    s0, a0, al, rh, rk = p
    s, a = x
    r = s * a / (1 + s + rk * s ** 2)
    return np.array([(s0 - s) - rh * r, al * (a0 - a) - rh * r])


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


PLP = VectorField(dim=2, parameters=("S0", "A0", "alpha", "rho", "K"), f=_plp, dfdx=_plp_dfdx, dfdp=_plp_dfdp,
                  name="plp")


def plp(start):
    """AUTO demo plp (runs ss, ps, hb, plp of its script; not its isola run iso): equilibria in
    rho to 6 (EPSL 1e-9; 2 HB), cycles from each HB to rho = 4 (NTST 20, NMX 500; an LP each),
    the Hopf curve from HB1 in (rho, S0) both ways to S0 = 109, the curve of folds of cycles
    (LPC) from the first LP in (rho, S0) both ways to S0 = 109.  AUTO's DS/DSMAX of cycles in
    its norm (:data:`AUTO_NORM` of NTST 20)."""
    n = np.sqrt(20 * 4 + 1)
    eq = continuation(equilibrium_problem(PLP, np.array([45.55974, 177.7987]), np.array([110., 500., 0.2, 2.021628, 0.1])),
                      ("rho",), stop={"rho": 6.0}, name="plp_ss",
                      settings=Settings(h0=0.1, hmin=0.01, hmax=3.0, max_steps=200, directions=(1,), newton_tol=1e-9))
    runs, values = [eq], [pt.params["rho"] for pt in eq.special("HB")]
    ends = []
    for k, hb in enumerate(eq.special("HB")):
        cycles = cycles_from_hopf(PLP, hb, amplitude=1e-2, ntst=20, ncol=4)
        runs.append(_finished(cycles.continuation(("rho", "T"), stop={"rho": 4.0}, name=f"plp_ps{k}",
                                                  parameter_weights=PERIOD_OUT, settings=Settings(
            h0=0.1, hmin=1e-4, hmax=3.0 * n, max_steps=500, directions=(1,)))))
        lp = runs[-1].special("SN")[0]
        values += [lp.params["rho"], lp.params["T"]]
        ends.append(runs[-1].special("EP")[-1].params["T"])
    values += ends
    curve = hopf_curve(PLP, eq.special("HB")[0], ("rho", "S0"))
    for d in (1, -1):
        runs.append(_finished(curve.continuation(stop={"S0": 109.0}, name=f"plp_hb{d:+d}", settings=Settings(
            h0=0.1, hmin=1e-4, hmax=3.0, max_steps=200, directions=(d,)))))
        values.append(runs[-1].special("EP")[-1].params["rho"])
    curve = cycle_fold_curve(PLP, runs[1].special("SN")[0], ("rho", "S0"))
    for d in (1, -1):
        runs.append(_finished(curve.continuation(stop={"S0": 109.0}, name=f"plp_lpc{d:+d}", settings=Settings(
            h0=0.1, hmin=1e-4, hmax=3.0 * n, max_steps=200, directions=(d,)))))
        end = runs[-1].special("EP")[-1]
        values += [end.params["rho"], end.params["T"]]
    return runs, values


TOR_START = np.array([-0.9, 0.5, -0.6, 0.6, 0.328578, 0.933578])


def _tor(u, p):
    nu, be, ga, r, a3, b3 = p
    x, y, z = u
    return np.array([(-(be + nu) * x + be * y - a3 * x ** 3 + b3 * (y - x) ** 3) / r,
                     be * x - (be + ga) * y - z - b3 * (y - x) ** 3, y])


def _tor_dfdx(u, p):
    nu, be, ga, r, a3, b3 = p
    x, y, z = u
    d, zero = 3 * b3 * (y - x) ** 2, np.zeros_like(u[0])
    return np.array([[(-(be + nu) - 3 * a3 * x ** 2 - d) / r, (be + d) / r, zero],
                     [be + d, -(be + ga) - d, zero - 1], [zero, zero + 1, zero]])


TOR = VectorField(dim=3, parameters=("nu", "beta", "gamma", "r", "a3", "b3"), f=_tor, dfdx=_tor_dfdx, name="tor")


def tor(start):
    """AUTO demo tor, runs 1-3: equilibria in nu on [-0.9, -0.4] (HB, BP; DS 0.001, DSMAX 0.01,
    NMX 125), cycles from the HB (NMX 125; LP, BP), the secondary family from the BP (NMX 90;
    TR, PD); NTST 25.  AUTO's DS, DSMAX of cycles in its norm (:data:`AUTO_NORM`).  AUTO's THL =
    {11: 0} is not applied: both cycle families run towards long periods (multipliers up to 1e4),
    and on this fixed uniform NTST 25 mesh (AUTO adapts it, IAD = 3) steps blind to T take 1754
    Newton iterations instead of 997 and leave SN/PD/BP events unlocated (same special points)."""
    eq = continuation(equilibrium_problem(TOR, np.zeros(3), TOR_START), ("nu",), bounds={"nu": (-0.9, -0.4)},
                      name="tor1", settings=Settings(h0=1e-3, hmin=1e-5, hmax=0.01, max_steps=125, directions=(1,),
                                                     detect_bp=True))
    hb = eq.special("HB")[0]
    cycles = cycles_from_hopf(TOR, hb, amplitude=1e-3, ntst=25, ncol=4)
    primary = _finished(cycles.continuation(("nu", "T"), name="tor2", settings=Settings(
        h0=1e-3 * AUTO_NORM, hmin=1e-5, hmax=0.01 * AUTO_NORM, max_steps=125, directions=(1,), detect_bp=True)))
    bp = primary.special("BP")[0]
    start = cycles_from_branch_point(TOR, bp, ("nu", "T"), amplitude=1e-2)
    secondary = _finished(start.continuation(("nu", "T"), name="tor3", settings=Settings(
        h0=1e-3 * AUTO_NORM, hmin=1e-5, hmax=0.01 * AUTO_NORM, max_steps=90, directions=(1,))))
    values = [hb.params["nu"], eq.special("BP")[0].params["nu"], primary.special("SN")[0].params["nu"],
              bp.params["nu"], secondary.special("NS")[0].params["nu"], secondary.special("PD")[0].params["nu"]]
    return [eq, primary, secondary], values


def _finished(run):
    for _ in run:
        pass
    return run.branch()


# demo: (analysis, its start data (None: none), AUTO's values)
DEMOS = {"ab": (ab, None, AUTO_AB), "lor": (lor, _lor_start, AUTO_LOR), "chu": (chu, None, AUTO_CHU), "pp2": (pp2, None, AUTO_PP2),
         "abc": (abc, None, AUTO_ABC), "tor": (tor, None, AUTO_TOR),
         "plp": (plp, None, AUTO_PLP)}


def main(names):
    print(f"contcore from {ROOT}")
    print(f"{'demo':6s} {'wall [s]':>9s} {'CPU [s]':>8s} {'start CPU':>9s} {'points':>7s} "
          f"{'Newton':>7s} {'LU':>6s}  checks")
    for name in names:
        fn, start_fn, reference = DEMOS[name]
        # the start data AUTO reads from a file, made here by simulation and timed apart
        setup = time.process_time()
        start = start_fn() if start_fn is not None else None
        setup = time.process_time() - setup
        wall, cpu = time.perf_counter(), time.process_time()
        runs, values = fn(start)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        points = sum(br.n_points for br in runs)
        work = [br.settings["work"] for br in runs]
        newton = sum(w["newton_iterations"] for w in work)
        lus = sum(w["factorizations"] for w in work)
        checks = "; ".join(f"{what} {got:.6g} (AUTO {ref:.6g}, {abs(got / ref - 1):.1e})"
                           for (what, ref), got in zip(reference, values))
        print(f"{name:6s} {wall:9.2f} {cpu:8.2f} {setup:9.2f} {points:7d} {newton:7d} {lus:6d}  {checks}")


if __name__ == "__main__":
    main(sys.argv[1:] or list(DEMOS))
