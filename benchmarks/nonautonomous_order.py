"""Convergence in the non-autonomous order ``k`` (forced terms ``eps q^k``) of the two-dof ROM.

For each gauge of the autonomous solves, SSM order ``q`` and forcing order ``k``:

* ``amplitudes``: ROM periodic-orbit amplitudes at eps = 0.01, Omega = 1.01, 1.02, 1.03 (stable
  branch right of HB2) against the full system's periodic orbits by shooting;
* ``sn``: the four SN of the FRC-PO at eps = 0.01 over Omega in [0.7, 1.1], and once the full
  system's folds by forced collocation (``frc_po_full``);
* ``tinf``: the critical eps of the fixed-period (T) family from HB1 at eps = 0.03 (the
  homoclinic limit of paper Fig. poTinf_x2).

Results are appended to a JSON file (one record per computation, so an interrupted run keeps
what it has).  Run::

    python benchmarks/nonautonomous_order.py --parts amplitudes,sn,tinf --orders 3,5 \
        --forcing 0,1,2 --gauges normal-form --out nonauto.json

The tinf part takes a few minutes per (gauge, q, k) on 2 cores; the rest seconds.
``python benchmarks/nonautonomous_order.py --table a.json [b.json ...]`` prints the markdown tables
of ``docs/fidelity_nonautonomous.md``.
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
from contcore_oscillators.two_dof import two_dof  # noqa: E402
from contcore_recipes import frc_po  # noqa: E402
from contcore_recipes.full_system import frc_po_full  # noqa: E402
from contcore_recipes.homoclinic import TINF_ADAPTATION, critical_eps, frc_po_from_above, large_period_cycles, tinf_curve  # noqa: E402,E501
from contcore_ssm import reduce  # noqa: E402

log = logging.getLogger("nonautonomous_order")


def rom_of(system, q, k, gauge):
    kwargs = {"forcing_order": k}
    if gauge != "normal-form" or "gauge" in inspect.signature(reduce).parameters:
        kwargs["gauge"] = gauge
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


def tables(paths) -> str:
    """Markdown tables of the records in the JSON files ``paths``."""
    records = [r for p in paths for r in json.loads(Path(p).read_text())]
    full = next((r["value"] for r in records if r["part"] == "sn-full"), None)
    lines = []
    amp = [r for r in records if r["part"] == "amplitudes"]
    if amp:
        lines += ["| gauge | O(q) | k | largest rel. amplitude error (x1, x2; Omega = 1.01-1.03) |", "|---|---|---|---|"]
        for r in amp:
            lines.append(f"| {r['gauge']} | {r['q']} | {r['k']} | {max(max(v) for v in r['value'].values()):.1e} |")
        lines.append("")
    sn_rows = [r for r in records if r["part"] == "sn"]
    if sn_rows:
        head = "| gauge | O(q) | k | SN Omegas (eps = 0.01) |"
        lines += [head + (" outer SN - full |" if full else ""), "|---|---|---|---|" + ("---|" if full else "")]
        for r in sn_rows:
            row = f"| {r['gauge']} | {r['q']} | {r['k']} | {', '.join(f'{w:.6f}' for w in r['value'])} |"
            if full:
                row += f" {max(r['value']) - max(full):+.1e} |"
            lines.append(row)
        if full:
            lines.append(f"| full system | - | - | {', '.join(f'{w:.6f}' for w in full)} | 0 |")
        lines.append("")
    tinf_rows = [r for r in records if r["part"] == "tinf"]
    if tinf_rows:
        lines += ["| gauge | O(q) | k | Tinf critical eps | Omega at T (eps = 0.03) |", "|---|---|---|---|---|"]
        for r in tinf_rows:
            v = r["value"]
            lines.append(f"| {r['gauge']} | {r['q']} | {r['k']} | {v['eps_crit']:.5f} | {v['Omega_at_T']:.6f} |")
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
