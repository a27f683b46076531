"""Paper Fig. verify QO-z1z2: tori A-D of the shallow shell, SSM prediction against the full model.

O(5) SSM reduction (modes 1-2, 1:2 resonance, eps = 0.03). Four stable limit cycles of the
reduced model, i.e. invariant tori of the 1320-DOF shell: A (Omega = 149) and B (149.3) on the
FRC-QO from HB1, C (149.395) on the Period2 branch born at PD5 and D (paper 149.403) on the
Period4 branch born at the first PD point of Period2 (here that branch starts at 149.4042
and is stable up to 149.4077, so D is its stable cycle nearest 149.406). Each torus is the
continuation point nearest to its Omega (the returned Omega is the one used). From the
torus' point at the cycle's first state and forcing phase 0 the full model is marched
(generalized-alpha, rho_inf = 0.9, 500 steps per period as in the paper, one continuous run).
Left: the predicted torus (surface of its ``(z_out1, z_out2)`` values over the cycle and one
forcing period) with the full model's trajectory over its last 12 periods (black), drawn with
the forcing phase as the toroidal angle (``phase_embedding``). Right: the section
``t = 0 mod 2 pi / Omega`` in ``(z_out1, z_out2)``, predicted curve (blue) and the full
model's returns (red). Returned per torus: the largest
distance of a return from the predicted curve and the Hausdorff distance (which also counts
the curve's parts not yet visited), both relative to the curve's diameter in the 4D output
plane ``(z_out1, z_out2, z_out1'/Omega, z_out2'/Omega)``.

The paper ran 4500 periods per torus (days). ``python examples/fig_verify_QO_z1z2.py --out
figures`` marches FULL_PERIODS = 40 periods per torus (33 minutes on the shared 2-core
machine at load 10-12; 40 periods cover about a third of each section curve, so the
Hausdorff distance is then set by the unvisited part); ``--quick`` marches 3 periods per
torus and stops the doubled branches after 40 continuation steps (6 minutes at load 11).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import attrs
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from contcore_dynamics.torus_reference import curve_distance  # noqa: E402
from contcore_recipes.cascade import CASCADE_SETTINGS, period_doubling_cascade  # noqa: E402
from contcore_recipes.figures import fresh_study  # noqa: E402
from contcore_recipes.frc import frc_po, frc_qo  # noqa: E402
from contcore_recipes.torus_comparison import (  # noqa: E402
    cycle_state_samples, full_run, section_curve, section_distances, torus_surface,
)
from contcore_shell import shell  # noqa: E402
from contcore_ssm import reduce  # noqa: E402

OUTPUTS = ("z_out1", "z_out2")
OMEGA_RANGE = (144.0, 153.0)
PD_INDEX = 4  # PD5 in the paper's numbering along the FRC-QO
# D: the paper's 149.403 lies below this model's period-4 branch (PD at 149.4042); its stable
# part ends at the next PD (149.4077), and its first point is the degenerate doubled cycle
TARGETS = {"A": ("frc_qo", 149.0), "B": ("frc_qo", 149.3), "C": ("period2", 149.395), "D": ("period4", 149.406)}
FULL_PERIODS = 40
QUICK_PERIODS = 3
STEPS_PER_PERIOD = 500
SAVE_PER_PERIOD = 25
N_CURVE = 2000
MM = 1e3  # drawn in mm


def nearest_stable(branch, omega: float) -> int:
    """Index of the stable cycle of ``branch`` nearest to ``omega`` (the nearest cycle if none is stable)."""
    w = branch.column("Omega")
    stable = np.flatnonzero(branch.column("n_unstable") == 0)
    pool = stable if stable.size else np.arange(w.size)
    return int(pool[np.argmin(np.abs(w[pool] - omega))])


def compare_torus(rom, branch, index: int, n_periods: int) -> dict:
    """Predicted section curve and torus grid, full run from the curve, distances (see module docstring)."""
    states, omega, eps, period = cycle_state_samples(rom, branch, index, N_CURVE)
    curve, z0 = section_curve(rom, states, omega, eps, OUTPUTS)
    coarse, *_ = cycle_state_samples(rom, branch, index, max(60, int(12 * period)))
    surface = torus_surface(rom, coarse, omega, eps, period, OUTPUTS)
    run = full_run(rom.system, z0, omega, eps, n_periods, OUTPUTS, steps_per_period=STEPS_PER_PERIOD,
                   save_per_period=SAVE_PER_PERIOD)
    per_return = np.array([curve_distance(curve, run.returns[:, k : k + 1]).off_curve
                           for k in range(run.returns.shape[1])])
    return {"Omega": omega, "eps": eps, "T": period, "n_unstable": int(branch.column("n_unstable")[index]),
            "curve": curve, "surface": surface, "returns": run.returns, "trajectory": run.trajectory,
            "per_return_off_curve": per_return / section_distances(curve, run.returns)["diameter"],
            **section_distances(curve, run.returns)}


def phase_embedding(z1, z2, phase, radius):
    """3D points of the torus with the forcing phase as the toroidal angle:
    ``((R + z_out1) cos phi, (R + z_out1) sin phi, z_out2)`` -- the section at phase ``phi`` is the
    ``(z_out1, z_out2)`` curve placed in the half-plane of angle ``phi``."""
    return (radius + z1) * np.cos(phase), (radius + z1) * np.sin(phase), z2


def _draw(fig, row: int, name: str, torus: dict):
    ax3 = fig.add_subplot(4, 2, 2 * row + 1, projection="3d", computed_zorder=False)
    s = MM * torus["surface"]
    radius = 2.5 * float(np.max(np.abs(s[0])))
    phase = np.linspace(0.0, 2 * np.pi, s.shape[2])[None, :] * np.ones((s.shape[1], 1))
    ax3.plot_surface(*phase_embedding(s[0], s[1], phase, radius), color="c", alpha=0.3, linewidth=0,
                     antialiased=False, zorder=1)
    tail = MM * torus["trajectory"][:, -12 * SAVE_PER_PERIOD - 1 :]  # the last 12 periods
    tail_phase = 2 * np.pi * np.arange(tail.shape[1]) / SAVE_PER_PERIOD  # the run starts at phase 0
    ax3.plot(*phase_embedding(tail[0], tail[1], tail_phase, radius), "k-", linewidth=0.5, zorder=5)
    ax3.set_xlabel(r"$(R + z_{out1}) \cos \Omega t$ [mm]", fontsize=7)
    ax3.set_ylabel(r"$(R + z_{out1}) \sin \Omega t$ [mm]", fontsize=7)
    ax3.set_zlabel(r"$z_{out2}$ [mm]", fontsize=7)
    ax3.set_title(f"torus {name}: $\\Omega$ = {torus['Omega']:.4f}, T = {torus['T']:.3f} s", fontsize=9)
    ax = fig.add_subplot(4, 2, 2 * row + 2)
    c = MM * torus["curve"]
    ax.plot(np.append(c[0], c[0, 0]), np.append(c[1], c[1, 0]), "b-", linewidth=1.0, label="SSM prediction")
    r = MM * torus["returns"]
    ax.plot(r[0], r[1], "o", color="r", markersize=3, markerfacecolor="none", label="full system")
    ax.set_xlabel(r"$z_{out1}$ [mm]")
    ax.set_ylabel(r"$z_{out2}$ [mm]")
    ax.set_title(f"{name}: off curve {torus['off_curve']:.2e}, Hausdorff {torus['hausdorff']:.2e} "
                 f"(/diameter), {r.shape[1] - 1} periods", fontsize=8)
    ax.legend(fontsize=7)


def main(out_dir, quick: bool = False) -> dict:
    """Write ``verify_QO_z1z2.png``; return it with each torus' parameters and distances."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rom = reduce(shell(), master=(0, 1), order=5, resonance=(1, 2), gauge="ssmtool")
    study = fresh_study(out / "study_verify_QO_z1z2")
    frc_po(study, rom, OMEGA_RANGE, outputs=OUTPUTS)
    qo = frc_qo(study, rom, "frc_po", hb=0, outputs=OUTPUTS)
    settings = attrs.evolve(CASCADE_SETTINGS, max_steps=40) if quick else CASCADE_SETTINGS
    pd5 = qo.special("PD")[PD_INDEX]
    names = period_doubling_cascade(study, rom, "frc_qo", pd5.label, depth=2, max_branches=1,
                                    settings=settings, outputs=OUTPUTS)
    branches = {"frc_qo": qo, "period2": study.load(names[0]), "period4": study.load(names[1])}
    n_periods = QUICK_PERIODS if quick else FULL_PERIODS
    tori = {}
    for name, (run, omega) in TARGETS.items():
        branch = branches[run]
        tori[name] = compare_torus(rom, branch, nearest_stable(branch, omega), n_periods)
    fig = plt.figure(figsize=(11, 17))
    for row, (name, torus) in enumerate(tori.items()):
        _draw(fig, row, name, torus)
    fig.tight_layout()
    path = out / "verify_QO_z1z2.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    keys = ("Omega", "eps", "T", "n_unstable", "off_curve", "hausdorff", "diameter", "per_return_off_curve")
    return {"figures": [path], "n_periods": n_periods, "steps_per_period": STEPS_PER_PERIOD,
            "tori": {name: {k: t[k] for k in keys} for name, t in tori.items()},
            "T_at_PD5": float(pd5.params["T"])}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="figures", help="folder for the PNG and the study")
    parser.add_argument("--quick", action="store_true", help="3 periods per torus")
    args = parser.parse_args()
    result = main(args.out, quick=args.quick)
    print(f"{result['n_periods']} periods x {result['steps_per_period']} steps per torus")
    for name, t in result["tori"].items():
        print(f"torus {name}: Omega {t['Omega']:.5f}, T {t['T']:.4f}, n_unstable {t['n_unstable']}, "
              f"off curve {t['off_curve']:.3e}, Hausdorff {t['hausdorff']:.3e} of diameter {t['diameter']:.3e} m")
