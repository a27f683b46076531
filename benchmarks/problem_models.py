"""Cost of building the problem models and evaluating their nonlinear forces.

Run as ``python benchmarks/problem_models.py``; prints one row per model: build time, time of
one internal-force evaluation on a batch of 1000 states (per state), number of tensor terms,
and for the beam the time of ``tune_a0``.
"""

from __future__ import annotations

import sys
import timeit
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "plugins"), str(ROOT / "problems")]

import numpy as np  # noqa: E402

from contcore_beam import beam, tune_a0  # noqa: E402
from contcore_oscillators import two_dof  # noqa: E402

BATCH = 1000


def _best(fn, repeat=5, number=3):
    return min(timeit.repeat(fn, repeat=repeat, number=number)) / number


def _row(label, build, tune=None):
    system = build()
    x = np.random.default_rng(0).normal(size=(system.n, BATCH))
    v = np.zeros_like(x)
    t_build = _best(build)
    t_force = _best(lambda: system.internal_force(x, v)) / BATCH
    terms = sum(t.nnz for t in system.nonlinearity)
    t_tune = f"{_best(tune, repeat=3, number=1) * 1e3:9.2f}" if tune else f"{'-':>9}"
    print(f"{label:<12}{system.n:>4}{terms:>7}{t_build * 1e3:>11.3f}{t_force * 1e6:>13.3f}{t_tune:>11}")


def main():
    print(f"{'model':<12}{'n':>4}{'terms':>7}{'build ms':>11}{'force us/st':>13}{'tune ms':>11}")
    _row("two-dof", two_dof)
    for n in (5, 10, 20, 40):
        _row(f"beam n={n}", lambda n=n: beam(n=n), lambda n=n: tune_a0(n=n))


if __name__ == "__main__":
    main()
