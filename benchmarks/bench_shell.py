"""Cost of the finite-element shallow shell: assembly, eigen-analysis, force evaluation, SSM, integration.

Run as ``python benchmarks/bench_shell.py [--quick]``; prints one row per stage with its wall
time (best of a few repeats for the fast stages) and the peak memory that ``tracemalloc``
attributes to it (numpy buffers included; a separate traced run, so the times are untraced).
``--quick`` skips the SSM O(5) reduction and shortens the time integration.
"""

from __future__ import annotations

import argparse
import sys
import time
import timeit
import tracemalloc
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "plugins"), str(ROOT / "problems")]

import numpy as np  # noqa: E402

from contcore_shell.force_tensors import cubic_tensor, quadratic_tensor  # noqa: E402
from contcore_shell.shell_model import ShellParameters, shell, shell_fe_model  # noqa: E402
from contcore_model.mechanical_system import MechanicalSystem  # noqa: E402


def _timed(fn, repeat=1):
    """(best wall time [s], result) of ``repeat`` calls."""
    best, result = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - start)
    return best, result


def _peak_mb(fn):
    """Peak traced memory [MB] while ``fn`` runs."""
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1] / 1e6
    finally:
        tracemalloc.stop()


def _per_call(fn, number):
    return min(timeit.repeat(fn, repeat=5, number=number)) / number


def _row(stage, seconds, memory_mb=None, note=""):
    mem = f"{memory_mb:10.1f}" if memory_mb is not None else f"{'-':>10}"
    print(f"{stage:<42}{seconds * 1e3:>12.3f}{mem}  {note}")


def _assembly_rows():
    params = ShellParameters()
    t, model = _timed(lambda: shell_fe_model(params), repeat=3)
    _row("mesh + K, M assembly", t, _peak_mb(lambda: shell_fe_model(params)),
         f"n = {model.n}, nnz K = {model.stiffness.nnz}, nnz M = {model.mass.nnz}")
    force = model.internal_force
    t2_time, t2 = _timed(lambda: quadratic_tensor(force.facets, force.assembler), repeat=2)
    _row("T2 assembly", t2_time, _peak_mb(lambda: quadratic_tensor(force.facets, force.assembler)),
         f"{t2.nnz} terms")
    t3_time, t3 = _timed(lambda: cubic_tensor(force.facets, force.assembler), repeat=2)
    _row("T3 assembly", t3_time, _peak_mb(lambda: cubic_tensor(force.facets, force.assembler)),
         f"{t3.nnz} terms")
    t, system = _timed(shell, repeat=2)
    _row("shell() total (incl. 2 modes, C)", t, _peak_mb(shell))
    t, (omega, _) = _timed(lambda: model.natural_modes(10), repeat=3)
    _row("eigsh shift-invert, 10 modes", t, _peak_mb(lambda: model.natural_modes(10)),
         f"omega_1,2 = {omega[0]:.4f}, {omega[1]:.4f} rad/s")
    return system


def _force_rows(system):
    rng = np.random.default_rng(0)
    x = 1e-3 * rng.standard_normal(system.n)
    v = np.zeros_like(x)
    batch = 1e-3 * rng.standard_normal((system.n, 100))
    _row("force, element level (1 state)", _per_call(lambda: system.internal_force(x, v), 200))
    _row("force, element level (per state of 100)",
         _per_call(lambda: system.internal_force(batch, np.zeros_like(batch)), 5) / 100)
    _row("tangent K + df/dx, element level", _per_call(lambda: system.tangent_stiffness(x), 100))
    _row("df/dx, element level", _per_call(lambda: system.internal_force_jacobian(x, v), 100))
    _row("force, generic tensor evaluation",
         _per_call(lambda: MechanicalSystem.internal_force(system, x, v), 10))
    _row("df/dx, generic tensor evaluation",
         _per_call(lambda: MechanicalSystem.internal_force_jacobian(system, x, v), 3))


def _ssm_rows(system, orders):
    from contcore_ssm import reduce

    for order in orders:
        t, rom = _timed(lambda: reduce(system, master=(0, 1), order=order, resonance=(1, 2)))
        peak = _peak_mb(lambda: reduce(system, master=(0, 1), order=order, resonance=(1, 2)))
        _row(f"SSM O({order}), modes 1-2, 1:2", t, peak,
             f"{len(rom.resonant_monomials)} resonant monomials")


def _integration_rows(system, n_steps):
    from contcore_dynamics.structural_integration import integrate_mechanical

    omega_1 = system.parameters["omega_1"]
    x0, v0 = np.zeros(system.n), np.zeros(system.n)
    t, traj = _timed(lambda: integrate_mechanical(
        system, x0, v0, Omega=omega_1, n_periods=n_steps / 500, steps_per_period=500, save_every=500))
    _row("generalized-alpha, 500 steps/period", t, None,
         f"{n_steps} steps: {n_steps / t:.0f} steps/s, {traj.stats['n_factorizations']} LU, "
         f"{traj.stats['n_newton_iterations']} Newton its")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="skip SSM O(5), shorter integration")
    args = parser.parse_args()
    print(f"{'stage':<42}{'time [ms]':>12}{'peak MB':>10}  notes")
    system = _assembly_rows()
    _force_rows(system)
    _ssm_rows(system, (3,) if args.quick else (3, 5))
    _integration_rows(system, 500 if args.quick else 2000)


if __name__ == "__main__":
    main()
