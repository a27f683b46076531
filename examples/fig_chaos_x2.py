"""Paper Fig. chaos_x2: the chaotic attractor of the two oscillators at Omega = 1.0027.

Left: the period-2 pi / Omega map of the attractor in (x2, x2'): the O(3) reduced model is
integrated past its transient, sampled at t = k 2 pi / Omega and mapped to the full state
(blue dots, eq. red-nonauto-th and the SSM parametrisation); the full system (eq. system1),
started from the predicted state, is integrated and sampled the same way (red circles).
Middle: the power spectral density of the two stroboscopic sequences of x2 (a broad band,
not isolated peaks). Right: the running estimate of the maximum Lyapunov exponent of the
reduced model (QR re-orthonormalisation of the variational equations); the paper reports
0.001.

Run ``python examples/fig_chaos_x2.py --out figures`` (several minutes); ``--quick`` uses
short transients and averages (seconds; the exponent is then a rough estimate).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_dynamics import integrate, lyapunov_spectrum, power_spectral_density, stroboscopic_section  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

OMEGA = 1.0027
EPS = 0.01
START = np.array([0.01, 0.0, 0.0, 0.0])


def _durations(quick: bool) -> dict:
    """Transients and records in forcing periods."""
    if quick:
        return {"transient": 500, "record": 600, "full_record": 300, "lyapunov": 1000}
    return {"transient": 1500, "record": 4000, "full_record": 2000, "lyapunov": 20000}


def reduced_section(rom, n: dict, period: float):
    """Full states at ``t = k T`` along the attractor of the reduced model."""
    times = period * np.arange(n["transient"], n["transient"] + n["record"])
    traj = integrate(rom.cartesian, START, [OMEGA, EPS], (0.0, times[-1]), t_eval=times, rtol=1e-9, atol=1e-11)
    return rom.poincare_points(traj.state, OMEGA, EPS)


def main(out_dir, quick: bool = False) -> dict:
    """Write ``chaos_x2.png``; return the figure, the exponent and the sections' spectra."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    n = _durations(quick)
    period = 2 * np.pi / OMEGA
    system = two_dof(eps=EPS)
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    rom_points = reduced_section(rom, n, period)
    full = stroboscopic_section(system.first_order_field(), rom_points[:, -1], [OMEGA, EPS],
                                n_periods=n["full_record"], n_transient=0)
    full_points = full.states
    psd_rom = power_spectral_density(rom_points[1], method="welch", nperseg=min(256, rom_points.shape[1]))
    psd_full = power_spectral_density(full_points[1], method="welch", nperseg=min(256, full_points.shape[1]))
    lyap = lyapunov_spectrum(rom.cartesian, START, [OMEGA, EPS], t_total=n["lyapunov"] * period,
                             t_transient=n["transient"] * period, dt=10 * period, rtol=1e-8, atol=1e-10)

    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    axes[0].plot(rom_points[1], rom_points[3], ".", color="b", markersize=2, label="SSM prediction")
    axes[0].plot(full_points[1], full_points[3], "o", color="r", markerfacecolor="none", markersize=4,
                 label="full system")
    axes[0].set_xlabel(r"$x_2$")
    axes[0].set_ylabel(r"$\dot x_2$")
    axes[0].legend(fontsize=8)
    axes[0].set_title(rf"period-$2\pi/\Omega$ map, $\Omega$ = {OMEGA}")
    axes[1].semilogy(psd_rom.frequency, psd_rom.density, color="b", label="SSM prediction")
    axes[1].semilogy(psd_full.frequency, psd_full.density, color="r", label="full system")
    axes[1].set_xlabel(r"frequency (cycles per forcing period)")
    axes[1].set_ylabel(r"PSD of $x_2$ on the section")
    axes[1].legend(fontsize=8)
    axes[2].plot(lyap.times / period, lyap.running[:, 0], color="b")
    axes[2].axhline(0.0, color="k", linewidth=0.6)
    axes[2].set_xlabel("forcing periods after the transient")
    axes[2].set_ylabel("maximum Lyapunov exponent")
    axes[2].set_title(f"final estimate {lyap.maximum:.2e}")
    path = out / "chaos_x2.png"
    save_figure(fig, path)
    return {
        "figures": [path],
        "lyapunov": lyap.maximum,
        "lyapunov_spread": lyap.spread(),
        "rom_points": rom_points,
        "full_points": full_points,
        "peak_power_fraction": (psd_rom.peak_power_fraction(), psd_full.peak_power_fraction()),
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"maximum Lyapunov exponent {result['lyapunov']:.3e} (spread {result['lyapunov_spread']:.1e})")
    print("PSD peak power fraction (ROM, full):", result["peak_power_fraction"])
