"""Paper Fig. chaos&isola: coexisting quasi-periodic and chaotic attractors of the curved beam.

At Omega = 39.4745 (upper panels) and 39.4834 (lower panels), eps = 0.01, the O(3) reduced
model (eq. red-nonauto-th) is integrated from two initial states
(:mod:`contcore_beam.coexisting_attractors`): one settles on a stable limit cycle (a stable
torus of the full system, points E and F on the isolas of Fig. isola_q2&L3), the other on a
chaotic attractor.  Left: the torus' section curve, one period of the ROM cycle mapped by the
SSM parametrisation to the period-2 pi / Omega map (blue line), and the full 10-dimensional
Galerkin model (eq. system 2) started from a point of it and sampled every forcing period
(red circles).  Right: the ROM's chaotic attractor sampled every forcing period (blue dots)
and the full model started from its last point (red circles).  Projection on (q2, dq2/dt).
For each chaotic attractor the maximum Lyapunov exponent of the ROM is estimated (paper:
0.0038 and 0.0041).

Run ``python examples/fig_chaos_isola.py --out figures`` (about 10 minutes); ``--quick``
integrates the full model over 60 instead of 2500 (tori) and 600 (chaos) forcing periods, samples
4000 instead of 20000 ROM section points and averages the exponent over 3000 instead of 20000
time units (about 30 s).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_beam import beam  # noqa: E402
from contcore_beam.coexisting_attractors import EPS, OMEGA_E, OMEGA_F, attractor_start  # noqa: E402
from contcore_dynamics import integrate, lyapunov_spectrum  # noqa: E402
from contcore_recipes import simulated_cycle  # noqa: E402
from contcore_recipes.sections import cycle_curve, full_section, rom_section, section_distance  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

N_CURVE = 2000  # samples of the torus' section curve
Q2, DQ2 = 1, 6  # (q2, dq2/dt) in the full state (q1..q5, dq1..dq5)


def _settings(quick: bool) -> dict:
    """Forcing periods of the ROM section / full runs, ROM time units of the exponent."""
    if quick:
        return {"rom_transient": 20000, "rom_periods": 4000, "torus_periods": 60, "full_periods": 60,
                "lyapunov": 3000.0}
    # 2500 forcing periods (~400 time units) go once round the tori (T = 390 at E, 382 at F)
    return {"rom_transient": 20000, "rom_periods": 20000, "torus_periods": 2500, "full_periods": 600,
            "lyapunov": 20000.0}


def torus_section(rom, omega: float, n: dict) -> dict:
    """Section curve of the stable ROM cycle at ``omega`` and the full system's points near it."""
    cycle = simulated_cycle(rom, omega, attractor_start(omega, "quasi-periodic"), eps=EPS)
    if cycle is None:
        raise RuntimeError(f"no stable ROM cycle reached at Omega = {omega}")
    t = np.linspace(0.0, cycle.period, N_CURVE)
    states = integrate(rom.cartesian, cycle.x[:, 0], [omega, EPS], (0.0, cycle.period), t_eval=t).state
    curve = cycle_curve(rom, states, omega, EPS)
    full = full_section(rom, curve[:, 0], omega, EPS, n_periods=n["torus_periods"])
    return {"period": cycle.period, "rom": curve, "full": full, "distance": section_distance(full, curve)}


def chaotic_section(rom, omega: float, n: dict) -> dict:
    """ROM section points of the chaotic attractor, the full system from the last one, the exponent."""
    x0 = attractor_start(omega, "chaotic")
    points = rom_section(rom, x0, omega, EPS, n_transient=n["rom_transient"], n_periods=n["rom_periods"])
    full = full_section(rom, points[:, -1], omega, EPS, n_periods=n["full_periods"])
    lyap = lyapunov_spectrum(rom.cartesian, x0, [omega, EPS], t_total=n["lyapunov"], t_transient=3000.0,
                             dt=5.0, rtol=1e-8, atol=1e-10)
    return {"rom": points, "full": full, "distance": section_distance(full, points),
            "lyapunov": lyap.maximum, "lyapunov_spread": lyap.spread()}


def main(out_dir, quick: bool = False) -> dict:
    """Write ``chaos_isola.png``; return it with the sections, distances and exponents per Omega."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    n = _settings(quick)
    rom = reduce(beam(eps=EPS), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    result = {"figures": [], "Omega": (OMEGA_E, OMEGA_F), "torus": [], "chaos": []}
    for row, (omega, point) in enumerate(((OMEGA_E, "E"), (OMEGA_F, "F"))):
        torus = torus_section(rom, omega, n)
        chaos = chaotic_section(rom, omega, n)
        result["torus"].append(torus)
        result["chaos"].append(chaos)
        left, right = axes[row]
        left.plot(torus["rom"][Q2], torus["rom"][DQ2], "b-", linewidth=1.0, label="SSM-based ROM")
        every = max(1, torus["full"].shape[1] // 300)  # a few hundred circles keep the blue curve visible
        left.plot(torus["full"][Q2, ::every], torus["full"][DQ2, ::every], "o", color="r", markerfacecolor="none",
                  markersize=4, label="full system")
        left.set_title(rf"quasi-periodic (point {point}), $\Omega$ = {omega}")
        right.plot(chaos["rom"][Q2], chaos["rom"][DQ2], ".", color="b", markersize=1.0, label="SSM-based ROM")
        every = max(1, chaos["full"].shape[1] // 300)
        right.plot(chaos["full"][Q2, ::every], chaos["full"][DQ2, ::every], "o", color="r", markerfacecolor="none",
                   markersize=4, label="full system")
        right.set_title(rf"chaotic, $\Omega$ = {omega}, max. Lyapunov exponent {chaos['lyapunov']:.2e}")
        for ax in (left, right):
            ax.set_xlabel(r"$q_2$")
            ax.set_ylabel(r"$\dot q_2$")
            ax.legend(loc="best", fontsize=8)
    fig.suptitle(r"curved beam, period-$2\pi/\Omega$ map, $\epsilon$ = 0.01, O(3) ROM vs full system")
    path = out / "chaos_isola.png"
    save_figure(fig, path)
    result["figures"].append(path)
    return result


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG")
    parser.add_argument("--quick", action="store_true", help="reduced settings (about a minute)")
    args = parser.parse_args()
    res = main(args.out, quick=args.quick)
    for omega, torus, chaos in zip(res["Omega"], res["torus"], res["chaos"]):
        print(f"Omega = {omega}: torus T = {torus['period']:.4f}, full-system distance max "
              f"{torus['distance'].max():.2e}; chaos distance max {chaos['distance'].max():.2e}, "
              f"Lyapunov {chaos['lyapunov']:.3e}")
