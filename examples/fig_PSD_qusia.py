"""Paper Fig. PSD-qusia: the power spectral density of a quasi-periodic orbit's section.

Two oscillators, O(3) reduced model, eps = 0.01, Omega = 1.002 (between HB1 and HB2, where
the reduced model has a stable limit cycle: a 2-torus of the full system). Left: the
period-2 pi / Omega map in (x2, x2'): the reduced model is integrated past its transient,
sampled at t = k 2 pi / Omega and mapped to the full state by the SSM parametrisation (blue
dots); the full system (eq. system1), started from the first predicted state, is sampled
the same way (red circles). Right: the PSD of the two sequences of x2 (periodogram):
isolated peaks, the signature of a quasi-periodic orbit, at the same frequencies.

Run ``python examples/fig_PSD_qusia.py --out figures``; ``--quick`` records 256 instead of
1024 forcing periods.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_dynamics import integrate, power_spectral_density, stroboscopic_section  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

OMEGA = 1.002
EPS = 0.01
START = np.array([0.01, 0.0, 0.0, 0.0])
TRANSIENT = 600  # forcing periods: the reduced model settles on its limit cycle well before


def reduced_section(rom, n_record: int) -> np.ndarray:
    """Full states (4, n_record) at ``t = k 2 pi / Omega`` along the reduced model's attractor."""
    times = 2 * np.pi / OMEGA * np.arange(TRANSIENT, TRANSIENT + n_record)
    traj = integrate(rom.cartesian, START, [OMEGA, EPS], (0.0, times[-1]), t_eval=times, rtol=1e-9, atol=1e-11)
    return rom.poincare_points(traj.state, OMEGA, EPS)


def main(out_dir, quick: bool = False) -> dict:
    """Write ``PSD_qusia.png``; return it with both sections, their spectra and dominant frequencies.

    Frequencies are in cycles per forcing period (one sample per period).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    n_record = 256 if quick else 1024
    system = two_dof(eps=EPS)
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    rom_points = reduced_section(rom, n_record)
    full_points = stroboscopic_section(system.first_order_field(), rom_points[:, 0], [OMEGA, EPS],
                                       n_periods=n_record, rtol=1e-9, atol=1e-11).states
    psd_rom = power_spectral_density(rom_points[1], method="periodogram")
    psd_full = power_spectral_density(full_points[1], method="periodogram")

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    axes[0].plot(rom_points[1], rom_points[3], ".", color="b", markersize=2, label="SSM prediction")
    axes[0].plot(full_points[1], full_points[3], "o", color="r", markerfacecolor="none", markersize=4,
                 label="full system")
    axes[0].set_xlabel(r"$x_2$")
    axes[0].set_ylabel(r"$\dot x_2$")
    axes[0].legend(fontsize=8)
    axes[0].set_title(rf"period-$2\pi/\Omega$ map, $\Omega$ = {OMEGA}")
    axes[1].semilogy(psd_rom.frequency, psd_rom.density, color="b", label="SSM prediction")
    axes[1].semilogy(psd_full.frequency, psd_full.density, "--", color="r", label="full system")
    axes[1].set_xlabel("frequency (cycles per forcing period)")
    axes[1].set_ylabel(r"PSD of $x_2$ on the section")
    axes[1].legend(fontsize=8)
    path = out / "PSD_qusia.png"
    save_figure(fig, path)
    return {
        "figures": [path],
        "rom_points": rom_points,
        "full_points": full_points,
        "dominant_frequency": (float(psd_rom.peak_frequencies(1)[0]), float(psd_full.peak_frequencies(1)[0])),
        "frequency_step": float(psd_rom.frequency[1]),
        "peak_power_fraction": (psd_rom.peak_power_fraction(), psd_full.peak_power_fraction()),
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG")
    parser.add_argument("--quick", action="store_true", help="reduced settings (seconds)")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print("dominant frequency (ROM, full) [cycles per forcing period]:", result["dominant_frequency"])
    print("PSD peak power fraction (ROM, full):", result["peak_power_fraction"])
