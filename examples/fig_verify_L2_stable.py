"""Paper Fig. verify-L2-stable: the section of a stable Period2 quasi-periodic orbit, ROM vs full system.

Two oscillators, O(3) reduced model, eps = 0.01. The FRC-QO from HB1 (as in Fig. HB2po_x1)
is run to its end; at its ninth PD point (PD9) the cycles of doubled period are started and
continued in Omega with T free ("Period2", as in Fig. L3_x2). The last cycle of that run is
stable; mapped to the section t = 0 mod 2 pi / Omega by the SSM parametrisation it is a
closed curve of the full system's period-2 pi / Omega map (blue line). The full system (eq.
system1), started from one point of the curve, is integrated and sampled at t = k 2 pi /
Omega (red circles): its points stay on the predicted curve.

Run ``python examples/fig_verify_L2_stable.py --out figures`` (about 40 s on 2 cores);
``--quick`` records 100 instead of 400 forcing periods of the full system.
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
from contcore_dynamics import stroboscopic_section  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_po.periodic_orbit import segment_of  # noqa: E402
from contcore_recipes import frc_po, frc_qo  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.frc import QO_SETTINGS  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

EPS = 0.01
OMEGA_RANGE = (0.7, 1.1)
PD_INDEX = 8  # PD9 in the paper's numbering along the FRC-QO
PERIOD2_STEPS = 60  # far enough from PD9 for a clearly doubled cycle, before Period2's own PD
N_CURVE = 2000  # samples of the predicted section curve


def period2_cycle(study, rom):
    """The last cycle of the Period2 run from PD9: (reduced states (4, k) over one period, Omega)."""
    frc_po(study, rom, OMEGA_RANGE)
    qo = frc_qo(study, rom, "frc_po", hb=0, ntst=40)
    pd9 = qo.special("PD")[PD_INDEX]
    study.continue_from("frc_qo", pd9.label, name="period2", active=("Omega", "T"),
                        options={"field": rom.cartesian, "amplitude": 1e-3}, bounds={"Omega": OMEGA_RANGE},
                        uz={}, stop={}, settings=attrs.evolve(QO_SETTINGS, max_steps=PERIOD2_STEPS, hmax=2.0))
    period2 = study.load("period2")
    field = rom.cartesian
    tau = segment_of(field, period2.special_points[0].metadata).mesh.base_times
    nodes = period2.solutions[-1][: tau.size * field.dim].reshape(tau.size, field.dim)
    uniform = np.linspace(0.0, 1.0, N_CURVE)
    states = np.stack([np.interp(uniform, tau, nodes[:, i]) for i in range(field.dim)])
    return states, float(period2.column("Omega")[-1]), float(pd9.params["Omega"])


def main(out_dir, quick: bool = False) -> dict:
    """Write ``verify_L2_stable.png``; return it, the ROM curve, the full-system points and their distances."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    system = two_dof(eps=EPS)
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    states, omega, omega_pd9 = period2_cycle(fresh_study(out / "study_verify_L2_stable"), rom)
    curve = rom.poincare_points(states, omega, EPS)
    full = stroboscopic_section(system.first_order_field(), curve[:, 0], [omega, EPS],
                                n_periods=100 if quick else 400, rtol=1e-9, atol=1e-11).states
    distance = np.array([np.min(np.linalg.norm(curve - point[:, None], axis=0)) for point in full.T])

    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    ax.plot(curve[1], curve[3], "-", color="b", label="SSM prediction")
    ax.plot(full[1], full[3], "o", color="r", markerfacecolor="none", markersize=4, label="full system")
    ax.set_xlabel(r"$x_2$")
    ax.set_ylabel(r"$\dot x_2$")
    ax.legend(fontsize=8)
    ax.set_title(rf"Period2 torus, period-$2\pi/\Omega$ map, $\Omega$ = {omega:.5f}")
    path = out / "verify_L2_stable.png"
    save_figure(fig, path)
    return {"figures": [path], "Omega": omega, "Omega_PD9": omega_pd9, "rom_curve": curve,
            "full_points": full, "distance": distance}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="shorter full-system record")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    size = np.ptp(result["rom_curve"], axis=1).max()
    print(f"Omega = {result['Omega']:.6f}: full-system points within {result['distance'].max():.2e} "
          f"of the predicted curve (size {size:.3f})")
