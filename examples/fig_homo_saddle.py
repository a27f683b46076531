"""Paper Fig. homo_saddle: sections of tori approaching the homoclinic orbit (two-dof, eps = 0.03).

Two coupled oscillators, O(3) reduced model in the paper's (SSMTool's) gauge with the forced
terms of the SSM to eps q^2 (``forcing_order=2``: at leading order this gauge's ROM misses the
full system's rotation number by 14 %, see docs/fidelity.md), eps = 0.03. The ROM cycles born at HB1 are
continued (adapted mesh) up to the period T_s = 5000 of the homoclinic orbit (as in Fig.
homo_x1); cycles labelled at T_s = 350, 450, 600, 800, 1200 on the final approach to
point A, and the last one, are mapped to the section t = 0 mod 2 pi / Omega of the full
system: closed invariant curves of the period-2 pi / Omega map, projected on (x2, x2')
(upper panel) and (x1, x1') (lower). Omega increases towards Omega_homo and the curves
sharpen into the homoclinic loop with a kink at the saddle fixed point (red cross, zoomed
in the insets): the ROM's unstable fixed point at Omega_homo, periodic orbit B of the full
system, computed by Newton's method. Red circles: the full system's own invariant circle
at the first sample's Omega (Fourier collocation of the period map and Newton,
contcore_dynamics.invariant_circle, started from the ROM curve). The paper samples Omega from 0.9952 to
Omega_homo = 0.9963; here point A is at 0.99731.

Run ``python examples/fig_homo_saddle.py --out figures`` (about 1.5 minutes on 2 cores);
``--quick`` ends the approach at T_s = 1000 (Omega within 1e-6 of the T_s = 5000 value)
with samples at 350, 450, 600, 800.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.homoclinic_tori import (  # noqa: E402
    distance_to_curve,
    full_system_circle,
    homoclinic_approach,
    saddle_fixed_point,
    section_curve,
)
from contcore_ssm import reduce  # noqa: E402

EPS = 0.03
SAMPLE_PERIODS = (350.0, 450.0, 600.0, 800.0, 1200.0)
N_MODES = 40  # Fourier harmonics of the full system's invariant circle


def main(out_dir, quick: bool = False) -> dict:
    """Write ``homo_saddle.png``; return it with the sampled Omega, T_s and curve-to-saddle distances."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(two_dof(eps=EPS), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool", forcing_order=2)
    period = 1000.0 if quick else 5000.0
    approach = homoclinic_approach(fresh_study(out / "study_homo_saddle"), rom, period=period,
                                   sample_periods=[t for t in SAMPLE_PERIODS if t < period])
    curves = [section_curve(rom, q) for q in approach.samples]
    omegas = np.array([q.params["Omega"] for q in approach.samples])
    periods = np.array([q.params["T"] for q in approach.samples])
    omega_homo = float(omegas[-1])
    saddle = saddle_fixed_point(rom, approach.po, omega_homo, EPS)
    saddle_section = rom.poincare_points(saddle[:, None], omega_homo, EPS)[:, 0]
    distances = np.array([distance_to_curve(c, saddle_section) for c in curves])
    # the full system's own invariant circle at the first sample (farthest from A), by Newton
    circle, rho_rom = full_system_circle(rom, approach.samples[0], n_modes=N_MODES)
    full_points = circle.sample(200)
    circle_distance = max(distance_to_curve(curves[0], z) for z in full_points.T)

    fig, axes = plt.subplots(2, 1, figsize=(5.5, 8))
    shades = plt.cm.cool(np.linspace(0.0, 0.8, len(curves) - 1))
    for ax, (i, j, name) in zip(axes, ((1, 3, "x_2"), (0, 2, "x_1"))):
        for c, q, colour in zip(curves[:-1], approach.samples[:-1], shades):
            ax.plot(c[i], c[j], "-", color=colour, lw=0.9,
                    label=rf"$\Omega$ = {q.params['Omega']:.5f} ($T_s$ = {q.params['T']:.0f})")
        ax.plot(curves[-1][i], curves[-1][j], "-", color="k", lw=1.4,
                label=rf"homo orbit, $\Omega_{{homo}}$ = {omega_homo:.5f} ($T_s$ = {periods[-1]:.0f})")
        ax.plot(saddle_section[i], saddle_section[j], "x", color="r", ms=9, mew=2, label="saddle fixed point")
        ax.plot(full_points[i, ::2], full_points[j, ::2], "o", color="r", mfc="none", ms=3, mew=0.6,
                label=rf"full system, invariant circle at $\Omega$ = {omegas[0]:.5f}")
        ax.set_xlabel(rf"${name}$")
        ax.set_ylabel(rf"$\dot {name}$")
        # zoom on the saddle: the homoclinic curve's kink
        zoom = ax.inset_axes([0.68, 0.68, 0.3, 0.3])
        for c, colour in zip(curves, [*shades, "k"]):
            zoom.plot(c[i], c[j], "-", color=colour, lw=0.9)
        zoom.plot(saddle_section[i], saddle_section[j], "x", color="r", ms=7, mew=1.5)
        half = 0.06 * max(np.ptp(curves[-1][i]), np.ptp(curves[-1][j]))
        zoom.set_xlim(saddle_section[i] - half, saddle_section[i] + half)
        zoom.set_ylim(saddle_section[j] - half, saddle_section[j] + half)
        zoom.tick_params(labelsize=6)
    axes[0].legend(fontsize=6.5, loc="lower left")
    axes[0].set_title(rf"period-$2\pi/\Omega$ map, $\epsilon$ = {EPS}, O(3): $\Omega \to \Omega_A$", fontsize=10)
    path = out / "homo_saddle.png"
    save_figure(fig, path)
    return {"figures": [path], "Omega": omegas, "T": periods, "Omega_homo": omega_homo,
            "saddle": saddle, "saddle_section": saddle_section, "distance_to_saddle": distances,
            "curve_size": float(np.ptp(curves[-1], axis=1).max()), "curves": curves,
            "rho_rom": rho_rom, "rho_full": float(circle.rho), "full_circle_distance": float(circle_distance),
            "first_curve_size": float(np.ptp(curves[0], axis=1).max())}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="approach ends at T_s = 1000")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    for w, t, d in zip(result["Omega"], result["T"], result["distance_to_saddle"]):
        print(f"Omega = {w:.6f}, T_s = {t:7.1f}: section curve within {d:.2e} of the saddle")
    print(f"full-system invariant circle at Omega = {result['Omega'][0]:.6f}: rotation number "
          f"{result['rho_full']:.6f} (ROM {result['rho_rom']:.6f}), within {result['full_circle_distance']:.3f} "
          f"of the ROM curve (size {result['first_curve_size']:.3f})")
