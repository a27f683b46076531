"""Kernel benchmark: the 1-D Bratu problem with 10,000 unknowns, 200 continuation steps.

``u'' + lam e^u = 0`` by central differences; equilibria continued with the ep plugin
(SN/HB stability tests through sparse LU and shift-invert Arnoldi). Prints the work
counters and wall time. Run: ``python benchmarks/bench_kernel.py``.
"""

import os

# Level-1 BLAS on 10^4-vectors is slower threaded than serial on a loaded 2-core machine.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy.sparse as sp  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "plugins")]

from contcore import Settings, continuation  # noqa: E402
from contcore_model import VectorField  # noqa: E402
from contcore_ep import equilibrium_problem  # noqa: E402


def bratu(n):
    h = 1.0 / (n + 1)
    lap = sp.diags([np.ones(n - 1), -2 * np.ones(n), np.ones(n - 1)], [-1, 0, 1], format="csr") / h**2
    return VectorField(
        dim=n, parameters=("lam",),
        f=lambda x, p: lap @ x + p[0] * np.exp(x),
        dfdx=lambda x, p: sp.csr_array(lap + sp.diags(p[0] * np.exp(x))),
        dfdp=lambda x, p: np.exp(x).reshape(-1, 1),
        name=f"bratu{n}",
    )


def run(n=10_000, steps=200, stability=True):
    problem = equilibrium_problem(bratu(n), np.zeros(n), [0.0], stability=stability)
    t0 = time.perf_counter()
    br = continuation(problem, ["lam"], settings=Settings(h0=0.5, hmax=5.0, max_steps=steps, directions=(1,)))
    wall = time.perf_counter() - t0
    work = br.settings["work"]
    sn = [round(s.params["lam"], 6) for s in br.special("SN")]
    return wall, work, sn, br.n_points


if __name__ == "__main__":
    print(f"# {platform.node()} {platform.processor() or platform.machine()}, python {platform.python_version()}")
    print("| case | points | Jacobians | LU | Newton its | wall (s) | SN (lam) |")
    print("|---|---|---|---|---|---|---|")
    for stability in (False, True):
        wall, work, sn, npts = run(stability=stability)
        label = "Bratu n=10000, 200 steps" + (" + SN/HB tests" if stability else "")
        print(f"| {label} | {npts} | {work['jacobians']} | {work['factorizations']} | "
              f"{work['newton_iterations']} | {wall:.2f} | {sn} |")
