"""Implicit integrators on a sparse 1320-DOF chain with quadratic and cubic springs.

``n = 1320`` unit masses in a chain on a nonlinear foundation (see :func:`spring_chain`):
quadratic and cubic tensors of 3n terms each; Rayleigh damping; a harmonic point load at the
first natural frequency. Reports steps per second of
generalized-alpha (rho_inf = 0.9, the paper's shell setting of 500 steps per period) and
Newmark, with the modified-Newton work counters, for a weak and a strong load; and the
cost of one period of exact discrete-map sensitivities on a 60-DOF chain (shooting).

Run: ``python benchmarks/bench_integrators.py``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "plugins")]

from contcore_dynamics import (  # noqa: E402
    generalized_alpha,
    integrate_mechanical,
    integrate_with_sensitivities,
    newmark,
)
from contcore_model import HarmonicForcing, MechanicalSystem, PolynomialTensor  # noqa: E402


def spring_chain(n: int, k=1.0e4, kg=1.0e2, k2=2.0e3, k3=5.0e4, eps=1.0) -> MechanicalSystem:
    """Linear chain on a nonlinear foundation with nonlinear neighbour coupling.

    Masses 1; neighbour springs ``k`` (fixed ends); each mass on a ground spring with force
    ``kg x + k2 x^2 + k3 x^3``; quadratic and cubic couplings ``k2 x_i x_{i+1}`` and
    ``k3 x_i^2 x_{i+1}`` on both DOFs of each pair: 3n quadratic and 3n cubic terms, and
    forces bounded by their terms (no large cancelling monomials).
    """
    main = np.full(n, 2 * k + kg)
    K = sp.diags([np.full(n - 1, -k), main, np.full(n - 1, -k)], [-1, 0, 1], format="csr")
    M = sp.identity(n, format="csr")
    w1 = first_frequency(n, k, kg)
    C = (0.01 * w1) * M + (0.001 / 200.0) * K
    i = np.arange(n)
    j = np.arange(n - 1)
    quad = PolynomialTensor(
        n=n, rows=np.concatenate([i, j, j + 1]),
        cols=np.concatenate([np.stack([i, i], 1), np.stack([j, j + 1], 1), np.stack([j, j + 1], 1)]),
        values=np.concatenate([np.full(n, k2), np.full(2 * (n - 1), 0.5 * k2)]),
    )
    cubic = PolynomialTensor(
        n=n, rows=np.concatenate([i, j, j + 1]),
        cols=np.concatenate([np.stack([i, i, i], 1), np.stack([j, j, j + 1], 1), np.stack([j, j, j + 1], 1)]),
        values=np.concatenate([np.full(n, k3), np.full(2 * (n - 1), 0.5 * k3)]),
    )
    load = np.zeros(n)
    load[n // 4] = 1.0
    return MechanicalSystem(M=M, C=C, K=K, nonlinearity=(quad, cubic),
                            forcing=HarmonicForcing(amplitude_cos=load), eps=eps,
                            name=f"{n}-DOF chain")


def first_frequency(n, k=1.0e4, kg=1.0e2):
    """Lowest natural frequency of the linear chain."""
    return np.sqrt(kg + 4 * k * np.sin(np.pi / (2 * (n + 1))) ** 2)


def time_run(system, scheme, n_periods=2, steps=500):
    omega = first_frequency(system.n)
    start, cpu = time.perf_counter(), time.process_time()
    traj = integrate_mechanical(system, np.zeros(system.n), np.zeros(system.n), Omega=omega,
                                n_periods=n_periods, steps_per_period=steps, scheme=scheme,
                                save_every=steps)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    assert traj.success, traj.message
    steps = traj.stats["n_steps"]
    return steps / wall, steps / cpu, traj.stats, float(np.max(np.abs(traj.x)))


def main() -> None:
    print(f"{'system':22s} {'scheme':32s} {'steps/s':>8s} {'per CPU s':>9s} {'Newton/step':>11s} "
          f"{'LU':>4s} {'max|x|':>9s}")
    for eps in (1.0, 20.0, 100.0):
        system = spring_chain(1320, eps=eps)
        for scheme in (generalized_alpha(0.9), newmark()):
            rate, cpu_rate, stats, amp = time_run(system, scheme)
            print(f"{system.n}-DOF, eps={eps:<6g} {scheme.name:32s} {rate:8.0f} {cpu_rate:9.0f} "
                  f"{stats['n_newton_iterations'] / stats['n_steps']:11.2f} "
                  f"{stats['n_factorizations']:4d} {amp:9.2e}")
    small = spring_chain(60, eps=30.0)
    start = time.perf_counter()
    integrate_with_sensitivities(small, np.zeros(60), np.zeros(60), Omega=first_frequency(60),
                                 steps_per_period=200)
    print(f"one period (200 steps) with exact sensitivities, 60 DOF (121 columns): "
          f"{time.perf_counter() - start:.2f} s")


if __name__ == "__main__":
    main()
