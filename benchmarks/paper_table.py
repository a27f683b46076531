"""The stages the paper times, measured with contcore on this machine.

Writes the markdown table of ``docs/benchmarks.md`` (stage, paper's time, contcore's wall
time, what was computed). Run: ``python benchmarks/paper_table.py [--skip-shell] [--skip-shooting]``
(the full-system shooting FRC of the shell takes about an hour on 2 cores).
Each stage runs the same recipe functions the CLI uses, into a temporary study.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import datetime  # noqa: E402
import platform  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from contcore import Study  # noqa: E402
from contcore_beam import beam  # noqa: E402
from contcore_recipes import frc_po, frc_qo  # noqa: E402
from contcore_recipes.full_system import frc_po_full  # noqa: E402
from contcore_ssm import reduce  # noqa: E402


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def count(branches, kind):
    return sum(len(b.special(kind)) for b in branches)


def beam_stages(folder):
    rows = []
    study = Study(folder / "beam")
    t_rom, rom = timed(lambda: reduce(beam(), master=(0, 1), order=3, resonance=(1, 2)))
    t_po, po = timed(lambda: frc_po(study, rom, (39.2, 39.7), outputs=("q1", "q2")))
    rows.append(("beam FRC-PO by SSM (O(3), Omega in [39.2, 39.7])", "20 s", t_rom + t_po,
                 f"SSM {t_rom:.2f} s + {po.n_points} points, {count([po], 'SN')} SN, {count([po], 'HB')} HB"))
    t_full, runs = timed(lambda: frc_po_full(study, beam(), (39.2, 39.7)))
    full = [study.load(r) for r in runs]
    rows.append(("beam FRC-PO by full-system collocation", "9 min", t_full,
                 f"{sum(b.n_points for b in full)} points, {count(full, 'SN')} SN, {count(full, 'NS')} NS"))
    t_qo, qo = timed(lambda: frc_qo(study, rom, "frc_po", outputs=("q1", "q2")))
    rows.append(("beam FRC-QO by SSM (HB1 to HB2)", "10 min", t_qo,
                 f"{qo.n_points} points, {count([qo], 'PD')} PD, {count([qo], 'SN')} SN; {qo.message[:60]}"))
    return rows


def shell_stages(folder, shooting=True):
    from contcore_dynamics import integrate_mechanical
    from contcore_shell import shell
    from contcore_shell.full_frc import frc_po_shooting

    rows = []
    study = Study(folder / "shell")
    t_model, system = timed(shell)
    t_rom, rom = timed(lambda: reduce(system, master=(0, 1), order=5, resonance=(1, 2)))
    t_po, po = timed(lambda: frc_po(study, rom, (144.0, 153.0), outputs=("z_out1", "z_out2")))
    rows.append(("shell FRC-PO by SSM (O(5), Omega in [144, 153])", "1 min", t_rom + t_po,
                 f"model {t_model:.1f} s (not counted), SSM O(5) {t_rom:.1f} s, {po.n_points} points, "
                 f"{count([po], 'SN')} SN, {count([po], 'HB')} HB"))
    study03 = Study(folder / "shell03")
    eps = 0.03
    t_po3, _ = timed(lambda: frc_po(study03, rom, (144.0, 153.0), eps=eps, outputs=("z_out1", "z_out2")))
    t_qo, qo = timed(lambda: frc_qo(study03, rom, "frc_po", outputs=("z_out1", "z_out2")))
    rows.append(("shell FRC-QO by SSM (eps = 0.03)", "< 4 min", t_qo,
                 f"{qo.n_points} points, {count([qo], 'PD')} PD, {count([qo], 'SN')} SN (after FRC-PO {t_po3:.1f} s)"))
    n = system.n
    steps = 500
    t_sim, _ = timed(lambda: integrate_mechanical(system, np.zeros(n), np.zeros(n), Omega=149.0,
                                                  n_periods=1.0, steps_per_period=steps, eps=eps))
    rate = steps / t_sim
    total = 4500 * 500 / rate
    rows.append(("shell forward simulation (4500 periods x 500 steps)", "about 5 days", total,
                 f"{rate:.0f} steps/s measured over 500 steps, extrapolated"))
    if shooting:
        t_shoot, runs = timed(lambda: frc_po_shooting(study, system, (144.0, 153.0)))
        full = study.load(runs[0])
        rows.append(("shell FRC-PO by full-system shooting (Newmark, 200 steps/period)", "about 2 days", t_shoot,
                     f"{full.n_points} points, {count([full], 'SN')} SN, {count([full], 'NS')} NS, "
                     f"{full.settings['work']['krylov_iterations']} GMRES products; {full.message[:60]}"))
    return rows


def fmt(seconds):
    if seconds < 120:
        return f"{seconds:.1f} s"
    if seconds < 7200:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-shell", action="store_true")
    parser.add_argument("--skip-shooting", action="store_true", help="skip the hour-long shooting FRC")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        rows = beam_stages(folder)
        if not args.skip_shell:
            rows += shell_stages(folder, shooting=not args.skip_shooting)
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    print(f"Measured {stamp} on {platform.node()} ({platform.machine()}, {os.cpu_count()} cores, "
          f"python {platform.python_version()}), OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}\n")
    print("| stage | paper | contcore | what was computed |")
    print("|---|---|---|---|")
    for stage, paper, seconds, what in rows:
        print(f"| {stage} | {paper} | {fmt(seconds)} | {what} |")


if __name__ == "__main__":
    main()
