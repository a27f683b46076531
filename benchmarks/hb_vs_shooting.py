"""The shell's harmonic-balance and Newmark shooting orbits at one Omega (docs/benchmarks.md,
"HB vs shooting on the shell").

At each ``Omega`` the orbit of a stored ``frc_po_hb`` run (``bench_shell_hb.py ... FOLDER``) on
the sheet asked for starts :func:`contcore_recipes.newmark_error.newmark_check`: harmonic
balance at that fixed ``Omega`` with each ``H``, then Newton-Krylov shooting from the
orbit of the largest ``H`` with each ``N`` steps per period.  Prints per ``Omega`` the
amplitudes of ``z_out1``, the relative differences of the state at phase 0 and of the
amplitude against the largest ``H``, the order estimate ``log2(d_N / d_2N)`` and Richardson's
amplitude, and the CPU time.

Run: ``nice python benchmarks/hb_vs_shooting.py HB_RUN OMEGA:SHEET [OMEGA:SHEET ...]``, e.g.
``/tmp/s/hb3/frc_po_hb.up 145.5:3`` (``SHEET``: 1 for the first pass of the run through
``OMEGA``, 2 for the second, ...).  Settings by environment: ``HARMONICS`` (default ``3,5``),
``STEPS`` (default ``200,400``).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from contcore import Study  # noqa: E402
from contcore_hb.frc import default_length  # noqa: E402
from contcore_recipes.newmark_error import newmark_check  # noqa: E402
from contcore_shell.shell_model import shell  # noqa: E402

#: ``L`` of bench_shell_hb.py's run: 4 x frc_po_hb's default over [144, 153].
WINDOW = (144.0, 153.0)


def sheet_start(branch, omega: float, sheet: int, n: int, length: float):
    """``(coefficients (2 H + 1, n), Omega, amp.z_out1, n_unstable)`` of the stored point nearest
    ``omega`` on the ``sheet``-th pass of the run through ``omega`` (near a fold Newton at the
    fixed ``omega`` may land on the neighbouring sheet: compare the printed start with the orbit)."""
    w = branch.column("Omega")
    crossings = np.flatnonzero((w[:-1] - omega) * (w[1:] - omega) <= 0)
    if sheet > crossings.size:
        raise SystemExit(f"the run passes Omega = {omega} {crossings.size} times; no sheet {sheet}")
    k = crossings[sheet - 1]
    k = k if abs(w[k] - omega) <= abs(w[k + 1] - omega) else k + 1
    return (np.asarray(branch.solutions[k][:-2], float).reshape(-1, n) * length, float(w[k]),
            float(branch.column("amp.z_out1")[k]), int(branch.column("n_unstable")[k]))


def main(run: str, *targets):
    path = Path(run)
    branch = Study(path.parent).load(path.name)
    system = shell()
    length = 4 * default_length(system, WINDOW, system.eps)
    harmonics = tuple(int(h) for h in os.environ.get("HARMONICS", "3,5").split(","))
    steps = tuple(int(s) for s in os.environ.get("STEPS", "200,400").split(","))
    for target in targets:
        omega, sheet = float(target.split(":")[0]), int(target.split(":")[1])
        cpu0, wall0 = time.process_time(), time.perf_counter()
        start, at, amplitude, unstable = sheet_start(branch, omega, sheet, system.n, length)
        print(f"start: the stored orbit at Omega = {at:.5f}, amp {amplitude:.4e}, unstable {unstable}")
        check = newmark_check(system, omega, steps=steps, harmonics=harmonics, output="z_out1",
                              coefficients=start, length=length,
                              n_eigs=8, solver="factorised", tol=1e-10, krylov_rtol=1e-6, max_krylov=100)
        print(f"Omega = {omega} (sheet {sheet}): {time.process_time() - cpu0:.0f} s CPU, "
              f"{time.perf_counter() - wall0:.0f} s wall", flush=True)
        for b, d in zip(check.balance, check.balance_differences()):
            print(f"  HB H = {b.harmonics}: amp {b.amplitude:.7e}  hb.top {b.top:.2e}  unstable {b.n_unstable}  "
                  f"state diff to H = {check.reference.harmonics}: {d:.2e}")
        for N, a, d, da, r in zip(check.steps, check.amplitudes, check.state_differences,
                                  check.amplitude_differences, check.newton_residuals):
            print(f"  shooting N = {N}: amp {a:.7e}  state diff {d:.3e}  amp diff {da:+.3e}  residual {r:.1e}")
        print(f"  order {check.orders}  Richardson amp {check.extrapolated_amplitude:.7e} "
              f"({check.extrapolated_amplitude / check.reference.amplitude - 1:+.2e} from HB)", flush=True)


if __name__ == "__main__":
    main(*sys.argv[1:])
