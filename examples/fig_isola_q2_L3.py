"""Paper Fig. isola_q2&L3: isolas of tori and the PD cascades of the curved beam near PD9-PD12.

O(3) reduced model, eps = 0.01.  Isola1 and Isola2 (magenta): the stable ROM limit cycles reached
by simulation at Omega = 39.4745 (point E) and 39.4834 (point F)
(:mod:`contcore_beam.coexisting_attractors`) are converged by collocation and continued in
Omega with T free; the branch is an isola when it comes back to its start (first turn and
closure gap: :mod:`contcore_recipes.isola_loops`); the paper finds 4 SN and 2 PD on each.
Full mode adds the FRC-QO from HB1 (magenta, as in Fig. HB2po_q1_q2), the Period2 tori from
PD9 and PD11 (red) and the Period4 tori from the PD points of Period2 (black), and measures
how far each isola stays from the FRC-QO (:func:`contcore_recipes.isolas.cycle_distance`).
Upper panel Omega in [PD9, PD10], lower panel [PD11, PD12]; ||q2||_inf of the tori.  The
stable torus at E is checked against the full 10-dimensional model
(:func:`contcore_recipes.validation.torus_check`).

Run ``python examples/fig_isola_q2_L3.py --out figures`` (about 10 minutes on a loaded 2-core
machine: the FRC-QO alone is 900 points); ``--quick`` computes the two isolas only (no FRC-QO,
no cascade) and checks E over 60 instead of 300 forcing periods.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import plot_branch, save_figure  # noqa: E402
from contcore_beam import beam  # noqa: E402
from contcore_beam.coexisting_attractors import EPS, OMEGA_E, OMEGA_F, attractor_start  # noqa: E402
from contcore_recipes import add_torus_amplitudes, frc_po, frc_qo, period_doubling_cascade  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.isola_loops import isola_turn  # noqa: E402
from contcore_recipes.validation import torus_check  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

OMEGA_RANGE = (39.2, 39.7)
ISOLA_WINDOW = (39.46, 39.50)
OUTPUTS = ("q1", "q2")
PD_FIRST = {0: 8, 1: 10}  # panel -> index of PD9 / PD11 along the FRC-QO
N_CYCLE = 256


def isolas_at_e_and_f(study, rom, reference=None) -> list:
    """Isola1 (from E) and Isola2 (from F): dicts with the first turn, closure gap and report."""
    found = []
    for k, omega in enumerate((OMEGA_E, OMEGA_F)):
        branch, gap, report = isola_turn(study, rom, omega, attractor_start(omega, "quasi-periodic"), eps=EPS,
                                         name=f"isola{k + 1}", omega_range=ISOLA_WINDOW, reference=reference,
                                         outputs=OUTPUTS)
        found.append({"run": report.run, "branch": branch, "gap": gap, "report": report, "Omega": omega})
    return found


def main(out_dir, quick: bool = False) -> dict:
    """Write ``isola_q2_L3.png``; return it with the isolas' SN/PD points, closure and checks."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(beam(eps=EPS), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_isola_q2_L3")
    qo, cascades, pds = None, {}, []
    if not quick:
        frc_po(study, rom, OMEGA_RANGE, outputs=OUTPUTS)
        qo = frc_qo(study, rom, "frc_po", hb=0, outputs=OUTPUTS)
        pds = qo.special("PD")
        for panel, i in PD_FIRST.items():
            names = period_doubling_cascade(study, rom, "frc_qo", pds[i].label, depth=2, prefix=f"cascade{i + 1}",
                                            outputs=OUTPUTS)
            # the doubled cycles are long (T ~ 330-660): 256 samples per cycle for the amplitude
            cascades[panel] = [add_torus_amplitudes(study, n, rom, OUTPUTS, n_cycle=N_CYCLE) for n in names]
    isolas = isolas_at_e_and_f(study, rom, reference=None if quick else "frc_qo")
    check = torus_check(study, rom, isolas[0]["run"], 0, n_transient=10, n_periods=60 if quick else 300)

    fig, axes = plt.subplots(2, 1, figsize=(6.5, 8))
    for panel, (ax, isola, point) in enumerate(zip(axes, isolas, "EF")):
        if isola["branch"] is not None:
            plot_branch(isola["branch"], "Omega", "amp.q2", ax=ax, color="m", label=f"Isola{panel + 1}")
            b = isola["branch"]
            ax.plot(b.column("Omega")[0], b.column("amp.q2")[0], "*", color="k", markersize=9)
            ax.annotate(point, (b.column("Omega")[0], b.column("amp.q2")[0]), textcoords="offset points",
                        xytext=(5, 5))
        lo, hi = (min(isola["branch"].column("Omega")), max(isola["branch"].column("Omega"))) \
            if isola["branch"] is not None else (isola["Omega"] - 1e-3, isola["Omega"] + 1e-3)
        if qo is not None:
            i = PD_FIRST[panel]
            lo, hi = min(lo, pds[i].params["Omega"]), max(hi, pds[i + 1].params["Omega"])
            plot_branch(qo, "Omega", "amp.q2", ax=ax, color="m", label="FRC-QO from HB1")
            for level, branch in enumerate(cascades[panel]):
                color = "r" if branch.name.startswith(f"cascade{i + 1}_p2_") else "k"
                plot_branch(branch, "Omega", "amp.q2", ax=ax, color=color,
                            label={"r": "Period2", "k": "Period4"}[color] if level < 2 else None)
        pad = 0.1 * (hi - lo)
        ax.set_xlim(lo - pad, hi + pad)
        drawn = [b for b in [isola["branch"], qo, *cascades.get(panel, [])] if b is not None]
        inside = np.concatenate([b.column("amp.q2")[(b.column("Omega") > lo - pad) & (b.column("Omega") < hi + pad)]
                                 for b in drawn])
        ax.set_ylim(inside.min() - 0.1 * np.ptp(inside), inside.max() + 0.1 * np.ptp(inside))
        ax.ticklabel_format(axis="x", useOffset=False)
        ax.set_xlabel(r"$\Omega$")
        ax.set_ylabel(r"$\Vert q_2 \Vert_\infty$")
        ax.legend(loc="best", fontsize=8)
    axes[0].set_title(r"tori of the curved beam, $\epsilon$ = 0.01, O(3)" + (" (quick: isolas only)" if quick else ""))
    path = out / "isola_q2_L3.png"
    save_figure(fig, path)

    def points(b, kind):
        return [] if b is None else sorted(p.params["Omega"] for p in b.special(kind))

    result = {"figures": [path], "torus_check_E": check,
              "isolas": [{"Omega": i["Omega"], "closed": i["branch"] is not None, "gap": i["gap"],
                          "n_points": None if i["branch"] is None else i["branch"].n_points,
                          "SN": points(i["branch"], "SN"), "PD": points(i["branch"], "PD"),
                          "reference_distance": i["report"].reference_distance,
                          "T_start": i["report"].period} for i in isolas]}
    if qo is not None:
        result["PD9_PD12"] = [p.params["Omega"] for p in pds[8:12]]
        result["cascade_PD"] = {panel: {b.name: [p.params["Omega"] for p in b.special("PD")] for b in branches}
                                for panel, branches in cascades.items()}
    return result


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="isolas only (under a minute)")
    args = parser.parse_args()
    res = main(args.out, quick=args.quick)
    for k, iso in enumerate(res["isolas"]):
        print(f"Isola{k + 1} from Omega = {iso['Omega']}: closed {iso['closed']} (gap {iso['gap']:.2e}), "
              f"SN {np.round(iso['SN'], 6)}, PD {np.round(iso['PD'], 6)}, distance to FRC-QO "
              f"{iso['reference_distance']}")
    print("torus check at E: max distance / diameter", res["torus_check_E"]["max_distance_to_diameter"])
    if "PD9_PD12" in res:
        print("PD9..PD12", np.round(res["PD9_PD12"], 6), "cascade PD", res["cascade_PD"])
