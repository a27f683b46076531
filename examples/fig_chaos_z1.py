"""Paper Fig. chaos_z1: the chaotic attractor of the shallow shell's ROM at Omega = 149.41.

O(5) SSM reduction (modes 1-2, 1:2 resonance, eps = 0.03). The reduced model is integrated
from its fixed point (perturbed off the unstable periodic orbit) past a transient of 300 s;
its states sampled every forcing period 2 pi / Omega are mapped to the full state (the
stroboscopic section of the shell, spec ssm.md §5.3) and drawn in ``(z_out1, z_out1'/Omega)``
(blue). The full 1320-DOF model is started at the first of these points and marched
(generalized-alpha, rho_inf = 0.9, 500 steps per period); its returns are drawn in red.
Middle: the power spectral density of the ``z_out1`` section sequences (a broad band). Right:
the running maximum Lyapunov exponent of the reduced model (variational equations, QR every
1 s of ROM time, exponent in 1/s); the paper reports 0.0534 and gives no full-system value.

Run ``python examples/fig_chaos_z1.py --out figures`` (Lyapunov over 4000 s, 4000 ROM section
points, 40 full-model periods: 15 minutes on the shared 2-core machine at load 7-8; measured
exponent 0.0192 1/s, the full model's returns within 4.7e-3 of the section's 0.9 mm); ``--quick`` averages the exponent
over 1000 s, records 1000 ROM periods and marches the full model for 3 periods (4 minutes
at load 11).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_dynamics import integrate, lyapunov_spectrum, power_spectral_density  # noqa: E402
from contcore_recipes.torus_comparison import full_run, section_curve  # noqa: E402
from contcore_shell import shell  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

OMEGA = 149.41
EPS = 0.03
OUTPUTS = ("z_out1", "z_out2")
TRANSIENT = 300.0  # s of ROM time (about 50 slow periods of the tori nearby)
PAPER_LYAPUNOV = 0.0534


def _durations(quick: bool) -> dict:
    if quick:
        return {"lyapunov": 1000.0, "rom_periods": 1000, "full_periods": 3}
    return {"lyapunov": 4000.0, "rom_periods": 4000, "full_periods": 40}


def main(out_dir, quick: bool = False) -> dict:
    """Write ``chaos_z1.png``; return it with the exponent, the sections and their spectra."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    n = _durations(quick)
    rom = reduce(shell(), master=(0, 1), order=5, resonance=(1, 2), gauge="ssmtool")
    p = np.array([OMEGA, EPS])
    period = 2 * np.pi / OMEGA
    start = rom.initial_fixed_point(OMEGA, EPS)
    start = start + 1e-2 * np.max(np.abs(start)) * np.ones(start.size)
    on_attractor = integrate(rom.cartesian, start, p, (0.0, TRANSIENT), t_eval=[TRANSIENT],
                             rtol=1e-9, atol=1e-11).state[:, -1]
    times = period * np.arange(n["rom_periods"])
    states = integrate(rom.cartesian, on_attractor, p, (0.0, times[-1]), t_eval=times, rtol=1e-9,
                       atol=1e-11).state
    rom_section, z0 = section_curve(rom, states, OMEGA, EPS, OUTPUTS)
    full = full_run(rom.system, z0, OMEGA, EPS, n["full_periods"], OUTPUTS)
    lyap = lyapunov_spectrum(rom.cartesian, on_attractor, p, t_total=n["lyapunov"], dt=1.0, rtol=1e-8, atol=1e-10)
    psd_rom = power_spectral_density(rom_section[0], method="welch", nperseg=min(512, rom_section.shape[1]))
    psd_full = (power_spectral_density(full.returns[0], method="welch", nperseg=min(256, full.returns.shape[1]))
                if full.returns.shape[1] >= 32 else None)
    # how far the full model's returns lie from the ROM's section cloud (relative to its diameter)
    cloud = rom_section
    gaps = np.min(np.linalg.norm(full.returns[:, :, None] - cloud[:, None, :], axis=0), axis=1)
    diameter = float(np.max(np.ptp(cloud, axis=1)))

    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    mm = 1e3
    axes[0].plot(mm * rom_section[0], mm * rom_section[2], ".", color="b", markersize=1.5, label="SSM prediction")
    axes[0].plot(mm * full.returns[0], mm * full.returns[2], "o", color="r", markerfacecolor="none", markersize=4,
                 label=f"full system ({full.n_periods} periods)")
    axes[0].set_xlabel(r"$z_{out1}$ [mm]")
    axes[0].set_ylabel(r"$\dot z_{out1} / \Omega$ [mm]")
    axes[0].set_title(rf"period-$2\pi/\Omega$ map, $\Omega$ = {OMEGA}", fontsize=9)
    axes[0].legend(fontsize=7)
    axes[1].semilogy(psd_rom.frequency, psd_rom.density, color="b", label="SSM prediction")
    if psd_full is not None:
        axes[1].semilogy(psd_full.frequency, psd_full.density, color="r", label="full system")
    axes[1].set_xlabel("frequency (cycles per forcing period)")
    axes[1].set_ylabel(r"PSD of $z_{out1}$ on the section")
    axes[1].legend(fontsize=7)
    axes[2].plot(lyap.times, lyap.running[:, 0], color="b", label="SSM-based ROM")
    axes[2].axhline(PAPER_LYAPUNOV, color="k", linestyle=":", linewidth=0.8, label="paper 0.0534")
    axes[2].axhline(0.0, color="k", linewidth=0.6)
    axes[2].set_ylim(-0.02, 0.1)
    axes[2].set_xlabel("ROM time after the transient [s]")
    axes[2].set_ylabel("maximum Lyapunov exponent [1/s]")
    axes[2].set_title(f"final estimate {lyap.maximum:.4f}", fontsize=9)
    axes[2].legend(fontsize=7)
    path = out / "chaos_z1.png"
    save_figure(fig, path)
    return {"figures": [path], "lyapunov": float(lyap.maximum), "lyapunov_spread": float(lyap.spread()),
            "lyapunov_times": lyap.times, "lyapunov_running": lyap.running[:, 0],
            "rom_section": rom_section, "full_returns": full.returns,
            "full_gap_to_rom_cloud": gaps / diameter, "rom_section_diameter": diameter,
            "peak_power_fraction": psd_rom.peak_power_fraction(), "full_periods": full.n_periods}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG")
    parser.add_argument("--quick", action="store_true", help="shorter averages, 3 full-model periods")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"maximum Lyapunov exponent {result['lyapunov']:.4f} 1/s (spread {result['lyapunov_spread']:.1e}); "
          f"paper {PAPER_LYAPUNOV}")
    print(f"full-model returns off the ROM section: max {result['full_gap_to_rom_cloud'].max():.3e} of its "
          f"diameter {result['rom_section_diameter']:.3e} m over {result['full_periods']} periods")
