"""Paper Fig. verify L2&3 of system2: sections of the Period2 / Period4 tori A-D of the curved beam.

Curved beam (eq. system 2, eps = 0.01), O(3) reduced model. As in Fig. isola_q2&L3, the FRC-QO
from HB1 is continued past PD11; at PD9 and PD11 the cycles of doubled period (Period2) are
started and continued in Omega with T free, and at their PD points the Period4 cycles
(:func:`contcore_recipes.period_doubling_cascade`, depth 2). A and C are stable Period2 cycles
(from PD9 and PD11), B and D stable Period4 cycles (on each branch the stable point, away from
its special points, whose cycle is most clearly doubled). Each cycle mapped to the section
t = 0 mod 2 pi / Omega is a closed curve of the full period map (blue line); the full 10-dimensional model, started from one point
of the curve, is integrated and sampled at t = k 2 pi / Omega (red circles;
:mod:`contcore_dynamics.dense_simulation`).

Run ``python examples/fig_verify_L2_3_system2.py --out figures`` (about 10 minutes on 2 cores:
FRC-QO, two cascades, one slow period of each ROM cycle: 2100 to 4200 forcing periods per
torus); ``--quick`` stops the FRC-QO just past PD11 and records 300 periods per torus (about 4
minutes; the points then cover part of each curve).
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
from contcore_recipes import frc_po, frc_qo, period_doubling_cascade  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.frc import QO_SETTINGS  # noqa: E402
from contcore_recipes.torus_verification import rom_section  # noqa: E402
from contcore_recipes.validation import cycle_samples  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

EPS = 0.01
OMEGA_RANGE = (39.2, 39.7)
PD_INDEX = {"PD9": 8, "PD11": 10}  # along the FRC-QO from HB1 (paper numbering)
N_CURVE = 2000
MAX_MARKERS = 500  # full-system section points drawn per panel (all are measured)


def doubling_separation(rom, branch, index: int) -> float:
    """``max_t |x(t + T_s/2) - x(t)| / max_t |x(t)|`` of ROM cycle ``index``: zero at the PD point
    where a doubled cycle is born (it is the parent cycle run twice), large where it is clearly doubled."""
    x = cycle_samples(rom, branch, index, 256)
    return float(np.max(np.linalg.norm(np.roll(x, 128, axis=1) - x, axis=0)) / np.max(np.linalg.norm(x, axis=0)))


def most_doubled_stable(rom, branch, margin: int = 3):
    """The stable point of ``branch`` (``>= margin`` points from any special point) whose cycle is
    most clearly doubled (:func:`doubling_separation`), or None."""
    events = np.array([p.index for p in branch.special_points])
    stable = [k for k in np.flatnonzero(branch.column("n_unstable") == 0) if np.min(np.abs(events - k)) >= margin]
    if not stable:
        return None
    return int(max(stable, key=lambda k: doubling_separation(rom, branch, k)))


def cascade_points(study, rom) -> dict:
    """``{"A": (run, index), ...}``: stable Period2 (A, C) and Period4 (B, D) cycles from PD9, PD11."""
    qo = study.load("frc_qo")
    points = {}
    for (period2_name, period4_name), pd in zip((("A", "B"), ("C", "D")), PD_INDEX.values()):
        names = period_doubling_cascade(study, rom, "frc_qo", qo.special("PD")[pd].label, depth=2,
                                        prefix=f"cascade{pd + 1}")
        period2, period4 = names[0], names[1:]
        points[period2_name] = (period2, most_doubled_stable(rom, study.load(period2)))
        for name in period4:
            index = most_doubled_stable(rom, study.load(name))
            if index is not None:
                points[period4_name] = (name, index)
                break
    return points


def main(out_dir, quick: bool = False) -> dict:
    """Write ``verify_L2_3_system2.png``; return it and, per torus A-D, Omega, the run, the ROM
    curve, the full-system section points and their distances to the curve (relative to its diameter)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    system = beam(eps=EPS)
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_verify_L2_3_system2")
    frc_po(study, rom, OMEGA_RANGE)
    settings = attrs.evolve(QO_SETTINGS, max_steps=490) if quick else QO_SETTINGS
    frc_qo(study, rom, "frc_po", amplitude=3e-3, collapse=4e-3, settings=settings)
    points = cascade_points(study, rom)
    result = {"figures": [], "n_periods": {}}
    fig, axes = plt.subplots(2, 2, figsize=(10, 8.5))
    for ax, name in zip(axes.ravel(), "ABCD"):
        if name not in points or points[name][1] is None:
            ax.set_title(f"{name}: no stable cycle found")
            continue
        run, index = points[name]
        branch = study.load(run)
        curve, rho, omega, eps, period = rom_section(rom, branch, index, N_CURVE)
        # full mode: one slow period of the ROM cycle, so the points go once around the curve
        n_periods = 300 if quick else int(np.ceil(1.02 * period * omega / (2 * np.pi)))
        result["n_periods"][name] = n_periods
        full = DenseFirstOrder(system, omega, eps).simulate(curve[:, 0], n_periods, rtol=1e-9, atol=1e-12)
        distance = np.array([np.min(np.linalg.norm(curve - p[:, None], axis=0)) for p in full.T])
        diameter = float(np.max(np.linalg.norm(curve - curve.mean(axis=1, keepdims=True), axis=0)) * 2)
        step = max(1, full.shape[1] // MAX_MARKERS)
        ax.plot(full[0, ::step], full[1, ::step], "o", color="r", markerfacecolor="none", markersize=3,
                label="full system" + (f" (every {step}th point)" if step > 1 else ""))
        ax.plot(*np.hstack([curve, curve[:, :1]])[:2], "-", color="b", linewidth=1, label="SSM prediction",
                zorder=3)
        level = "Period2" if name in "AC" else "Period4"
        ax.set_title(rf"{name} ({level}), $\Omega$ = {omega:.6f}, {n_periods} periods", fontsize=10)
        ax.set_xlabel(r"$q_1$")
        ax.set_ylabel(r"$q_2$")
        ax.legend(fontsize=7, loc="best")
        result[name] = {"run": run, "index": index, "Omega": omega, "T_s": period, "rom_curve": curve,
                        "full_points": full, "distance": distance / diameter}
    fig.suptitle("Period-$2\\pi/\\Omega$ map sections of tori A-D, curved beam, $\\epsilon$ = 0.01, O(3)")
    path = out / "verify_L2_3_system2.png"
    save_figure(fig, path)
    result["figures"].append(path)
    return result


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="FRC-QO up to PD11, 300 periods per torus")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    for name in "ABCD":
        if name in result:
            r = result[name]
            print(f"{name}: Omega = {r['Omega']:.6f} ({r['run']}[{r['index']}], T_s = {r['T_s']:.1f}): full-system "
                  f"points within {r['distance'].max():.2e} of the predicted curve (relative to its diameter)")
