"""The paper's recipes on the two-DOF system (O(3), eps = 0.01): wall time and one accuracy each.

Every recipe runs into one study (reduced settings where a full run takes minutes: FRC-QO
stopped after 150 steps, curves 60 steps per direction); the table gives the points computed,
the wall time and an independent accuracy figure:

* PD curve: ``|mu + 1|`` of the multiplier by DOP853 variational integration at the curve's end;
* SN curve: distance of the second multiplier to 1 (DOP853);
* cascade: ``T(start) / (2 T(PD)) - 1`` and the PD points found on the period-2 branch;
* isolas: distance (in the scaled (Omega, T, ptp) space) of the branch to the FRC-QO;
* attractors: largest deviation of the stroboscopic x1 from the FRC-PO orbit at Omega = 1.09;
* frc-po-full: largest relative distance of the full system's NS points to the ROM's HB points;
* validate: mean / max distance of the simulated full-system torus to its predicted curve.

Run: ``python benchmarks/bench_recipes.py``.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import attrs
import numpy as np
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "plugins"), str(ROOT / "problems")]

from contcore import Study  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_recipes import (  # noqa: E402
    attractors, frc_po, frc_po_full, frc_qo, isolas, pd_curves, period_doubling_cascade, sn_curves, validate,
)
from contcore_recipes.cascade import CASCADE_SETTINGS  # noqa: E402
from contcore_recipes.curves import CURVE_SETTINGS  # noqa: E402
from contcore_recipes.frc import QO_SETTINGS  # noqa: E402
from contcore_recipes.isolas import ISOLA_SETTINGS  # noqa: E402
from contcore_recipes.validation import bifurcation_check  # noqa: E402
from contcore_ssm import reduce  # noqa: E402


def multipliers(field, branch, k):
    u, period = branch.solutions[k], branch.column("T")[k]
    p = np.array([branch.column("Omega")[k], branch.column("eps")[k]])
    n = field.dim

    def rhs(t, y):
        return np.concatenate([field.f(y[:n], p), (field.dfdx(y[:n], p) @ y[n:].reshape(n, n)).ravel()])

    sol = solve_ivp(rhs, (0, period), np.concatenate([u[:n], np.eye(n).ravel()]), method="DOP853",
                    rtol=1e-11, atol=1e-13)
    return np.linalg.eigvals(sol.y[n:, -1].reshape(n, n))


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def main():
    rom = reduce(two_dof(), master=(0, 1), order=3, resonance=(1, 2))
    study = Study(tempfile.mkdtemp(prefix="bench_recipes_"), save_every=10_000)
    rows = []
    po, t = timed(lambda: frc_po(study, rom, (0.7, 1.1)))
    rows.append(("frc-po", po.n_points, t, f"{len(po.special('SN'))} SN, {len(po.special('HB'))} HB"))
    qo, t = timed(lambda: frc_qo(study, rom, "frc_po", ntst=40, settings=attrs.evolve(QO_SETTINGS, max_steps=150)))
    rows.append(("frc-qo (150 steps)", qo.n_points, t, f"labels {[(p.kind, p.label) for p in qo.special_points[1:-1]]}"))
    curve = attrs.evolve(CURVE_SETTINGS, h0=1e-2, hmax=0.5, max_steps=60)
    (name,), t = timed(lambda: pd_curves(study, rom, "frc_qo", settings=curve))
    b = study.load(name)
    err = max(np.min(np.abs(multipliers(rom.cartesian, b, k) + 1)) for k in (0, b.n_points - 1))
    rows.append(("pd-curves (1 curve)", b.n_points, t,
                 f"eps in [{b.column('eps').min():.5f}, {b.column('eps').max():.5f}], |mu+1| {err:.1e}"))
    (name,), t = timed(lambda: sn_curves(study, rom, "frc_qo", labels=[2], settings=curve))
    b = study.load(name)
    err = np.sort(np.abs(multipliers(rom.cartesian, b, b.n_points - 1) - 1))[1]
    rows.append(("sn-curves (1 curve)", b.n_points, t, f"second |mu-1| {err:.1e}"))
    names, t = timed(lambda: period_doubling_cascade(study, rom, "frc_qo", 4, depth=2, max_branches=1,
                                                     settings=attrs.evolve(CASCADE_SETTINGS, max_steps=60)))
    p2 = study.load(names[0])
    pd = [p for p in qo.special("PD") if p.label == 4][0]
    rows.append(("cascade (depth 2)", sum(study.load(n).n_points for n in names), t,
                 f"T0/(2 T_PD) - 1 = {p2.column('T')[0] / (2 * pd.params['T']) - 1:.1e}, "
                 f"{len(p2.special('PD'))} PD on period-2"))
    k = np.flatnonzero(po.column("n_unstable") > 0)
    k = k[np.argmin(np.abs(po.column("Omega")[k] - 0.9884))]
    reports, t = timed(lambda: isolas(study, rom, [po.column("Omega")[k]], [1.01 * po.solutions[k][:4]],
                                      reference="frc_qo", settings=attrs.evolve(ISOLA_SETTINGS, max_steps=60)))
    rows.append(("isolas", study.load(reports[0].run).n_points, t,
                 f"closed {reports[0].closed}, distance to frc_qo {reports[0].reference_distance:.1e}"))
    j = np.argmin(np.abs(po.column("Omega") - 1.09) + po.column("amp.x1"))
    omega, x = po.column("Omega")[j], po.solutions[j][:4]
    pts, t = timed(lambda: attractors(study, rom, (omega - 0.01, omega), n_values=5, n_transient=3000.0,
                                      n_record=500.0, initial_states=[1.001 * x], workers=2))
    strobe = rom.poincare_points(x[:, None], omega)[0, 0]
    dev = np.max(np.abs(pts.strobe["x1"][pts.strobe_omega == omega] - strobe))
    rows.append(("attractors (5 Omega, 2 workers)", pts.omega.size, t, f"strobe x1 off FRC-PO by {dev:.1e}"))
    full, t = timed(lambda: frc_po_full(study, two_dof(), (0.9, 1.1), ends=("hi",), ntst=30))
    hb = [r["relative_distance"] for r in bifurcation_check(study, "frc_po", full) if r["kind"] == "HB"]
    rows.append(("frc-po-full (from 1.1 down)", study.load(full[0]).n_points, t, f"HB/NS rel. distance max {max(hb):.1e}"))
    result, t = timed(lambda: validate(study, rom, qo_run="frc_qo", index=30, n_periods=200))
    tor = result["torus"]
    rows.append(("validate (torus, 200 periods)", tor["n_points"], t,
                 f"mean {tor['mean_distance']:.3f}, max {tor['max_distance']:.3f} of the response"))
    print(f"{'recipe':34s} {'points':>7s} {'time [s]':>9s}  accuracy")
    for name, n, t, acc in rows:
        print(f"{name:34s} {n:7d} {t:9.2f}  {acc}")


if __name__ == "__main__":
    main()
