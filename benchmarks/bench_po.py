"""Benchmark: continuation of a 4-dimensional family of cycles with Floquet tests at every step.

Two diffusively coupled van der Pol oscillators
``x_i'' - mu (1 - x_i^2) x_i' + w_i^2 x_i = k (x_j - x_i)`` (w = 1, 1.1, k = 0.5: frequency-locked), continued
in ``mu`` (with the period free) on a mesh of ntst = 100 intervals with ncol = 4 Gauss
nodes: 1604 state unknowns.  Every accepted point computes the Floquet multipliers by
condensation and the PD/SN/NS test functions and amplitude columns.

Run: ``python benchmarks/bench_po.py``; prints time per step, per Newton iteration and the
cost of the pieces (collocation Jacobian, Floquet test, one sparse LU) measured in isolation.
The corrector uses the condensed collocation solver (:mod:`contcore_po.collocation.condensed_solver`);
the whole run is repeated with it removed from the problem (the kernel's assembled sparse
LU, ordering chosen by fill) for comparison.  The isolated LU is timed with COLAMD and with
``MMD_AT_PLUS_A``: the dense phase-condition and arclength rows make COLAMD (an ordering for
``A^T A``) fill in heavily, a minimum-degree ordering of ``A + A^T`` does not.
"""

import os

# timings are for one core: small dense blocks gain nothing from threaded BLAS
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import attrs  # noqa: E402
import numpy as np  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "plugins")]

from contcore.atlas import Continuation  # noqa: E402
from contcore.extended_system import ExtendedSystem  # noqa: E402
from contcore.newton import WorkCounters, bordered  # noqa: E402
from contcore.settings import Settings  # noqa: E402
from contcore_model.vector_field import VectorField  # noqa: E402
from contcore_po import periodic_orbit  # noqa: E402

W2 = np.array([1.0, 1.21])
K = 0.5


def rhs(x, p):
    mu = p[0]
    return np.array([
        x[2],
        x[3],
        mu * (1 - x[0] ** 2) * x[2] - W2[0] * x[0] + K * (x[1] - x[0]),
        mu * (1 - x[1] ** 2) * x[3] - W2[1] * x[1] + K * (x[0] - x[1]),
    ])


def dfdx(x, p):
    mu = p[0]
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([
        [zero, zero, one, zero],
        [zero, zero, zero, one],
        [-2 * mu * x[0] * x[2] - W2[0] - K, K * one, mu * (1 - x[0] ** 2), zero],
        [K * one, -2 * mu * x[1] * x[3] - W2[1] - K, zero, mu * (1 - x[1] ** 2)],
    ])


def dfdp(x, p):
    zero = np.zeros_like(x[0])
    return np.array([[zero], [zero], [(1 - x[0] ** 2) * x[2]], [(1 - x[1] ** 2) * x[3]]])


def start_problem(ntst=100, ncol=4):
    field = VectorField(dim=4, parameters=("mu",), f=rhs, dfdx=dfdx, dfdp=dfdp, name="coupled vdP")
    p = np.array([0.5])
    sol = solve_ivp(lambda t, x: rhs(x, p), (0, 400), [1.0, 0.5, 0.0, 0.0], rtol=1e-10, atol=1e-12,
                    dense_output=True, events=_upward)
    t0, t1 = sol.t_events[0][-2], sol.t_events[0][-1]
    t = np.linspace(t0, t1, 400)
    return field, periodic_orbit(field, t, sol.sol(t), p, ntst=ntst, ncol=ncol)


def _upward(t, x):
    return x[2]


_upward.direction = 1.0


def timed_run(problem, steps):
    """Continue ``steps`` steps; return (branch, seconds, work counters, accepted steps)."""
    settings = Settings(h0=0.05, hmax=0.05, hmin=1e-6, directions=(1,), max_steps=steps)
    run = Continuation(problem, active=("mu", "T"), bounds={"mu": (0.5, 5.0)}, settings=settings)
    t0 = time.perf_counter()
    points = list(run)
    return run.branch(), time.perf_counter() - t0, run.counters.as_dict(), len(points) - 1


