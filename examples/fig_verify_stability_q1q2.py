"""Paper Fig. verify stability_q1q2: tori G and H of the curved beam with full-system trajectories.

Curved beam (eq. system 2, eps = 0.01), O(3) reduced model. Tori G (Omega ~ 39.4599, ROM cycle
unstable) and H (~ 39.48, stable) of the FRC-QO from HB1 are drawn as surfaces
``rom.torus(...)`` in (q1, q2, q1'); the full 10-dimensional model is integrated from the
torus' point at forcing phase 0 (black line, its last 25 periods; DOP853 with the tensors
summed densely, :mod:`contcore_dynamics.dense_simulation`). The trajectory leaves G and stays
on H, as the ROM's stability predicts. Its distance from the torus is measured on the
stroboscopic section against the full system's own invariant circle
(:mod:`contcore_dynamics.invariant_circle`, relative to its diameter; right panel).

Run ``python examples/fig_verify_stability_q1q2.py --out figures`` (about 4 minutes on 2
cores: the whole FRC-QO and 3000 forcing periods per torus); ``--quick`` stops the FRC-QO
just past H and integrates 1000 periods (about 1.5 minutes).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import save_figure  # noqa: E402
from contcore_beam import beam  # noqa: E402
from contcore_dynamics.dense_simulation import DenseFirstOrder  # noqa: E402
from contcore_recipes import frc_po, frc_qo  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.frc import QO_SETTINGS  # noqa: E402
from contcore_recipes.torus_verification import (  # noqa: E402
    circle_diameter,
    full_torus,
    point_near,
    section_distance,
)
from contcore_recipes.validation import cycle_samples  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

EPS = 0.01
OMEGA_RANGE = (39.2, 39.7)
TORI = {"G": (39.4599, 1), "H": (39.48, 0)}
SAMPLES_PER_PERIOD = 32  # of the drawn trajectory
COORDINATES = (0, 1, 5)  # q1, q2, q1' of z = (q, q')
LAST_PERIODS = 25  # of the trajectory drawn over the surface


def main(out_dir, quick: bool = False) -> dict:
    """Write ``verify_stability_q1q2.png``; return it and, per torus, the section distances of the
    full trajectory to the full invariant circle (relative to its diameter), per forcing period."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    system = beam(eps=EPS)
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_verify_stability_q1q2")
    frc_po(study, rom, OMEGA_RANGE)
    settings = attrs.evolve(QO_SETTINGS, max_steps=480) if quick else QO_SETTINGS
    qo = frc_qo(study, rom, "frc_po", amplitude=3e-3, collapse=4e-3, settings=settings)
    n_periods = 1000 if quick else 3000
    result = {"figures": [], "n_periods": n_periods}
    fig = plt.figure(figsize=(15, 5))
    history = fig.add_subplot(1, 3, 3)
    for panel, (name, (omega, unstable)) in enumerate(TORI.items()):
        index = point_near(qo, omega, unstable)
        circle, prediction = full_torus(rom, qo, index, n_modes=16, n_samples=512)
        period = prediction["T_s"]
        states = cycle_samples(rom, qo, index, 160)
        torus = rom.torus(np.arange(160) * period / 160, states, prediction["Omega"], EPS, period=period,
                          n_phase=48)
        z = np.real(torus.z)
        trajectory = DenseFirstOrder(system, prediction["Omega"], EPS).simulate(
            prediction["points"][:, 0], n_periods, SAMPLES_PER_PERIOD, rtol=1e-8, atol=1e-10)
        distance = section_distance(circle, trajectory[:, ::SAMPLES_PER_PERIOD]) / circle_diameter(circle)
        ax = fig.add_subplot(1, 3, panel + 1, projection="3d", computed_zorder=False)
        i, j, k = COORDINATES
        ax.plot_surface(z[i], z[j], z[k], color="tab:blue", alpha=0.25, linewidth=0, shade=True, zorder=1)
        last = trajectory[:, -LAST_PERIODS * SAMPLES_PER_PERIOD:]
        ax.plot(last[i], last[j], last[k], "-", color="k", linewidth=0.6, zorder=2)
        ax.set_xlabel(r"$q_1$")
        ax.set_ylabel(r"$q_2$")
        ax.set_zlabel(r"$\dot q_1$")
        kind = "unstable" if unstable else "stable"
        ax.set_title(f"torus {name} ({kind} ROM cycle), $\\Omega$ = {prediction['Omega']:.5f}\n"
                     f"section distance {distance[:10].max():.1e} -> {distance[-100:].max():.1e} "
                     f"in {n_periods} periods", fontsize=9)
        history.semilogy(np.arange(distance.size), distance, "-", color="r" if unstable else "g",
                         label=f"{name} ({kind})")
        result[name] = {"Omega": prediction["Omega"], "distance": distance,
                        "rom_unstable": int(qo.column("n_unstable")[index])}
    history.set_xlabel("forcing periods")
    history.set_ylabel("section distance to the full invariant circle / diameter")
    history.legend(fontsize=8)
    history.set_title("full-system trajectories started on the ROM tori", fontsize=9)
    path = out / "verify_stability_q1q2.png"
    save_figure(fig, path)
    result["figures"].append(path)
    return result


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="FRC-QO up to H, 1000 forcing periods")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    for name in TORI:
        d = result[name]["distance"]
        print(f"{name}: distance to the full invariant circle {d[:10].max():.2e} (first 10 periods) -> "
              f"{d[-100:].max():.2e} (last 100), largest {d.max():.2e}")
