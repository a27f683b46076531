"""Convergence in the non-autonomous order ``k`` (forced terms ``eps q^k``) of the two-dof ROM.

For each gauge of the autonomous solves, SSM order ``q`` and forcing order ``k``:

* ``amplitudes``: ROM periodic-orbit amplitudes at eps = 0.01, Omega = 1.01, 1.02, 1.03 (stable
  branch right of HB2) against the full system's periodic orbits by shooting;
* ``sn``: the four SN of the FRC-PO at eps = 0.01 over Omega in [0.7, 1.1], and once the full
  system's folds by forced collocation (``frc_po_full``);
* ``tinf``: the critical eps of the fixed-period (T) family from HB1 at eps = 0.03 (the
  homoclinic limit of paper Fig. poTinf_x2);
* ``circle``: the slow period of the tori from HB1 near their homoclinic end at eps = 0.03,
  each model's against the full system's invariant circles (computed at the samples of the
  last model of the list).

Results are appended to a JSON file (one record per computation, so an interrupted run keeps
what it has).  Run::

    python benchmarks/nonautonomous_order.py --parts amplitudes,sn,tinf --orders 3,5 \
        --forcing 0,1,2 --gauges normal-form --out nonauto.json

The tinf part takes a few minutes per (gauge, q, k) on 2 cores; the rest seconds.
``python benchmarks/nonautonomous_order.py --table a.json [b.json ...]`` prints the markdown tables
of ``docs/fidelity.md`` (section "the non-autonomous order k").
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import inspect  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import logging  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

from contcore import Study  # noqa: E402
from contcore.errors import ConvergenceError  # noqa: E402
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_recipes import frc_po  # noqa: E402
from contcore_recipes.full_system import frc_po_full  # noqa: E402
from contcore_recipes.homoclinic import (  # noqa: E402
    TINF_ADAPTATION,
    critical_eps,
    frc_po_from_above,
    large_period_cycles,
    tinf_curve,
)
from contcore_ssm import reduce  # noqa: E402

log = logging.getLogger("nonautonomous_order")


def rom_of(system, q, k, gauge):
    kwargs = {"forcing_order": k}
    if "gauge" in inspect.signature(reduce).parameters:
        kwargs["gauge"] = gauge
    elif gauge != "normal-form":
        raise SystemExit(f"--gauges {gauge}: this checkout's reduce() has no `gauge` option (issue 14's "
                         "gauge work); use --gauges normal-form")
    return reduce(system, master=(0, 1), order=q, resonance=(1, 2), **kwargs)


def shoot(system, z0, Omega, eps, tol=1e-11):
    """Full-system periodic orbit by Newton on z(T) - z(0); returns (max|x1|, max|x2|)."""
    field = system.first_order_field()
    T, p, d = 2 * np.pi / Omega, np.array([Omega, eps]), z0.size

    def rhs(t, y):
        z, Phi = y[:d], y[d:].reshape(d, d)
        return np.concatenate([field.rhs(z, p, t), (field.jacobian_x(z, p, t) @ Phi).ravel()])

    for _ in range(15):
        sol = solve_ivp(rhs, (0, T), np.concatenate([z0, np.eye(d).ravel()]), method="DOP853", rtol=1e-12, atol=1e-14)
        residual = sol.y[:d, -1] - z0
        if np.linalg.norm(residual) < tol:
            break
        z0 = z0 - np.linalg.solve(sol.y[d:, -1].reshape(d, d) - np.eye(d), residual)
    orbit = solve_ivp(lambda s, z: field.rhs(z, p, s), (0, T), z0, method="DOP853", rtol=1e-12, atol=1e-14,
                      t_eval=np.linspace(0, T, 2049))
    return np.max(np.abs(orbit.y[:2]), axis=1)


def amplitudes(gauge, q, k, cache):
    system = two_dof()
    rom = rom_of(system, q, k, gauge)
    x, out = None, {}
    for Omega in (1.0, 1.01, 1.02, 1.03):
        x = rom.initial_fixed_point(Omega, guess=x)
        if Omega == 1.0:
            continue
        po = rom.periodic_orbit(x, Omega, n_samples=2049)
        key = f"{Omega}"
        if key not in cache:
            cache[key] = shoot(system, po.initial_state, Omega, 0.01).tolist()
        ref = np.array(cache[key])
        amp = np.array([rom.amplitude("x1", po), rom.amplitude("x2", po)])
        out[key] = (np.abs(amp - ref) / ref).tolist()
    return out


def sn(gauge, q, k, folder):
    rom = rom_of(two_dof(), q, k, gauge)
    study = Study(folder / f"sn_{gauge}_{q}_{k}", save_every=100000)
    # from both ends: at O(5) and beyond the branch from 0.7 folds at 0.958 back to 0.7
    folds = [p.params["Omega"] for p in frc_po(study, rom, (0.7, 1.1), name="up").special("SN")]
    folds += [p.params["Omega"] for p in frc_po_from_above(study, rom, (0.7, 1.1), name="down").special("SN")]
    unique = []
    for w in sorted(folds):
        if not unique or w - unique[-1] > 1e-6:
            unique.append(w)
    return unique


def sn_full(folder):
    study = Study(folder / "sn_full", save_every=100000)
    folds = []
    for run in frc_po_full(study, two_dof(), (0.7, 1.1)):
        folds += [p.params["Omega"] for p in study.load(run).special("SN")]
    return sorted(folds)


def tinf(gauge, q, k, folder, period):
    rom = rom_of(two_dof(eps=0.03), q, k, gauge)
    study = Study(folder / f"tinf_{gauge}_{q}_{k}", save_every=100000)
    po = frc_po_from_above(study, rom, (0.8, 1.3))
    hb1 = int(np.argmin([p.params["Omega"] for p in po.special("HB")]))
    approach = large_period_cycles(study, rom, "frc_po", hb=hb1, period=period, ntst=60, adaptation=TINF_ADAPTATION)
    curve = tinf_curve(study, rom, "tinf_approach", adaptation=TINF_ADAPTATION)
    omega_T = approach.special_points[-1].params["Omega"]
    return {"eps_crit": min(critical_eps(curve)), "Omega_at_T": omega_T, "EX": critical_eps(curve),
            "message": curve.message}


def circles(models, folder, period=1000.0, sample_periods=(250.0, 300.0, 350.0, 400.0, 500.0), n_modes=40):
    """Slow period ``T_s`` of the tori from HB1 at eps = 0.03 near the homoclinic end A: ROMs vs full system.

    Each model's cycles are continued from HB1 up to ``T = period``; the full system's invariant
    circles of the period map (Fourier collocation + Newton, independent of the SSM) are computed
    at the ``UZ`` samples of the last model, giving ``T_full = 2 pi (2 pi / Omega) / rho``.  Every
    model's ``T_s`` at those ``Omega`` is read off its final approach (``None`` where its family
    has already ended, i.e. past its own point A).
    """
    from contcore_recipes.homoclinic_tori import full_system_circle, homoclinic_approach

    approaches = {}
    for gauge, q, k in models:
        rom = rom_of(two_dof(eps=0.03), q, k, gauge)
        study = Study(folder / f"circle_{gauge}_{q}_{k}", save_every=100000)
        ap = homoclinic_approach(study, rom, period=period, sample_periods=sample_periods)
        T, W = ap.cycles.column("T"), ap.cycles.column("Omega")
        turns = np.flatnonzero(np.diff(np.sign(np.diff(T))) < 0) + 1
        first = int(turns.max()) if turns.size else 0
        approaches[(gauge, q, k)] = (rom, ap, W[first:], T[first:])
    rom, ap, _, _ = approaches[tuple(models[-1])]
    rows = []
    for point in ap.samples[:-1]:
        omega = point.params["Omega"]
        try:
            circle, _ = full_system_circle(rom, point, n_modes=n_modes)
        except ConvergenceError as exc:  # near the saddle the ROM guess can be outside Newton's basin
            rows.append({"Omega": omega, "T_full": None, "failed": str(exc)[:200]})
            log.info("%s", rows[-1])
            continue
        row = {"Omega": omega, "T_full": 2 * np.pi * (2 * np.pi / omega) / circle.rho}
        for key, (_, _, w, t) in approaches.items():
            order = np.argsort(w)
            inside = w.min() <= omega <= w.max()
            row["/".join(map(str, key))] = float(np.interp(omega, w[order], t[order])) if inside else None
        rows.append(row)
        log.info("%s", row)
    return {"rows": rows, "Omega_A": {"/".join(map(str, key)): float(a[2][-1]) for key, a in approaches.items()}}


def tables(paths) -> str:
    """Markdown tables of the records in the JSON files ``paths``."""
    records = [r for p in paths for r in json.loads(Path(p).read_text())]
    full = next((r["value"] for r in records if r["part"] == "sn-full"), None)
    lines = []
    def paired(part, value, fmt, label, reference=None):
        rows = [r for r in records if r["part"] == part]
        if not rows:
            return []
        gauges = sorted({r["gauge"] for r in rows})
        keys = sorted({(r["q"], r["k"]) for r in rows})
        by = {(r["gauge"], r["q"], r["k"]): value(r) for r in rows}
        head = "| O(q) | k | " + " | ".join(f"{label}, {g}" for g in gauges)
        head += " | gauge difference |" if len(gauges) == 2 else " |"
        if reference is not None:
            head += " full system |"
        out = [head, "|" + "---|" * (head.count("|") - 1)]
        for q, k in keys:
            vals = [by.get((g, q, k)) for g in gauges]
            cells = [fmt.format(v) if v is not None else "-" for v in vals]
            row = f"| {q} | {k} | " + " | ".join(cells)
            if len(gauges) == 2:
                row += f" | {abs(vals[0] - vals[1]):.1e}" if None not in vals else " | -"
            row += " |"
            if reference is not None:
                row += f" {reference:.6f} |"
            out.append(row)
        return out + [""]

    lines += paired("amplitudes", lambda r: max(max(v) for v in r["value"].values()), "{:.1e}",
                    "largest rel. amplitude error x1, x2 (eps = 0.01, Omega = 1.01-1.03)")
    lines += paired("sn", lambda r: max(r["value"]), "{:.6f}", "outer SN Omega (eps = 0.01)",
                    max(full) if full else None)
    lines += paired("tinf", lambda r: r["value"]["eps_crit"], "{:.5f}", "Tinf critical eps")
    lines += paired("tinf", lambda r: r["value"]["Omega_at_T"], "{:.6f}", "Omega at T (eps = 0.03)")
    return "\n".join(lines)


def main():
    if len(sys.argv) > 2 and sys.argv[1] == "--table":
        print(tables(sys.argv[2:]))
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", default="amplitudes,sn,tinf")
    ap.add_argument("--gauges", default="normal-form")
    ap.add_argument("--orders", default="3,5")
    ap.add_argument("--forcing", default="0,1,2")
    ap.add_argument("--period", type=float, default=1000.0)
    ap.add_argument("--out", default="nonautonomous_order.json")
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING, format="%(asctime)s %(name)s %(message)s")
    log.setLevel(logging.INFO)
    out = Path(args.out)
    records = json.loads(out.read_text()) if out.exists() else []
    done = {(r["part"], r["gauge"], r["q"], r["k"]) for r in records}
    cache = {}

    def save(record):
        records.append(record)
        out.write_text(json.dumps(records, indent=1))
        log.info("%s", record)

    parts = args.parts.split(",")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        if "circle" in parts:
            models = [(g, q, k) for g in args.gauges.split(",") for q in map(int, args.orders.split(","))
                      for k in map(int, args.forcing.split(",")) if k <= q - 1]
            t0 = time.perf_counter()
            save({"part": "circle", "gauge": args.gauges, "q": 0, "k": 0, "value": circles(models, folder, args.period),
                  "seconds": time.perf_counter() - t0})
        if "sn" in parts and ("sn-full", "-", 0, 0) not in done:
            t0 = time.perf_counter()
            save({"part": "sn-full", "gauge": "-", "q": 0, "k": 0, "value": sn_full(folder),
                  "seconds": time.perf_counter() - t0})
        for part in parts:
            for gauge in args.gauges.split(","):
                for q in map(int, args.orders.split(",")):
                    for k in map(int, args.forcing.split(",")):
                        if k > q - 1 or (part, gauge, q, k) in done:
                            continue
                        t0 = time.perf_counter()
                        if part == "circle":
                            continue
                        if part == "amplitudes":
                            value = amplitudes(gauge, q, k, cache)
                        elif part == "sn":
                            value = sn(gauge, q, k, folder)
                        else:
                            value = tinf(gauge, q, k, folder, args.period)
                        save({"part": part, "gauge": gauge, "q": q, "k": k, "value": value,
                              "seconds": time.perf_counter() - t0})


if __name__ == "__main__":
    main()
