"""Continuation of forced periodic orbits by shooting: Krylov corrector vs dense sensitivities.

* coarse shell (72 DOF), 40 Newmark steps per period, 4 continuation steps from Omega = 146:
  the matrix-free problem (``contcore_dynamics.krylov_shooting_continuation``, GMRES corrector) against
  ``contcore_dynamics.shooting_problem`` with ``StructuralShooting`` (the full discrete
  sensitivity matrix every evaluation, sparse-LU corrector);
* the paper's shell (1320 DOF): one period march at 200 steps, one dense-sensitivity
  evaluation at 20 steps (extrapolated to 200), and the cost of one continuation step.

Run: ``python benchmarks/bench_shooting.py``.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time  # noqa: E402

import numpy as np  # noqa: E402

from contcore import Settings, continuation  # noqa: E402
from contcore_dynamics.implicit_schemes import newmark  # noqa: E402
from contcore_dynamics.krylov_shooting import LinearModes, shoot_krylov  # noqa: E402
from contcore_dynamics.krylov_shooting_continuation import krylov_shooting_problem  # noqa: E402
from contcore_dynamics.period_map import StepMarcher, march  # noqa: E402
from contcore_dynamics.shooting import StructuralShooting  # noqa: E402
from contcore_dynamics.shooting_continuation import shooting_problem  # noqa: E402
from contcore_dynamics.structural_integration import NewtonSettings  # noqa: E402
from contcore_shell.shell_model import shell  # noqa: E402

SETTINGS = Settings(h0=0.2, hmax=0.4, max_steps=4, directions=(1,), newton_tol=1e-9, krylov_rtol=1e-5)


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def coarse():
    system, N, Omega = shell(n_width=2, n_length=4), 40, 146.0
    z0 = shoot_krylov(system, np.zeros(2 * system.n), Omega, steps_per_period=N, tol=1e-11).initial_state
    free = krylov_shooting_problem(system, z0, Omega, steps_per_period=N, length=1e-4)
    t_free, b_free = timed(lambda: continuation(free, ("Omega",), settings=SETTINGS))
    dense = StructuralShooting(system=system, steps_per_period=N, scheme=newmark(), newton=NewtonSettings(tol=1e-12))
    t_dense, b_dense = timed(lambda: continuation(shooting_problem(dense, z0, Omega, system.eps), ("Omega",),
                                                  settings=SETTINGS))
    print(f"coarse shell ({system.n} DOF, N = {N}), 4 steps: Krylov {t_free:.1f} s "
          f"({b_free.settings['work']['krylov_iterations']} GMRES products), dense sensitivities {t_dense:.1f} s; "
          f"Omega reached {b_free.column('Omega')[-1]:.4f} / {b_dense.column('Omega')[-1]:.4f}")


def paper():
    system = shell()
    marcher = StepMarcher(system, 144.0, system.eps, 200, newmark(), tol=1e-11)
    z = np.zeros(2 * system.n)
    t_march, _ = timed(lambda: march(marcher, z, 200))
    dense = StructuralShooting(system=system, steps_per_period=20, scheme=newmark())
    t_dense, _ = timed(lambda: dense(z, 144.0, system.eps))
    modes = LinearModes.of(system)
    z0 = shoot_krylov(system, z, 144.0, steps_per_period=200, tol=1e-10).initial_state
    problem = krylov_shooting_problem(system, z0, 144.0, steps_per_period=200, modes=modes, length=2e-2)
    settings = Settings(h0=0.5, hmax=0.5, max_steps=2, directions=(1,), newton_tol=1e-9, krylov_rtol=1e-5)
    t_cont, branch = timed(lambda: continuation(problem, ("Omega",), settings=settings))
    work = branch.settings["work"]
    print(f"paper shell ({system.n} DOF): one period march (200 steps) {t_march:.2f} s "
          f"({200 / t_march:.0f} steps/s); dense sensitivities, 20 steps {t_dense:.1f} s "
          f"(x10 for 200 steps: {10 * t_dense:.0f} s per evaluation); 2 Krylov continuation steps {t_cont:.1f} s "
          f"({work['newton_iterations']} Newton iterations, {work['krylov_iterations']} GMRES products)")


if __name__ == "__main__":
    coarse()
    paper()
