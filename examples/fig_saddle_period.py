"""Paper Fig. saddle&period: the saddle periodic orbit B and the homoclinic torus A (two-dof, eps = 0.03).

Two coupled oscillators, O(3) reduced model with the forced terms to eps q^2 (as in Fig.
homo_saddle), eps = 0.03. As in Fig. homo_saddle the ROM
cycles from HB1 are continued (adapted mesh) to T_s = 5000 at Omega_homo (point A). Upper
panel: the periodic orbit B of the full system that corresponds to the saddle fixed point of
the ROM at Omega_homo (blue, mapped back by the SSM parametrisation), projected on
(x1, x2, x2'), with its intersection with the section t = 0 mod 2 pi / Omega (black circle)
and the point where |x2| peaks (triangle): they differ, which is why A and B of Fig.
homo_x1 sit at different amplitudes. The same orbit of the full system, found independently
by shooting (Newton on the period-2 pi / Omega map, started from the ROM's prediction), is
drawn dashed red; its Floquet multipliers (two outside the unit circle: a saddle) are
returned with the ROM's prediction exp(lambda 2 pi / Omega) from the saddle's eigenvalues.
Lower panel: torus A (magenta, segments t -> z(s, t) over one forcing period) with orbit B;
their section intersections are the invariant curve (black) and the saddle point (black
circle) on it.

Run ``python examples/fig_saddle_period.py --out figures`` (about 1.5 minutes on 2 cores);
``--quick`` ends the approach at T_s = 1000 instead of 5000.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_dynamics import OdeShooting, integrate, shoot  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.homoclinic_tori import (  # noqa: E402
    cycle_nodes,
    homoclinic_approach,
    saddle_fixed_point,
    section_curve,
)
from contcore_ssm import reduce  # noqa: E402

EPS = 0.03
N_ORBIT = 257  # samples of orbit B over one forcing period (both ends)
N_SEGMENTS = 60  # torus segments drawn


def main(out_dir, quick: bool = False) -> dict:
    """Write ``saddle_period.png``; return it with orbit B (ROM and full system) and their distance."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    system = two_dof(eps=EPS)
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool", forcing_order=2)
    approach = homoclinic_approach(fresh_study(out / "study_saddle_period"), rom,
                                   period=1000.0 if quick else 5000.0, sample_periods=())
    end = approach.samples[-1]
    omega = float(end.params["Omega"])
    saddle = saddle_fixed_point(rom, approach.po, omega, EPS)
    orbit = rom.periodic_orbit(saddle, omega, EPS, n_samples=N_ORBIT)
    # the ROM's eigenvalues lambda at the saddle predict the orbit's multipliers exp(lambda 2 pi / Omega)
    # (rotating frame: the shifts i m Omega drop out over one forcing period)
    lam = np.linalg.eigvals(rom.cartesian.jacobian_x(saddle, np.array([omega, EPS])))
    predicted = np.exp(lam * 2 * np.pi / omega)
    predicted = predicted[np.argsort(-np.abs(predicted))]
    field = system.first_order_field()
    full = shoot(OdeShooting(field=field, p=[omega, EPS]), orbit.initial_state, omega, EPS)
    full_orbit = integrate(field, full.u, [omega, EPS], (0.0, 2 * np.pi / omega), t_eval=orbit.t).state
    scale = np.abs(full_orbit).max()
    distance = float(np.abs(orbit.z - full_orbit).max() / scale)

    times, states = cycle_nodes(rom.cartesian, end)
    torus = rom.torus(times, states, omega, EPS, period=end.params["T"], n_phase=65)
    curve = section_curve(rom, end)
    peak = int(np.argmax(np.abs(orbit.z[1])))

    fig = plt.figure(figsize=(6, 9))
    upper = fig.add_subplot(2, 1, 1, projection="3d")
    lower = fig.add_subplot(2, 1, 2, projection="3d")
    i, j, k = 0, 1, 3  # x1, x2, x2'
    upper.plot(orbit.z[i], orbit.z[j], orbit.z[k], "-", color="b", label="orbit B (SSM)")
    upper.plot(full_orbit[i], full_orbit[j], full_orbit[k], "--", color="r", lw=1.0,
               label="orbit B (full, shooting)")
    upper.plot([orbit.z[i, 0]], [orbit.z[j, 0]], [orbit.z[k, 0]], "o", color="k", mfc="none", ms=8,
               label="section point (t = 0)")
    upper.plot([orbit.z[i, peak]], [orbit.z[j, peak]], [orbit.z[k, peak]], "^", color="g", ms=7,
               label=r"peak of $|x_2|$")
    upper.set_title(rf"saddle periodic orbit B, $\Omega$ = {omega:.5f}, $\epsilon$ = {EPS}", fontsize=10)
    upper.legend(fontsize=7, loc="upper left")
    rows = np.linspace(0, torus.s.size - 1, N_SEGMENTS).astype(int)
    for r in rows:
        lower.plot(torus.z[i, r], torus.z[j, r], torus.z[k, r], "-", color="m", lw=0.4, alpha=0.6)
    lower.plot(orbit.z[i], orbit.z[j], orbit.z[k], "-", color="b", lw=1.6, label="orbit B")
    lower.plot(curve[i], curve[j], curve[k], "-", color="k", lw=1.2, label="section of torus A")
    lower.plot([orbit.z[i, 0]], [orbit.z[j, 0]], [orbit.z[k, 0]], "o", color="k", mfc="none", ms=8,
               label="section of orbit B")
    lower.plot([], [], "-", color="m", label=rf"torus A ($T_s$ = {end.params['T']:.0f})")
    lower.legend(fontsize=7, loc="upper left")
    for ax in (upper, lower):
        ax.set_xlabel(r"$x_1$")
        ax.set_ylabel(r"$x_2$")
        ax.set_zlabel(r"$\dot x_2$")
    path = out / "saddle_period.png"
    save_figure(fig, path)
    return {"figures": [path], "Omega": omega, "T_s": float(end.params["T"]), "saddle": saddle,
            "orbit_rom": orbit.z, "orbit_full": full_orbit, "distance": distance,
            "full_multipliers": full.multipliers, "rom_multipliers": predicted,
            "section_vs_peak_x2": (float(orbit.z[1, 0]), float(orbit.z[1, peak]))}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="approach ends at T_s = 1000")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"Omega = {result['Omega']:.6f}: orbit B, SSM vs full-system shooting, max distance "
          f"{result['distance']:.2e} (relative)")
    print("multipliers |mu|: full (shooting)", np.round(np.abs(result["full_multipliers"]), 5),
          "ROM exp(lambda T)", np.round(np.abs(result["rom_multipliers"]), 5))
