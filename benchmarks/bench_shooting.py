"""Continuation of forced periodic orbits by shooting: Krylov corrector vs dense sensitivities.

* coarse shell (72 DOF), 40 Newmark steps per period, 4 continuation steps from Omega = 146:
  the matrix-free problem (``contcore_dynamics.krylov_shooting_continuation``, GMRES corrector) against
  ``contcore_dynamics.shooting_problem`` with ``StructuralShooting`` (the full discrete
  sensitivity matrix every evaluation, sparse-LU corrector);
* the paper's shell (1320 DOF): one period march at 200 steps, one dense-sensitivity
  evaluation at 20 steps (extrapolated to 200), and the cost of one continuation step.

* ``window FOLDER [MAX_STEPS]``: the shell's whole FRC-PO window [144, 153] by
  ``contcore_shell.full_frc.frc_po_shooting`` (the recipe's own settings) into the study
  ``FOLDER``, with a line per point (``Omega``, amplitude, unstable multipliers, process CPU),
  the run's CPU and wall time, its work counters and its special points.  The run carries the
  shell's system source (``recipes.full-system``), as ``contcore run shell frc-po-full`` does,
  so a run cut short is continued from any of its labels by
  ``contcore resume FOLDER/frc_po_full.up LABEL``;
* ``resolution FOLDER INDEX``: point ``INDEX`` of that run corrected again at its ``Omega``
  with 200 and 400 steps per period (the Newmark discretisation error of the amplitude and of
  the dominant multipliers).

Run: ``python benchmarks/bench_shooting.py [window FOLDER [MAX_STEPS [METHOD]] | resolution FOLDER INDEX]``.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time  # noqa: E402

import numpy as np  # noqa: E402

from contcore import Settings, continuation  # noqa: E402
from contcore_dynamics.implicit_schemes import newmark  # noqa: E402
from contcore_dynamics.krylov_shooting import LinearModes, shoot_krylov  # noqa: E402
from contcore_dynamics.krylov_shooting_continuation import FloquetSettings, krylov_shooting_problem  # noqa: E402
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


def window(folder, max_steps=None, method="block"):
    from contcore import Study
    from contcore_shell.full_frc import frc_po_shooting

    import attrs
    from contcore_recipes.rebuilders import full_system_spec
    from contcore_shell.shell_model import ShellParameters

    system = shell()
    wall, cpu = time.perf_counter(), time.process_time()

    def progress(run, point):
        amp = point.columns.get("amp.z_out1", float("nan"))
        print(f"point {point.index:4d} Omega = {point.params['Omega']:.7f} amp.z_out1 = {float(amp):.5e} "
              f"unstable = {point.columns.get('n_unstable')} CPU {time.process_time() - cpu:7.0f} s "
              f"{time.strftime('%H:%M:%S', time.gmtime())} UTC", flush=True)

    study = Study(folder, save_every=1, progress=progress)
    (run,) = frc_po_shooting(study, system, (144.0, 153.0), max_steps=max_steps,
                             floquet=FloquetSettings(method=method),
                             source=full_system_spec("shell", attrs.asdict(ShellParameters())))
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    branch = study.load(run)
    work = branch.settings["work"]
    print(f"{run}: {branch.n_points} points, {branch.message}; wall {wall:.0f} s, CPU {cpu:.0f} s; work {work}")
    products = branch.column("floquet_products")
    print(f"Floquet product columns per point: median {np.median(products):.0f}, max {np.max(products):.0f}; "
          f"max bound {np.max(np.concatenate([np.ravel(b) for b in branch.columns['floquet_bounds']])):.2e}; "
          f"smallest margin {np.nanmin(branch.column('floquet_margin')):.2e}")
    for p in branch.special_points:
        if p.kind != "EP":
            print(f"  {p.kind} Omega = {p.params['Omega']:.8f} (located to {p.uncertainty:.1e} in arclength)")


def resolution(folder, index):
    """Point ``index`` of the window run in ``folder`` corrected again at fixed ``Omega`` with
    200 and 400 steps per period, and the linear modes' discrete frequency error."""
    from contcore import Study
    from contcore_dynamics.krylov_shooting import modal_period_maps
    from contcore_dynamics.krylov_shooting_continuation import initial_state

    system = shell()
    modes = LinearModes.of(system)
    study = Study(folder)
    branch = study.load("frc_po_full.up")
    Omega = float(branch.column("Omega")[index])
    saved = krylov_shooting_problem(system, np.zeros(2 * system.n), 144.0, modes=modes, length=2e-2)
    z = initial_state(branch, index, saved)
    for N in (200, 400):
        # Newmark's average-acceleration rule lengthens a period by (omega h)^2 / 12 to leading order
        angles = np.max(np.abs(np.angle(np.linalg.eigvals(modal_period_maps(modes, Omega, N, newmark())[:2]))),
                        axis=1)
        exact = np.sqrt(modes.stiffness[:2]) * 2 * np.pi / Omega
        # the multiplier's angle is omega_d T modulo 2 pi
        discrete = angles + 2 * np.pi * np.round((exact - angles) / (2 * np.pi))
        problem = krylov_shooting_problem(system, z, Omega, steps_per_period=N, modes=modes, length=2e-2)
        settings = Settings(max_steps=0, newton_tol=1e-9, krylov_rtol=1e-5, max_krylov=60)
        cpu = time.process_time()
        point = continuation(problem, ("Omega",), settings=settings)
        cpu = time.process_time() - cpu
        mu = np.abs(point.columns["multipliers"][0])
        print(f"Omega = {Omega:.6f}, N = {N}: amp.z_out1 = {point.column('amp.z_out1')[0]:.8e}, "
              f"largest |mu| = {np.round(np.sort(mu)[::-1][:4], 7)}, linear modes 1-2 discrete frequency "
              f"error {discrete / exact - 1}; CPU {cpu:.0f} s")


if __name__ == "__main__":
    import sys

    if len(sys.argv) > 1 and sys.argv[1] == "window":
        window(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else None, *sys.argv[4:5])
    elif len(sys.argv) > 1 and sys.argv[1] == "resolution":
        resolution(sys.argv[2], int(sys.argv[3]))
    else:
        coarse()
        paper()
