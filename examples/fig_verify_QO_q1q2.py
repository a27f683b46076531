"""Paper Fig. verify QO_q1q2: FRC-QO of the curved beam, SSM vs full-system invariant tori.

Curved beam (eq. system 2, eps = 0.01), O(3) reduced model. The FRC-QO from HB1 (magenta,
solid stable, dashed unstable, as in Fig. HB2po_q1_q2) gives ``||q_i||_inf`` over each predicted
torus. At several of its points the full model's torus is computed independently: its section
is the invariant circle of the full period-2 pi / Omega map (Fourier collocation, m
harmonics, Newton from the ROM's section; :mod:`contcore_dynamics.invariant_circle`, our
counterpart of COCO's Tor toolbox), swept over one forcing period by the full flow; its
``max |q_i|`` is plotted as a black circle.

Run ``python examples/fig_verify_QO_q1q2.py --out figures`` (about 3 minutes on 2 cores: the
whole FRC-QO, 16 tori with m = 20); ``--quick`` stops the FRC-QO after 60 steps (past its first
fold) and computes 3 tori with m = 12 (about 25 s).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import numpy as np

from contcore.plotting import plot_branch, save_figure
from contcore_beam import beam
from contcore_recipes import frc_po, frc_qo
from contcore_recipes.figures import fresh_study, window_maximum
from contcore_recipes.frc import QO_SETTINGS
from contcore_recipes.torus_verification import full_torus, torus_amplitudes
from contcore_recipes.validation import cycle_samples
from contcore_ssm import reduce

EPS = 0.01
OMEGA_RANGE = (39.2, 39.7)
WINDOW = (39.44, 39.52)
OUTPUTS = ("q1", "q2")
N_CYCLE = 512  # samples per cycle of the ROM's dense torus amplitude at the checked points


def checked_points(branch, count: int, margin: int = 5) -> list:
    """``count`` indices spread evenly along ``branch``, each >= ``margin`` points from any special point."""
    events = np.array([p.index for p in branch.special_points])
    ok = np.array([k for k in range(branch.n_points) if np.min(np.abs(events - k)) >= margin])
    targets = np.linspace(0, branch.n_points - 1, count + 2)[1:-1]
    return sorted({int(ok[np.argmin(np.abs(ok - t))]) for t in targets})


def rom_amplitudes(rom, branch, index: int) -> dict:
    """``max |q_i|`` over the predicted torus of cycle ``index``, sampled densely."""
    period = float(branch.column("T")[index])
    states = cycle_samples(rom, branch, index, N_CYCLE)
    return rom.torus_amplitudes(OUTPUTS, np.arange(N_CYCLE) * period / N_CYCLE, states,
                                float(branch.column("Omega")[index]), float(branch.column("eps")[index]),
                                period=period, n_phase=257)


def main(out_dir, quick: bool = False) -> dict:
    """Write ``verify_QO_q1q2_q1.png`` and ``_q2.png``; return them, the checked points'
    Omega, the ROM and full torus amplitudes, and their relative differences."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    system = beam(eps=EPS)
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_verify_QO_q1q2")
    po = frc_po(study, rom, OMEGA_RANGE, outputs=OUTPUTS)
    settings = attrs.evolve(QO_SETTINGS, max_steps=60) if quick else QO_SETTINGS
    # a first cycle of 3e-3 so that the full run ends at HB2 (tests/problems/beam/test_tori_vs_simulation.py)
    qo = frc_qo(study, rom, "frc_po", amplitude=3e-3, collapse=4e-3, settings=settings, outputs=OUTPUTS)
    n_modes = 12 if quick else 20
    points = checked_points(qo, 3 if quick else 16)
    omega, rom_amp, full_amp, residual = [], [], [], []
    for index in points:
        circle, prediction = full_torus(rom, qo, index, n_modes=n_modes)
        omega.append(prediction["Omega"])
        full_amp.append(torus_amplitudes(system, prediction["map"], circle, OUTPUTS))
        rom_amp.append(rom_amplitudes(rom, qo, index))
        residual.append(circle.residual)
    figures = []
    for output in OUTPUTS:
        ax = plot_branch(po, "Omega", f"amp.{output}", color="b", label="periodic (SSM)", markers=False)
        plot_branch(qo, "Omega", f"amp.{output}", ax=ax, color="m", label="quasi-periodic (SSM)", markers=False)
        ax.plot(omega, [a[output] for a in full_amp], "o", color="k", markerfacecolor="none", markersize=7,
                label=f"full system, invariant tori (m = {n_modes})")
        ax.set_xlim(*WINDOW)
        ax.set_ylim(0.0, 1.1 * window_maximum((po, qo), f"amp.{output}", WINDOW))
        ax.set_xlabel(r"$\Omega$")
        ax.set_ylabel(rf"$\Vert q_{output[1:]} \Vert_\infty$")
        ax.legend(loc="lower right", fontsize=8)
        ax.set_title("FRC-QO, curved beam, $\\epsilon$ = 0.01, O(3) vs full tori")
        path = out / f"verify_QO_q1q2_{output}.png"
        save_figure(ax, path)
        figures.append(path)
    difference = {o: np.array([abs(f[o] - r[o]) / r[o] for f, r in zip(full_amp, rom_amp)]) for o in OUTPUTS}
    return {"figures": figures, "Omega": np.array(omega), "indices": points, "rom_amplitudes": rom_amp,
            "full_amplitudes": full_amp, "relative_difference": difference, "circle_residuals": residual,
            "n_modes": n_modes}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNGs and the study")
    parser.add_argument("--quick", action="store_true", help="60 FRC-QO steps, 3 tori")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    for k, w in enumerate(result["Omega"]):
        print(f"Omega = {w:.6f}: " + ", ".join(
            f"{o} ROM {result['rom_amplitudes'][k][o]:.6f} full {result['full_amplitudes'][k][o]:.6f}"
            for o in OUTPUTS))
    print("largest relative difference:", {o: f"{d.max():.2e}" for o, d in result["relative_difference"].items()})
