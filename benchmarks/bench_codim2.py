"""Benchmark: two-parameter curves (fold and Hopf of equilibria, PD and fold of cycles).

* Hopf curve of a Brusselator driving a chain of ``n`` damped cells (sparse Jacobian,
  ``dim = n + 2``): the augmented system has ``2 dim + 3`` unknowns; reference ``B = 1 + A^2``.
* PD curve of the Rossler system in ``(a, c)`` (b = 0.2) for ntst = 25 and 50, ncol = 4;
  accuracy: ``|mu + 1|`` of the multiplier nearest -1 over the curve.
* Fold curve of the forced Duffing oscillator in ``(F, Omega)``; accuracy: ``|mu - 1|``.

Run: ``python benchmarks/bench_codim2.py``; prints unknowns, points, wall time, time per
point and the accuracy of each curve (one-parameter start runs not included in the time).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy.sparse as sp  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "plugins")]

from contcore.atlas import continuation  # noqa: E402
from contcore.settings import Settings  # noqa: E402
from contcore_model import VectorField  # noqa: E402
from contcore_ep import equilibrium_problem  # noqa: E402
from contcore_ep.hopf_curve import hopf_curve  # noqa: E402
from contcore_po import forced_periodic_orbit, periodic_orbit  # noqa: E402
from contcore_po.codim2 import cycle_fold_curve, pd_curve  # noqa: E402


def chain(n):
    decay = -2.0 - 0.01 * np.arange(n)

    def f(x, p):
        A, B = p
        u, v = x[0], x[1]
        core = np.array([A - (B + 1) * u + u * u * v, B * u - u * u * v])
        return np.concatenate([core, decay * x[2:] + x[0] - A])

    def dfdx(x, p):
        B = p[1]
        u, v = x[0], x[1]
        core = sp.csr_array(np.array([[-(B + 1) + 2 * u * v, u * u], [B - 2 * u * v, -u * u]]))
        coupling = sp.csr_array((np.ones(n), (np.arange(n), np.zeros(n, dtype=int))), shape=(n, 2))
        return sp.csr_array(sp.block_array([[core, None], [coupling, sp.diags(decay)]]))

    return VectorField(dim=n + 2, parameters=("A", "B"), f=f, dfdx=dfdx, name=f"brusselator+{n}")


def timed_run(start, **kwargs):
    run = start.continuation(**kwargs)
    t0 = time.perf_counter()
    for _ in run:
        pass
    return run.branch(), time.perf_counter() - t0


def hopf_rows(rows):
    for n in (100, 1000):
        field = chain(n)
        A, B0 = 1.0, 1.5
        x0 = np.concatenate([[A, B0 / A], np.zeros(n)])
        ep = continuation(equilibrium_problem(field, x0, [A, B0], dense_limit=10), ["B"],
                          bounds={"B": (1.5, 2.5)}, settings=Settings(h0=0.05, hmax=0.1))
        start = hopf_curve(field, ep.special("HB")[0], ("A", "B"), dense_limit=10)
        br, wall = timed_run(start, bounds={"A": (0.3, 2.0)}, settings=Settings(h0=0.05, hmax=0.2))
        err = np.max(np.abs(br.columns["B"] - 1 - br.columns["A"] ** 2))
        rows.append((f"Hopf curve, dim {n + 2}", start.problem.dim, br.n_points, wall,
                     f"|B-1-A^2| {err:.1e}"))


def rossler(x, p):
    return np.array([-x[1] - x[2], x[0] + p[0] * x[1], p[1] + x[2] * (x[0] - p[2])])


def rossler_dfdx(x, p):
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, -one, -one], [one, p[0] * one, zero], [x[2], zero, x[0] - p[2]]])


def pd_rows(rows):
    field = VectorField(dim=3, parameters=("a", "b", "c"), f=rossler, dfdx=rossler_dfdx, name="Rossler")
    p = np.array([0.2, 0.2, 2.5])

    def upward(t, x):
        return x[1]

    upward.direction = 1.0
    sol = solve_ivp(lambda t, x: rossler(x, p), (0, 300), [1.0, 1.0, 0.0], rtol=1e-10, atol=1e-12,
                    dense_output=True, events=upward)
    t = np.linspace(sol.t_events[0][-3], sol.t_events[0][-2], 200)
    for ntst in (25, 50):
        cycles = continuation(periodic_orbit(field, t, sol.sol(t), p, ntst=ntst), ["c", "T"],
                              bounds={"c": (2.5, 3.2)}, settings=Settings(h0=0.05, hmax=0.5, directions=(1,)))
        start = pd_curve(field, cycles.special("PD")[0], ("a", "c"))
        br, wall = timed_run(start, bounds={"a": (0.1, 0.3)}, settings=Settings(h0=0.1, hmax=1.0))
        err = np.max(br.columns["critical_error"])
        rows.append((f"PD curve Rossler, ntst {ntst}", start.problem.dim, br.n_points, wall,
                     f"|mu+1| {err:.1e}"))


def duffing(t, x, p):
    omega, c, k, f = p
    return np.array([x[1], -c * x[1] - x[0] - k * x[0] ** 3 + f * np.cos(omega * t)])


def duffing_dfdx(t, x, p):
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, one], [-1 - 3 * p[2] * x[0] ** 2, -p[1] * one]])


def fold_rows(rows):
    field = VectorField(dim=2, parameters=("Omega", "c", "k", "F"), f=duffing, dfdx=duffing_dfdx,
                        autonomous=False, period_parameter="Omega")
    p = np.array([1.8, 0.1, 1.0, 0.5])
    period = 2 * np.pi / p[0]
    sol = solve_ivp(lambda t, x: duffing(t, x, p), (0, 40 * period), [2.0, 0.0], rtol=1e-10,
                    atol=1e-12, dense_output=True)
    samples = sol.sol(39 * period + np.arange(64) * period / 64)
    frc = continuation(forced_periodic_orbit(field, samples, p, ntst=30), ["Omega"],
                       bounds={"Omega": (1.8, 2.5)}, settings=Settings(h0=0.05, hmax=0.5, directions=(1,)))
    start = cycle_fold_curve(field, frc.special("SN")[0], ("F", "Omega"))
    br, wall = timed_run(start, bounds={"F": (0.2, 1.0)}, settings=Settings(h0=0.1, hmax=1.0))
    err = np.max(br.columns["critical_error"])
    rows.append(("fold curve Duffing, ntst 30", start.problem.dim, br.n_points, wall, f"|mu-1| {err:.1e}"))


def main():
    rows = []
    hopf_rows(rows)
    pd_rows(rows)
    fold_rows(rows)
    print(f"{'curve':32s} {'unknowns':>8s} {'points':>6s} {'time [s]':>9s} {'ms/point':>9s}  accuracy")
    for name, dim, npts, wall, acc in rows:
        print(f"{name:32s} {dim:8d} {npts:6d} {wall:9.2f} {1e3 * wall / npts:9.1f}  {acc}")


if __name__ == "__main__":
    main()
