"""Paper Fig. homo_x1: FRCs at eps = 0.03 and the period of the ROM cycles (homoclinic tori).

Two coupled oscillators, O(3), eps = 0.03. Upper panel: FRC-PO (blue) and the FRC-QO
(magenta) of limit cycles of the reduced model started at HB1 and at HB2; lower panel:
their period ``T_s``. Near point A the period grows without bound (the torus approaches a
homoclinic orbit of the saddle periodic orbit B): each run ends where ``T_s`` reaches 5000,
the value the paper uses to follow the homoclinic bifurcation (Fig. poTinf_x2).
The paper puts A at Omega_homo = 0.9963.

Run ``python examples/fig_homo_x1.py --out figures`` (minutes); ``--quick`` stops each
FRC-QO after 80 steps.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore import Study  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore.plotting import plot_branch, save_figure  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_ep import equilibrium_problem  # noqa: E402
from contcore_recipes import add_orbit_amplitudes, add_torus_amplitudes  # noqa: E402
from contcore_recipes.frc import PO_SETTINGS, QO_SETTINGS  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

EPS = 0.03
OMEGA_RANGE = (0.5, 1.3)
T_MAX = 5000.0
ACTIVE = ("Omega", "T")


def cycles_until_long_period(study: Study, rom, hb, name: str, settings):
    """ROM cycles from HB point ``hb`` of ``frc_po`` until ``T`` reaches :data:`T_MAX`."""
    study.continue_from("frc_po", hb.label, name=name, active=ACTIVE,
                        options={"field": rom.cartesian, "amplitude": 1e-3, "ntst": 60},
                        bounds={"Omega": OMEGA_RANGE, "T": (0.0, T_MAX)}, uz={}, stop={}, settings=settings)
    return add_torus_amplitudes(study, name, rom)


def periodic_orbits(study: Study, rom):
    """FRC-PO started at the top of :data:`OMEGA_RANGE`: at eps = 0.03 the resonant branch
    bends below Omega = 0.7, so a run started at the bottom would return there before HB1."""
    top = OMEGA_RANGE[1]
    problem = equilibrium_problem(rom.cartesian, rom.initial_fixed_point(top, EPS), [top, EPS],
                                  name="two-dof:rom-ep")
    study.run("frc_po", problem, ("Omega",), bounds={"Omega": OMEGA_RANGE},
              settings=attrs.evolve(PO_SETTINGS, directions=(1, -1)))
    return add_orbit_amplitudes(study, "frc_po", rom)


def main(out_dir, quick: bool = False) -> dict:
    """Write ``homo_x1.png``; return it with the Omega and period where each FRC-QO ends."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(two_dof(eps=EPS), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_homo_x1")
    po = periodic_orbits(study, rom)
    settings = attrs.evolve(QO_SETTINGS, max_steps=80 if quick else 3000)
    hbs = sorted(po.special("HB"), key=lambda p: p.params["Omega"])
    qos = [cycles_until_long_period(study, rom, hb, f"frc_qo_hb{k + 1}", settings) for k, hb in enumerate(hbs)]
    fig, (upper, lower) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    plot_branch(po, "Omega", "amp.x2", ax=upper, color="b", label="periodic")
    for k, qo in enumerate(qos):
        plot_branch(qo, "Omega", "amp.x2", ax=upper, color="m", label="quasi-periodic" if k == 0 else None)
        plot_branch(qo, "Omega", "T", ax=lower, color="m")
    omegas = np.concatenate([qo.column("Omega") for qo in qos])
    pad = 0.1 * (omegas.max() - omegas.min())
    upper.set_xlim(omegas.min() - pad, omegas.max() + pad)
    inside = po.columns["amp.x2"][(po.column("Omega") > omegas.min() - pad) & (po.column("Omega") < omegas.max() + pad)]
    top = max(inside.max(), *(qo.columns["amp.x2"].max() for qo in qos))
    upper.set_ylim(0.0, 1.1 * top)
    upper.set_xlabel("")
    upper.set_ylabel(r"$\Vert x_2 \Vert_\infty$")
    upper.legend(loc="best", fontsize=8)
    upper.set_title("two-dof, $\\epsilon$ = 0.03, O(3)")
    lower.set_yscale("log")
    lower.set_xlabel(r"$\Omega$")
    lower.set_ylabel(r"period $T_s$ of the ROM cycle")
    path = out / "homo_x1.png"
    save_figure(fig, path)
    return {
        "figures": [path],
        "HB": [hb.params["Omega"] for hb in hbs],
        "hb_states": [np.asarray(hb.u[: rom.cartesian.dim]) for hb in hbs],
        "start_T": [float(qo.column("T")[0]) for qo in qos],
        "end_omega": [float(qo.column("Omega")[-1]) for qo in qos],
        "end_T": [float(qo.column("T")[-1]) for qo in qos],
        "messages": [qo.message for qo in qos],
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="reduced settings")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    for k, (w, t, m) in enumerate(zip(result["end_omega"], result["end_T"], result["messages"])):
        print(f"FRC-QO from HB{k + 1} ends at Omega = {w:.6f}, T = {t:.1f}: {m}")
