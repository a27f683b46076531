"""SSM reduction cost: two-DOF 1:2 oscillators, the curved beam, and a 1000-DOF sparse chain.

Run as ``python benchmarks/bench_ssm.py``.  Prints wall time of :func:`contcore_ssm.reduce`
(spectrum + autonomous SSM + ROM assembly; best of ``REPEAT``), the peak traced memory of one
reduction (tracemalloc, numpy allocations included), and the relative invariance residual at a
reduced amplitude ``rho`` as a sanity check of the result.

The chain: unit masses, each grounded by a unit linear spring, neighbours coupled by springs of
stiffness 0.075 with quadratic (0.5) and cubic (1.0) parts; mass 0 has a softer ground spring
(0.42) so that the lowest mode is a localised defect mode at omega ~ 0.70, well below the band
[1, 1.14] of the other 999 modes and with 2 omega, 3 omega, ... above it (no near inner or outer
resonance).  Rayleigh damping C = 0.002 M + 0.001 K.  Master mode: the defect mode, order 5,
homological equations in the sparse n x n second-order form.  ``chain-1:2``: the same chain with
two defect modes tuned to an exact 1:2 internal resonance, four-dimensional SSM at order 5
(63 sparse bordered factorisations).  ``shell``: the paper's FE shell (contcore_shell, n = 1320,
about 4.8e5 tensor nonzeros), one timed run per order.
"""

from __future__ import annotations

import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.optimize import brentq

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "plugins"), str(ROOT / "problems")]

from contcore_model import HarmonicForcing, MechanicalSystem, PolynomialTensor  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

REPEAT = 3


def two_dof() -> MechanicalSystem:
    quadratic = PolynomialTensor(n=2, rows=[0, 1], cols=[[0, 1], [0, 0]], values=[1.0, 1.0])
    return MechanicalSystem(M=np.eye(2), C=np.diag([0.005, 0.01]), K=np.diag([1.0, 4.0]),
                            nonlinearity=(quadratic,), forcing=HarmonicForcing(amplitude_cos=[1.0, 0.0]),
                            eps=0.01, outputs={"x1": 0, "x2": 1}, name="two-dof")


def chain(n: int = 1000, coupling: float = 0.075, k2: float = 0.5, k3: float = 1.0, base: float = 1.0,
          first: float = 0.42, last: float | None = None) -> MechanicalSystem:
    ground = base * np.ones(n)
    ground[0] = first
    if last is not None:
        ground[-1] = last
    main = ground + coupling * np.r_[1.0, 2.0 * np.ones(n - 2), 1.0]
    K = sp.diags_array([main, -coupling * np.ones(n - 1), -coupling * np.ones(n - 1)], offsets=[0, 1, -1],
                       format="csr")
    M = sp.eye_array(n, format="csr")
    C = 0.002 * M + 0.001 * K
    i = np.arange(n - 1)
    j = i + 1
    # spring force g(d) = k2 d^2 + k3 d^3, d = x_j - x_i, acting as +g on row j and -g on row i
    quad_cols = [np.stack(c, axis=1) for c in ((j, j), (i, j), (i, i))]
    quad_vals = [k2, -2 * k2, k2]
    cub_cols = [np.stack(c, axis=1) for c in ((j, j, j), (i, j, j), (i, i, j), (i, i, i))]
    cub_vals = [k3, -3 * k3, 3 * k3, -k3]

    def tensor(cols, vals):
        rows = np.concatenate([np.concatenate([j, i]) for _ in cols])
        c = np.concatenate([np.concatenate([cc, cc]) for cc in cols])
        v = np.concatenate([np.concatenate([vv * np.ones(n - 1), -vv * np.ones(n - 1)]) for vv in vals])
        return PolynomialTensor(n=n, rows=rows, cols=c, values=v)

    load = np.zeros(n)
    load[0] = 1.0
    return MechanicalSystem(M=M, C=C, K=K, nonlinearity=(tensor(quad_cols, quad_vals), tensor(cub_cols, cub_vals)),
                            forcing=HarmonicForcing(amplitude_cos=load), eps=0.01, outputs={"x0": 0},
                            name="chain-1000")


def tuned_chain_1to2(n: int = 1000) -> MechanicalSystem:
    """Chain with two defect modes (ground springs 0.49 at mass 0, ``g`` at mass n-1) tuned to 1:2.

    Band of the other modes: [2.3, 2.32]; ``g`` is found by root finding on omega_2 - 2 omega_1.
    """
    def detuning(g):
        K = chain(n, coupling=0.05, base=5.29, first=0.49, last=g).K
        w = np.sqrt(np.sort(spla.eigsh(sp.csc_array(K), k=2, sigma=0.0, which="LM")[0]))
        return w[1] - 2 * w[0]

    return chain(n, coupling=0.05, base=5.29, first=0.49, last=brentq(detuning, 1.5, 2.5, xtol=1e-12))


def measure(label, system, master, resonance, order, rho, repeat=REPEAT):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        rom = reduce(system, master=master, order=order, resonance=resonance)
        times.append(time.perf_counter() - start)
    tracemalloc.start()
    reduce(system, master=master, order=order, resonance=resonance)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    residual = rom.invariance_residual(rho)
    nnz = sum(t.nnz for t in system.nonlinearity)
    print(f"{label:<12} {system.n:>6} {nnz:>7} {order:>5} {min(times):>10.3f} {peak / 2**20:>10.1f} "
          f"{rho:>7.3g} {residual:>12.3e}")


def main():
    print(f"{'system':<12} {'n':>6} {'nnz(f)':>7} {'order':>5} {'time [s]':>10} {'peak [MiB]':>10} "
          f"{'rho':>7} {'inv. resid.':>12}")
    system = two_dof()
    for order in (3, 5, 7):
        measure("two-dof", system, (0, 1), (1, 2), order, 0.05)
    try:
        from contcore_beam import beam
    except ImportError:
        print("contcore_beam not importable: beam rows skipped")
    else:
        system = beam()
        for order in (3, 5, 7):
            measure("beam", system, (0, 1), (1, 2), order, 0.01)
    measure("chain-1000", chain(), (0,), (1,), 5, 0.05)
    measure("chain-1:2", tuned_chain_1to2(), (0, 1), (1, 2), 5, 0.05)
    try:
        from contcore_shell import shell
    except ImportError:
        print("contcore_shell not importable: shell rows skipped")
    else:
        system = shell()
        for order in (3, 5):
            measure("shell", system, (0, 1), (1, 2), order, 0.1, repeat=1)


if __name__ == "__main__":
    main()
