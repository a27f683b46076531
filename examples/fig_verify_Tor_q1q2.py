"""Paper Fig. verify Tor_q1q2: sections of tori G and H of the curved beam, SSM vs full system.

Curved beam (eq. system 2, five Galerkin modes, eps = 0.01), O(3) reduced model on the SSM of
the first two (1:2 resonant) modes. The FRC-QO from HB1 (as in Fig. HB2po_q1_q2) gives the
unstable torus G (Omega ~ 39.4599, one unstable multiplier) and the stable torus H (~ 39.48);
each ROM cycle mapped to the section t = 0 mod 2 pi / Omega is a closed curve (blue lines).
The full model's invariant circle of its period-2 pi / Omega map (black circles) is computed
by Fourier collocation and Newton from that prediction
(:mod:`contcore_dynamics.invariant_circle`, our counterpart of COCO's Tor toolbox); it does
not use the SSM otherwise and converges for the unstable G as well.

Run ``python examples/fig_verify_Tor_q1q2.py --out figures`` (about 1.5 minutes on 2 cores:
the whole FRC-QO, then m = 24 harmonics); ``--quick`` stops the FRC-QO after 480 steps (just
past H) and uses m = 16 (about 45 s).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore_beam import beam  # noqa: E402
from contcore_recipes import frc_po, frc_qo  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.frc import QO_SETTINGS  # noqa: E402
from contcore_recipes.torus_verification import (  # noqa: E402
    circle_diameter,
    full_torus,
    point_near,
    section_distance,
)
from contcore_ssm import reduce  # noqa: E402

EPS = 0.01
OMEGA_RANGE = (39.2, 39.7)
TORI = {"G": (39.4599, 1), "H": (39.48, 0)}  # (Omega, unstable multipliers of the ROM cycle)


def main(out_dir, quick: bool = False) -> dict:
    """Write ``verify_Tor_q1q2.png``; return it and, per torus, Omega, the ROM and full rotation
    numbers and the largest distance of the ROM section to the full circle (relative to its diameter)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    system = beam(eps=EPS)
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_verify_Tor_q1q2")
    frc_po(study, rom, OMEGA_RANGE)
    # as in tests/problems/beam/test_tori_vs_simulation.py: a first cycle of 3e-3 so that the
    # run ends at HB2 instead of stepping over the collapse
    settings = attrs.evolve(QO_SETTINGS, max_steps=480) if quick else QO_SETTINGS
    qo = frc_qo(study, rom, "frc_po", amplitude=3e-3, collapse=4e-3, settings=settings)
    n_modes = 16 if quick else 24
    result = {"figures": [], "n_modes": n_modes}
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for ax, (name, (omega, unstable)) in zip(axes, TORI.items()):
        index = point_near(qo, omega, unstable)
        circle, prediction = full_torus(rom, qo, index, n_modes=n_modes, n_samples=512)
        distance = section_distance(circle, prediction["points"])
        diameter = circle_diameter(circle)
        full = circle.sample(72)
        ax.plot(*np.hstack([prediction["points"], prediction["points"][:, :1]])[:2], "-", color="b",
                label="SSM prediction")
        ax.plot(full[0], full[1], "o", color="k", markerfacecolor="none", markersize=5,
                label=f"full system, invariant circle (m = {n_modes})")
        ax.set_xlabel(r"$q_1$")
        ax.set_ylabel(r"$q_2$")
        kind = "unstable" if unstable else "stable"
        ax.set_title(rf"torus {name} ({kind}), $\Omega$ = {prediction['Omega']:.5f}")
        result[name] = {"Omega": prediction["Omega"], "index": index, "rho_rom": prediction["rho"],
                        "rho_full": circle.rho, "max_distance": float(distance.max() / diameter),
                        "residual": circle.residual, "newton_iterations": len(circle.residual_history) - 1,
                        "full_points": circle.points, "rom_points": prediction["points"]}
    fig.suptitle("Period-$2\\pi/\\Omega$ map sections, curved beam, $\\epsilon$ = 0.01, O(3)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=9)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    path = out / "verify_Tor_q1q2.png"
    fig.savefig(path, dpi=130)
    plt.close(fig)
    result["figures"].append(path)
    return result


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="FRC-QO only up to H, fewer harmonics")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    for name in TORI:
        r = result[name]
        print(f"{name}: Omega = {r['Omega']:.6f}, rho ROM {r['rho_rom']:.8f} full {r['rho_full']:.8f}, "
              f"ROM section within {r['max_distance']:.2e} of the full circle (relative to its diameter)")
