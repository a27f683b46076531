"""Paper Fig. verify PO_z1z2: the shell's FRC-PO by SSM against the full system.

Lines: the O(5) SSM prediction over Omega in [144, 153] (solid stable, dashed unstable, as in
Fig. ep_z1_z2). Markers: periodic orbits of the 1320-DOF model, circles stable, squares
unstable, computed by one of

* ``--method shooting`` (default, the paper's reference): Newmark shooting (200 steps per
  period) continued in Omega by contcore's atlas with the matrix-free Krylov corrector
  (contcore_shell.full_frc.frc_po_shooting; the dominant Floquet multipliers of the exact
  discrete monodromy by ARPACK, each with a residual bound). The shooting orbits carry Newmark's O(h^2) error: near 144 the response's
  sensitivity to the frequency makes it about 1e-2 at 100 steps per period and 2.5e-3 at 200
  (the paper's choice);
* ``--method hb``: harmonic balance with ``--harmonics`` H (contcore_hb.frc_po_hb, one sparse
  LU per orbit in a nested-dissection order; stability by Hill's method, the exponents
  nearest the imaginary axis by shift-invert).

The paper's reference took about two days; the timing of this run is returned and printed.
Run ``python examples/fig_verify_PO_z1z2.py --out figures [--method hb]`` (about an hour on
2 cores for shooting; see docs/benchmarks.md for harmonic balance); ``--quick`` takes two
continuation steps from 144 only (a few minutes).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import attrs
import numpy as np

from contcore.plotting import plot_branch, save_figure
from contcore_hb import frc_po_hb
from contcore_hb.frc import HB_SETTINGS, default_length
from contcore_recipes.figures import fresh_study
from contcore_recipes.frc import PO_SETTINGS, frc_po
from contcore_recipes.full_system import frc_gap
from contcore_shell import shell
from contcore_shell.full_frc import SHOOTING_SETTINGS, frc_po_shooting
from contcore_ssm import reduce

OUTPUTS = ("z_out1", "z_out2")
LABELS = {"z_out1": r"$\Vert z_{out,1} \Vert_\infty$ [m]", "z_out2": r"$\Vert z_{out,2} \Vert_\infty$ [m]"}


#: How the full system's orbits were computed, as the figure names it.
METHODS = {"shooting": "shooting", "hb": "harmonic balance"}


def axes(po, full, output: str, method: str = "shooting", harmonics: int | None = None):
    """The axes of one output: the ROM's FRC-PO (lines) and the full system's orbits (markers)."""
    name = METHODS[method]
    stable = full.column("n_unstable") == 0
    ax = plot_branch(po, "Omega", f"amp.{output}", color="b", label="SSM O(5)", markers=False)
    omega, amp = full.column("Omega"), full.column(f"amp.{output}")
    ax.plot(omega[stable], amp[stable], "o", mfc="none", color="k", ms=5, label=f"{name}, stable")
    ax.plot(omega[~stable], amp[~stable], "s", mfc="none", color="r", ms=5, label=f"{name}, unstable")
    ax.set_xlabel(r"$\Omega$ [rad/s]")
    ax.set_ylabel(LABELS[output])
    detail = f" (H = {harmonics})" if method == "hb" and harmonics is not None else ""
    ax.set_title(f"FRC-PO of the shell: SSM O(5) vs full-system {name}{detail}")
    ax.legend(loc="best", fontsize=8)
    return ax


def draw(out: Path, po, full, method: str = "shooting", harmonics: int | None = None) -> list:
    """One PNG per output (:func:`axes`)."""
    figures = []
    for output in OUTPUTS:
        ax = axes(po, full, output, method, harmonics)
        path = out / f"verify_PO_z1z2_{output}.png"
        save_figure(ax, path)
        figures.append(path)
    return figures


def main(out_dir, quick: bool = False) -> dict:
    """The paper's figure with full-system shooting (:func:`compute`)."""
    return compute(out_dir, quick)


def compute(out_dir, quick: bool = False, method: str = "shooting", harmonics: int = 3) -> dict:
    """Write ``verify_PO_z1z2_<output>.png``; return the full points, their gaps to the ROM and timings.

    ``method``: ``"shooting"`` or ``"hb"`` (with ``harmonics``) for the full system.
    """
    if method not in METHODS:
        raise ValueError(f"method {method!r}: choose one of {sorted(METHODS)}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    window = (144.0, 144.5) if quick else (144.0, 153.0)
    system = shell()
    study = fresh_study(out / "study_verify_PO_z1z2")
    started = time.perf_counter()
    rom = reduce(system, master=(0, 1), order=5, resonance=(1, 2), gauge="ssmtool")
    po = frc_po(study, rom, (144.0, 153.0), settings=PO_SETTINGS, name="frc_po", outputs=OUTPUTS)
    ssm_seconds = time.perf_counter() - started
    started = time.perf_counter()
    if method == "shooting":
        settings = attrs.evolve(SHOOTING_SETTINGS, max_steps=2) if quick else SHOOTING_SETTINGS
        runs = frc_po_shooting(study, system, window, steps_per_period=200, settings=settings)
    else:
        settings = attrs.evolve(HB_SETTINGS, h0=0.05, hmax=1.0, max_steps=2 if quick else HB_SETTINGS.max_steps)
        # the peak is two decades above the response at 144: L = 4 x the default keeps the steps long
        length = 4 * default_length(system, window, system.eps)
        runs = frc_po_hb(study, system, window, harmonics=harmonics, n_eigs=8, length=length, settings=settings,
                         ends=("lo",))
    shooting_seconds = time.perf_counter() - started
    full = study.load(runs[0])
    figures = draw(out, po, full, method, harmonics)
    gaps = [frc_gap(po, "amp.z_out1", w, a) for w, a in zip(full.column("Omega"), full.column("amp.z_out1"))]
    return {"figures": figures, "Omega": full.column("Omega"), "gaps": np.array(gaps),
            "full_stable": full.column("n_unstable") == 0, "rom": po, "full": full,
            "full_special": [(p.kind, p.params["Omega"]) for p in full.special_points if p.kind != "EP"],
            "rom_special": [(p.kind, p.params["Omega"]) for p in po.special_points if p.kind in ("SN", "HB")],
            "ssm_seconds": ssm_seconds, "shooting_seconds": shooting_seconds, "message": full.message}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings")
    parser.add_argument("--method", choices=sorted(METHODS), default="shooting", help="full-system method")
    parser.add_argument("--harmonics", type=int, default=3, help="harmonics of --method hb")
    args = parser.parse_args()
    result = compute(args.out, quick=args.quick, method=args.method, harmonics=args.harmonics)
    print(f"SSM reduction + FRC-PO {result['ssm_seconds']:.1f} s; {args.method} FRC {result['shooting_seconds']:.1f} s "
          f"({result['full'].n_points} points; {result['message']})")
    print(f"amplitude gap to the ROM curve: max {np.max(result['gaps']):.2e}, median {np.median(result['gaps']):.2e}")
    print("ROM special points:", ", ".join(f"{k} {w:.4f}" for k, w in result["rom_special"]))
    print("full special points:", ", ".join(f"{k} {w:.4f}" for k, w in result["full_special"]))
