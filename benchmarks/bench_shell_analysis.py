"""Cost of the shell's SSM analyses and of its full-system references.

Run as ``python benchmarks/bench_shell_analysis.py [--quick]``. Rows: SSM O(5) reduction on
modes 1-2 (1:2), FRC-PO over Omega in [144, 153] and FRC-QO from HB1 at eps = 0.03 (the
registered recipes' functions), time integration of the full model at 500 steps per period
by ``contcore_dynamics.integrate_mechanical`` and by ``contcore_dynamics.period_map`` (which calls
``ShellSystem.internal_force``), and one Newton-Krylov shooting from the SSM prediction.
Wall times are single runs; the last column is the process's peak resident memory so far
(``ru_maxrss``), the targets' measure. ``--quick`` skips FRC-QO and shortens the integrations.
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "plugins"), str(ROOT / "problems")]

import numpy as np  # noqa: E402

from contcore.study import Study  # noqa: E402
from contcore_dynamics.implicit_schemes import generalized_alpha  # noqa: E402
from contcore_dynamics.krylov_shooting import shoot_krylov  # noqa: E402
from contcore_dynamics.period_map import StepMarcher, march  # noqa: E402
from contcore_dynamics.structural_integration import integrate_mechanical  # noqa: E402
from contcore_recipes import frc_po, frc_qo  # noqa: E402
from contcore_shell.shell_model import shell  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

OUTPUTS = ("z_out1", "z_out2")
STEPS = 500


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _row(stage, seconds, note="", target=""):
    print(f"{stage:<44}{seconds:>10.2f}{_peak_mb():>10.0f}  {target:<10}{note}")


def _timed(fn):
    start = time.perf_counter()
    result = fn()
    return time.perf_counter() - start, result


def main(quick: bool):
    print(f"load average at start: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(f"{'stage':<44}{'wall [s]':>10}{'peak MB':>10}  {'target':<10}note")
    t, system = _timed(shell)
    _row("shell() build", t)
    t, rom = _timed(lambda: reduce(system, master=(0, 1), order=5, resonance=(1, 2)))
    _row("SSM O(5), modes 1-2, 1:2", t, target="< 60 s")
    study = Study(tempfile.mkdtemp(prefix="bench_shell_analysis_"))
    t, po = _timed(lambda: frc_po(study, rom, (144.0, 153.0), outputs=OUTPUTS))
    kinds = [p.kind for p in po.special_points]
    _row("FRC-PO, Omega in [144, 153]", t, f"{po.n_points} points, {kinds.count('SN')} SN, "
         f"{kinds.count('HB')} HB", "< 10 s")
    if not quick:
        t, qo = _timed(lambda: frc_qo(study, rom, "frc_po", hb=0, outputs=OUTPUTS))
        kinds = [p.kind for p in qo.special_points]
        _row("FRC-QO from HB1", t, f"{qo.n_points} points, {kinds.count('PD')} PD, "
             f"{kinds.count('SN')} SN", "< 60 s")
    omega = 149.0
    z0 = rom.periodic_orbit(rom.initial_fixed_point(omega), omega, n_samples=2).initial_state
    n, periods = system.n, 1 if quick else 4
    t, run = _timed(lambda: integrate_mechanical(system, z0[:n], z0[n:], Omega=omega, n_periods=periods,
                                                 steps_per_period=STEPS, save_every=STEPS))
    _row("integrate_mechanical (contcore_dynamics)", t,
         f"{periods * STEPS / t:.0f} steps/s, {run.stats['n_newton_iterations'] / (periods * STEPS):.1f} it/step",
         ">= 300/s")
    marcher = StepMarcher(system, omega, system.eps, STEPS, generalized_alpha(0.9))
    t, (_, _, schedule) = _timed(lambda: march(marcher, z0, periods * STEPS, restart_each_period=False))
    _row("period_map march (ShellSystem force)", t,
         f"{periods * STEPS / t:.0f} steps/s, {np.mean(schedule.iterations):.1f} it/step, "
         f"{len(schedule.factors)} LU", ">= 300/s")
    t, orbit = _timed(lambda: shoot_krylov(system, z0, omega, steps_per_period=STEPS))
    _row("Newton-Krylov shooting at Omega = 149", t,
         f"Newton {len(orbit.krylov_iterations)}, GMRES {orbit.krylov_iterations}, "
         f"{orbit.n_period_marches} period marches")
    print(f"load average at end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip FRC-QO, shorter integrations")
    main(parser.parse_args().quick)