def with_sparse_lu(problem, steps):
    """:func:`timed_run` with the kernel's assembled sparse LU instead of the condensed solver."""
    return timed_run(attrs.evolve(problem, linear_solver=None), steps)


def main(steps=100):
    field, problem = start_problem()
    branch, elapsed, work, n_steps = timed_run(problem, steps)
    _, elapsed_lu, work_lu, steps_lu = with_sparse_lu(problem, steps)

    u = np.array(branch.solutions[-1])
    coll = problem.zeros[0]
    test = problem.tests[0]
    reps = 50
    t1 = time.perf_counter()
    for _ in range(reps):
        coll.jacobian(u)
    t_jac = (time.perf_counter() - t1) / reps
    t1 = time.perf_counter()
    for _ in range(reps):
        test.evaluate(u)
    t_test = (time.perf_counter() - t1) / reps
    t1 = time.perf_counter()
    for _ in range(reps):
        problem.jacobian(u)
    t_full = (time.perf_counter() - t1) / reps
    segment_mu = branch.columns["multipliers"][-1]
    system = ExtendedSystem(problem, ("mu", "T"), branch.point(branch.labels[-1]).params, WorkCounters())
    U = np.concatenate([u, [branch.columns["mu"][-1], branch.columns["T"][-1]]])
    matrix = bordered(system.jacobian(U), np.asarray(branch.point(branch.labels[-1]).tangent))
    lu_times = {}
    for ordering in ("COLAMD", "MMD_AT_PLUS_A"):
        t1 = time.perf_counter()
        for _ in range(reps // 5):
            lu = spla.splu(matrix, permc_spec=ordering)
        lu_times[ordering] = ((time.perf_counter() - t1) / (reps // 5), lu.L.nnz + lu.U.nnz)

    print(f"coupled van der Pol cycles, dim 4, ntst 100, ncol 4, {problem.dim} unknowns")
    print(f"{'quantity':44s} {'value':>12s}")
    print(f"{'accepted steps':44s} {n_steps:12d}")
    print(f"{'mu range':44s} {branch.columns['mu'][0]:6.3f}..{branch.columns['mu'][-1]:.3f}")
    print(f"{'total wall time [s]':44s} {elapsed:12.3f}")
    print(f"{'time per step [ms]':44s} {1e3 * elapsed / n_steps:12.2f}")
    print(f"{'Newton iterations':44s} {work['newton_iterations']:12d}")
    print(f"{'time per Newton iteration [ms]':44s} {1e3 * elapsed / work['newton_iterations']:12.2f}")
    print(f"{'LU factorisations':44s} {work['factorizations']:12d}")
    print(f"{'assembled sparse LU: time per step [ms]':44s} {1e3 * elapsed_lu / steps_lu:12.2f}")
    print(f"{'assembled sparse LU: per Newton iter. [ms]':44s} "
          f"{1e3 * elapsed_lu / work_lu['newton_iterations']:12.2f}")
    print(f"{'collocation Jacobian alone [ms]':44s} {1e3 * t_jac:12.2f}")
    print(f"{'assembled problem Jacobian [ms]':44s} {1e3 * t_full:12.2f}")
    print(f"{'Floquet test + columns [ms]':44s} {1e3 * t_test:12.2f}")
    for ordering, (t_lu, fill) in lu_times.items():
        print(f"{'sparse LU, ' + ordering + ' [ms] / nnz(L+U)':44s} {1e3 * t_lu:12.2f} {fill:9d}")
    print(f"{'special points':44s} {' '.join(s.kind for s in branch.special_points):>12s}")
    print(f"{'multipliers at the end':44s} {np.array2string(np.abs(segment_mu), precision=4)}")


if __name__ == "__main__":
    main()
