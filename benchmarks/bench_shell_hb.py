"""The shell's full-system FRC-PO over [144, 153] by harmonic balance (matrix-free, Hill stability).

``contcore_hb.frc_po_hb`` on the 1320-DOF shell with ``H`` harmonics (default 5; alias-free
``N = 4 H + 1`` samples for the cubic force), the mean-tangent preconditioned GMRES corrector
and Hill exponents near 0 by shift-invert Arnoldi.  Prints per point ``Omega``,
``amp.z_out1``, ``n_unstable``, ``hb.top`` and the elapsed time, then the special points and
the totals.

Run: ``nice python benchmarks/bench_shell_hb.py [H] [max_steps]`` (about 2 GB of memory).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import attrs  # noqa: E402

from contcore import Settings, Study  # noqa: E402
from contcore_hb import frc_po_hb  # noqa: E402
from contcore_shell.shell_model import shell  # noqa: E402

SETTINGS = Settings(h0=0.05, hmin=1e-6, hmax=0.5, max_steps=400, newton_tol=1e-8, krylov_rtol=1e-8,
                    max_krylov=100)


def main(harmonics: int = 5, max_steps: int = 400):
    system = shell()
    t0 = time.perf_counter()

    def progress(run, point):
        c = point.columns
        print(f"{time.perf_counter() - t0:8.1f} s  Omega {point.params['Omega']:.5f}  amp {c['amp.z_out1']:.4e}  "
              f"unstable {c['n_unstable']}  top {c['hb.top']:.2e}", flush=True)

    with tempfile.TemporaryDirectory() as folder:
        study = Study(folder, save_every=10_000, progress=progress)
        runs = frc_po_hb(study, system, (144.0, 153.0), harmonics=harmonics, ends=("lo",),
                         settings=attrs.evolve(SETTINGS, max_steps=max_steps))
        branch = study.load(runs[0])
        elapsed = time.perf_counter() - t0
        print(f"H = {harmonics}: {branch.n_points} points in {elapsed:.0f} s; {branch.message}")
        for p in branch.special_points:
            print(f"  {p.kind:3s} Omega = {p.params['Omega']:.6f}")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:]))
