"""Attractor bifurcation diagram of the two-DOF 1:2 ROM: wall time per executor.

The SSM-reduced model of the paper's coupled oscillators (``contcore_ssm.reduce``, O(7),
eps = 0.01) is swept over 200 values of Omega in [1.0023, 1.0032] (the period-doubling and
chaos window of paper Fig. ``bif-chaos-ex1``), each value integrated for 2000 forcing periods
(1500 dropped as transient, maxima of Re z1 recorded over the last 500). Every value is an
independent job (``follow=False``: 200 jobs; with ``--follow`` the two chains up and down,
400 runs in 2 jobs). The sweep runs on one worker process, on two, and on a two-worker dask
LocalCluster; the results must be identical.

The ROM's own ``cartesian_rhs`` also evaluates the Jacobian on every call; the sweep uses
:class:`MonomialRHS`, which evaluates the same monomials and coefficients of
``rom.dynamics`` without it (checked against ``rom.cartesian.rhs`` before timing).

Run: ``python benchmarks/bench_attractors.py [n_values] [--follow]``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import attrs
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "plugins"), str(ROOT / "problems")]

from contcore_dynamics import (  # noqa: E402
    DaskExecutor,
    Observable,
    attractor_diagram,
    process_pool,
)
from contcore_model.vector_field import VectorField  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_ssm import reduce  # noqa: E402


@attrs.frozen(eq=False)
class MonomialRHS:
    """``z_i' = (lambda_i - i m_i Omega) z_i + sum_k beta_k p^{e_k} + eps r_i`` in Cartesian form.

    ``p = (z_1, conj z_1, z_2, conj z_2)``; the coefficients are summed into their equations by
    one ``(M, T)`` matrix.
    """

    dynamics: object
    gather: np.ndarray = attrs.field(init=False)

    def __attrs_post_init__(self):
        d = self.dynamics
        gather = np.zeros((d.lam.size, d.mode.size), complex)
        gather[d.mode, np.arange(d.mode.size)] = d.beta
        object.__setattr__(self, "gather", gather)

    def rhs(self, x, p):
        d = self.dynamics
        x = np.asarray(x, float)
        tail = (1,) * (x.ndim - 1)
        z = x[0::2] + 1j * x[1::2]
        pz = np.empty((2 * z.shape[0],) + z.shape[1:], complex)
        pz[0::2], pz[1::2] = z, np.conj(z)
        mon = np.prod(pz[None] ** d.exponents.reshape(d.exponents.shape + tail), axis=1)
        zdot = self.gather @ mon + (d.lam - 1j * d.resonance * p[0]).reshape((-1,) + tail) * z
        zdot = zdot + p[1] * d.r.reshape((-1,) + tail)
        out = np.empty(x.shape)
        out[0::2], out[1::2] = zdot.real, zdot.imag
        return out


def rom_field():
    rom = reduce(two_dof(eps=0.01), master=(0, 1), order=7, resonance=(1, 2))
    fast = VectorField(dim=4, parameters=("Omega", "eps"), f=MonomialRHS(rom.dynamics).rhs,
                       period_parameter="Omega", state_names=rom.cartesian.state_names,
                       name="two-DOF ROM O(7)")
    x = np.random.default_rng(0).standard_normal((4, 5)) * 0.2
    p = np.array([1.0027, 0.01])
    assert np.allclose(fast.rhs(x, p), rom.cartesian.rhs(x, p), rtol=1e-12, atol=1e-14)
    return fast


def sweep(field, values, executor, follow):
    return attractor_diagram(field, [1.0027, 0.01], "Omega", values, [[0.01, 0.0, 0.0, 0.0]],
                             Observable.component(0, 4, name="Re z1"), n_transient=1500,
                             n_record=500, follow=follow, executor=executor, rtol=1e-8, atol=1e-10)


def fingerprint(diagram):
    return [(b.direction, s.value, s.points.tobytes()) for b in diagram.branches for s in b.samples]


def main(n_values: int = 200, follow: bool = False) -> None:
    field = rom_field()
    values = np.linspace(1.0023, 1.0032, n_values)
    rows, reference = [], None
    for label, make in (("process pool, 1 worker", lambda: process_pool(1)),
                        ("process pool, 2 workers", lambda: process_pool(2)),
                        ("dask LocalCluster, 2 workers", lambda: DaskExecutor(workers=2))):
        start = time.perf_counter()
        with make() as executor:
            ready = time.perf_counter()
            diagram = sweep(field, values, executor, follow)
        end = time.perf_counter()
        same = reference is None or fingerprint(diagram) == reference
        reference = reference or fingerprint(diagram)
        rows.append((label, end - start, ready - start, same))
    mode = "followed up and down (2 jobs)" if follow else f"independent ({n_values} jobs)"
    print(f"attractor diagram: {n_values} values, {mode}, 2000 forcing periods per run")
    print(f"{'executor':32s} {'wall [s]':>10s} {'startup [s]':>12s} {'identical':>10s}")
    for label, wall, startup, same in rows:
        print(f"{label:32s} {wall:10.1f} {startup:12.2f} {str(same):>10s}")
    counts = [s.n_distinct for b in diagram.branches if b.direction in ("up", "none")
              for s in b.samples]
    print("distinct maxima per value:", counts)


if __name__ == "__main__":
    numbers = [a for a in sys.argv[1:] if a.isdigit()]
    main(int(numbers[0]) if numbers else 200, follow="--follow" in sys.argv)
