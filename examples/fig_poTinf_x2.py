"""Paper Fig. poTinf_x2: the curve of homoclinic bifurcations of tori in (Omega, eps), two-dof.

Two coupled oscillators, O(3) reduced model. At eps = 0.03 the ROM cycles from HB1 and from
HB2 (the two FRC-QOs of Fig. homo_x1) are continued, with an adapted mesh, until their
period T_s reaches 5000: HB1's family ends at point A, HB2's at point C. From A the cycles of
period T_s = 5000 are continued with (Omega, eps) free (red, "Tinf curve"): it dips to its
smallest eps (eps_crit: below it the FRC-QO has no homoclinic bifurcation) and returns to
eps = 0.03 at C. Upper panel: the Tinf curve and the FRC-QOs on the level eps = 0.03
(magenta); lower panel: the period T_s along the two FRC-QOs (log scale), which grows
without bound at A and C. The paper finds eps_crit = 0.0232; in the paper's gauge
(``gauge="ssmtool"``, leading-order forcing, as here) the arc A -> C has its lowest eps at
0.02323 (T_s = 1000; 0.023246 at T_s = 5000), the paper's value; the normal-form gauge gives
0.0278, and with the forced terms raised both give 0.0271 (docs/fidelity.md, "Tinf critical
eps").

Run ``python examples/fig_poTinf_x2.py --out figures`` (about 4 minutes on 2 cores);
``--quick`` ends both FRC-QOs at T_s = 1000 and follows the Tinf curve for ``QUICK_STEPS``
steps each way (enough to pass eps_crit and reach C).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore.plotting import plot_branch, save_figure  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.homoclinic_tori import (  # noqa: E402
    CURVE_SETTINGS,
    eps_minimum_before_return,
    eps_level_crossings,
    homoclinic_approach,
    homoclinic_curve,
    smallest_eps,
)
from contcore_ssm import reduce  # noqa: E402

EPS = 0.03
#: Tinf steps each way with ``--quick``: in the paper's gauge the arc A -> C turns at eps 0.0232
#: and is back at eps = 0.03 (point C) after about 130 steps; 80 ended it at eps 0.0248
QUICK_STEPS = 160


def main(out_dir, quick: bool = False) -> dict:
    """Write ``poTinf_x2.png``; return it with Omega at A and C, the Tinf curve's crossings and eps_crit."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(two_dof(eps=EPS), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_poTinf_x2")
    period = 1000.0 if quick else 5000.0
    from_hb1 = homoclinic_approach(study, rom, period=period, sample_periods=(), hb=0, name="qo_hb1")
    from_hb2 = homoclinic_approach(study, rom, period=period, sample_periods=(), hb=1, name="qo_hb2")
    settings = attrs.evolve(CURVE_SETTINGS, max_steps=QUICK_STEPS if quick else 800)
    curve = homoclinic_curve(study, rom, from_hb1, settings=settings)
    omega_a = float(from_hb1.samples[-1].params["Omega"])
    omega_c_qo = float(from_hb2.samples[-1].params["Omega"])
    crossings = eps_level_crossings(curve, EPS)
    eps_crit = eps_minimum_before_return(curve, EPS)
    eps_lowest = smallest_eps(curve)
    lowest = int(np.argmin(np.abs(curve.column("eps") - eps_crit)))

    fig, (upper, lower) = plt.subplots(2, 1, figsize=(6, 7.5), sharex=True)
    w, e = curve.column("Omega"), curve.column("eps")
    for direction in (-1, 1):
        k = curve.column("direction") == direction
        upper.plot(w[k], e[k], "-", color="r", lw=1.2, label="Tinf curve" if direction == 1 else None)
    for qo, name in ((from_hb1.cycles, "HB1"), (from_hb2.cycles, "HB2")):
        upper.plot(qo.column("Omega"), qo.column("eps"), "-", color="m", lw=2.5,
                   label="FRC-QO, $\\epsilon$ = 0.03" if name == "HB1" else None)
        plot_branch(qo, "Omega", "T", ax=lower, color="m")
    upper.plot([omega_a], [EPS], "o", color="k", ms=6)
    upper.annotate("A", (omega_a, EPS), textcoords="offset points", xytext=(4, 6))
    upper.plot([omega_c_qo], [EPS], "s", color="k", mfc="none", ms=7)
    upper.annotate("C", (omega_c_qo, EPS), textcoords="offset points", xytext=(-12, 6))
    upper.plot([w[lowest]], [e[lowest]], "v", color="k", ms=6)
    upper.annotate(rf"$\epsilon_{{crit}}$ = {eps_crit:.4f}", (w[lowest], e[lowest]), textcoords="offset points",
                   xytext=(6, -4), fontsize=8)
    if eps_lowest < eps_crit - 1e-5:
        k = int(np.argmin(e))
        upper.plot([w[k]], [e[k]], "v", color="k", mfc="none", ms=6)
    lo, hi = min(w.min(), omega_c_qo), max(w.max(), omega_a)
    pad = 0.5 * (hi - lo)
    upper.set_xlim(lo - pad, hi + pad)
    upper.set_ylabel(r"$\epsilon$")
    upper.legend(fontsize=8, loc="best")
    upper.set_title(rf"homoclinic tori, cycles of $T_s$ = {period:.0f}, two-dof, O(3)", fontsize=10)
    for x in (omega_a, omega_c_qo):
        lower.axvline(x, color="0.6", lw=0.6, ls=":")
    lower.set_yscale("log")
    lower.set_xlabel(r"$\Omega$")
    lower.set_ylabel(r"period $T_s$ of the ROM cycle")
    path = out / "poTinf_x2.png"
    save_figure(fig, path)
    return {"figures": [path], "Omega_A": omega_a, "Omega_C_from_HB2": omega_c_qo,
            "Tinf_crossings_at_eps": crossings, "eps_crit": eps_crit, "eps_lowest": eps_lowest,
            "Omega_at_lowest": float(w[lowest]),
            "period": period, "messages": [from_hb1.cycles.message, from_hb2.cycles.message, curve.message]}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help=f"T_s = 1000, {QUICK_STEPS} steps along the Tinf curve")
    args = parser.parse_args()
    r = main(args.out, quick=args.quick)
    print(f"A: Omega = {r['Omega_A']:.6f}; C (end of FRC-QO from HB2): Omega = {r['Omega_C_from_HB2']:.6f}")
    print("Tinf curve crosses eps = 0.03 at Omega =", ", ".join(f"{x:.6f}" for x in r["Tinf_crossings_at_eps"]))
    print(f"eps_crit (arc A -> C) = {r['eps_crit']:.5f} at Omega = {r['Omega_at_lowest']:.6f}; "
          f"lowest eps on the computed curve {r['eps_lowest']:.5f}")
