"""The shell's full-system FRC-PO over [144, 153] by harmonic balance (Hill stability).

``contcore_shell.hb_frc.frc_po_balance`` (the shell's ``frc-po-full --set method=hb``:
``contcore_hb.frc_po_hb`` in the shell's setting) on the 1320-DOF shell from 144 upwards with
``H`` harmonics
(alias-free ``N = 4 H + 1`` samples for the cubic force) and the linear algebra ``solver``:

* ``factorised`` (default for this size): one sparse LU of ``Q(sigma)`` per orbit in the
  nested-dissection DOF-major order (contcore_hb.factorisation), used by Hill's shift-invert
  and as the preconditioner of the corrector's GMRES;
* ``matrix-free``: products, the mean-tangent preconditioner, GMRES inside every Hill product.

Prints per point the wall and CPU (process) time, ``Omega``, ``amp.z_out1``, ``n_unstable``,
``hb.top``, and for ``factorised`` the counts of LU factorisations, Hill eigen-solves, bordered
solves and GMRES products; then the special points and the totals.  CPU time is the number
to compare on a shared machine (wall time includes the other processes' share).

Measured (docs/benchmarks.md): ``3 600 factorised`` runs the whole window, 115 points, 4 SN and
2 NS, in 550 s of wall time (366 s CPU) at load 4-7.

Run: ``nice python benchmarks/bench_shell_hb.py [H] [max_steps] [solver] [hmax] [folder]``, e.g.
``... 3 5 factorised`` and ``... 3 5 matrix-free`` for an A/B pair of the first five steps
(about 2 GB of memory).  With ``folder`` the study is kept there (run ``frc_po_hb.up``, read
by ``examples/fig_verify_PO_z1z2.py --hb FOLDER/frc_po_hb.up``); without it, it is discarded.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import contextlib  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

from contcore import Study  # noqa: E402
from contcore_shell.hb_frc import frc_po_balance  # noqa: E402
from contcore_shell.shell_model import shell  # noqa: E402


def main(harmonics: int = 3, max_steps: int = 600, solver: str = "factorised", hmax: float = 1.0,
         folder: str | None = None):
    system = shell()
    wall0, cpu0 = time.perf_counter(), time.process_time()
    counters = {}

    def progress(run, point):
        c = point.columns
        linear = run.spec.problem.linear_solver
        extra = (f"  LU {linear.factorisations}  Hill {linear.hill_solves}  solves {linear.solves}  "
                 f"products {linear.gmres_products}") if linear is not None else ""
        counters["last"] = extra
        print(f"{time.perf_counter() - wall0:8.1f} s  cpu {time.process_time() - cpu0:7.1f} s  "
              f"Omega {point.params['Omega']:.5f}  amp {c['amp.z_out1']:.4e}  unstable {c['n_unstable']}  "
              f"top {c['hb.top']:.2e}{extra}", flush=True)

    # a kept study is written every 10 points, so that a run cut short keeps its points
    with (contextlib.nullcontext(folder) if folder else tempfile.TemporaryDirectory()) as where:
        study = Study(where, save_every=10 if folder else 10_000, progress=progress)
        runs = frc_po_balance(study, system, (144.0, 153.0), harmonics=harmonics, max_steps=max_steps,
                              hmax=hmax, solver=solver)
        branch = study.load(runs[0])
        print(f"H = {harmonics}, {solver}: {branch.n_points} points in {time.perf_counter() - wall0:.0f} s wall, "
              f"{time.process_time() - cpu0:.0f} s CPU; {branch.status}: {branch.message}")
        print(f"  counters {branch.counters if hasattr(branch, 'counters') else ''}{counters.get('last', '')}")
        for p in branch.special_points:
            print(f"  {p.kind:3s} Omega = {p.params['Omega']:.6f}")


if __name__ == "__main__":
    args = sys.argv[1:]
    main(*(int(a) for a in args[:2]), *args[2:3], *(float(a) for a in args[3:4]), *args[4:5])
