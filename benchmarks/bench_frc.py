"""Benchmark: forced-response curves of the paper's two-dof and beam systems (issue 5).

Cases (each timed from the system definition to the finished branch, amplitude columns included):

* beam FRC-PO by SSM: ``reduce`` at O(3) + ``frc_po`` over ``Omega in [39.2, 39.7]`` (paper: 20 s);
* beam FRC-PO of the full 10-dimensional Galerkin model by forced collocation (``contcore_po``,
  ntst = 20, ncol = 4, from the linear response at 39.2; paper: 9 min with COCO's po toolbox);
* beam FRC-QO by SSM: ``frc_qo`` from HB1 until the cycles collapse at HB2 (paper: 10 min);
  first cycle of size 3e-3 and collapse threshold 4e-3 (with the defaults the run steps over
  the collapse at HB2, see docs/problems/beam.md, Validation);
* two-dof FRC-PO by SSM over ``[0.7, 1.1]`` and FRC-QO from HB1 (recipe defaults).

Run: ``python benchmarks/bench_frc.py``; prints a markdown table with the date and machine.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import datetime  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "plugins"), str(ROOT / "problems")]

from contcore import Settings, Study, continuation  # noqa: E402
from contcore_beam import beam  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_po import forced_periodic_orbit  # noqa: E402
from contcore_recipes import frc_po, frc_qo  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

BEAM_RANGE = (39.2, 39.7)
TWO_DOF_RANGE = (0.7, 1.1)


def linear_response_samples(system, omega, m=64):
    """``(x, x')`` of the linear forced response at ``m`` times over one forcing period."""
    M, C, K = (np.asarray(a.toarray() if hasattr(a, "toarray") else a) for a in (system.M, system.C, system.K))
    X = np.linalg.solve(K - omega**2 * M + 1j * omega * C, system.eps * np.asarray(system.forcing.amplitude_cos))
    phase = np.exp(1j * omega * np.arange(m) * 2 * np.pi / omega / m)
    return np.vstack([np.outer(X, phase).real, np.outer(1j * omega * X, phase).real])


def counts(branch, kinds):
    return ", ".join(f"{len(branch.special(k))} {k}" for k in kinds)


def ssm_po(folder, system, omega_range):
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2))
    study = Study(folder)
    return rom, study, frc_po(study, rom, omega_range)


def beam_full_po():
    system = beam()
    problem = forced_periodic_orbit(system.first_order_field(), linear_response_samples(system, BEAM_RANGE[0]),
                                    [BEAM_RANGE[0], system.eps], ntst=20, ncol=4)
    return continuation(problem, active=("Omega",), bounds={"Omega": BEAM_RANGE},
                        settings=Settings(h0=0.01, hmax=0.5, directions=(1,), max_steps=3000))


def timed(fn):
    start = time.perf_counter()
    result = fn()
    return time.perf_counter() - start, result


def main():
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        seconds, (rom, study, po) = timed(lambda: ssm_po(tmp / "beam", beam(), BEAM_RANGE))
        rows.append(("beam FRC-PO, SSM O(3)", "20 s", "< 2 s", seconds, po.n_points, counts(po, ("SN", "HB"))))
        seconds, full = timed(beam_full_po)
        rows.append(("beam FRC-PO, full collocation", "9 min", "< 60 s", seconds, full.n_points,
                     counts(full, ("SN", "BP", "NS"))))
        seconds, qo = timed(lambda: frc_qo(study, rom, "frc_po", amplitude=3e-3, collapse=4e-3))
        rows.append(("beam FRC-QO, SSM O(3)", "10 min", "< 60 s", seconds, qo.n_points, counts(qo, ("PD", "SN", "EP"))))
        seconds, (rom, study, po) = timed(lambda: ssm_po(tmp / "two_dof", two_dof(), TWO_DOF_RANGE))
        rows.append(("two-dof FRC-PO, SSM O(3)", "-", "-", seconds, po.n_points, counts(po, ("SN", "HB"))))
        seconds, qo = timed(lambda: frc_qo(study, rom, "frc_po"))
        rows.append(("two-dof FRC-QO, SSM O(3)", "-", "-", seconds, qo.n_points, counts(qo, ("PD", "SN", "EP"))))
    print(f"bench_frc, {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, "
          f"{platform.node()} ({platform.processor() or platform.machine()}, {os.cpu_count()} cores), "
          f"Python {platform.python_version()}\n")
    print("| case | paper | target | time [s] | points | special points |")
    print("|------|-------|--------|----------|--------|----------------|")
    for name, paper, target, seconds, points, special in rows:
        print(f"| {name} | {paper} | {target} | {seconds:.1f} | {points} | {special} |")


if __name__ == "__main__":
    main()
