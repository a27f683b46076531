"""The golden cases, how a case's study is summarised, and how two summaries are compared.

A case is one registered recipe of one problem at a CI-sized setting (small windows, low SSM
order, coarse meshes, few steps), run exactly as a user runs it: ``contcore run PROBLEM
RECIPE --set ... --out FOLDER``.  Its summary keeps, for every run the recipe wrote, the
status and the special points (type, every continuation parameter, the period ``T`` where
the run has one, and the ``amp.<output>`` amplitudes of the problem's declared outputs at
the point), plus the recipe's own files (``validation.json``, ``attractors/diagram.npz``).

Tolerances (:data:`TOLERANCES`) are per quantity; a value passes when
``|new - stored| <= atol + rtol * |stored|``.  Types and counts of special points, run names
and statuses must match exactly.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from contcore.cli import main
from contcore.plugin_manager import get_plugin_manager, problems
from contcore.study import Study

GOLDEN_FILE = Path(__file__).with_name("golden.json")

#: (rtol, atol) per quantity.  Parameters of special points are located by the Illinois method
#: to ``event_tol`` (1e-7 to 1e-9) in arclength; amplitudes are sampled maxima (deterministic);
#: simulation results (validation distances, attractor sections) come from adaptive
#: integrators whose step sequence reacts to the last bits of the start state.
TOLERANCES = {
    "param": (1e-6, 1e-9),
    "amp": (1e-5, 1e-12),
    "validation": (1e-3, 1e-9),
    "attractor": (1e-4, 1e-9),
}

#: Settings shared by the cases of one problem: an ``Omega`` window around the two HB points
#: of its FRC-PO (one fixed point at its lower end), coarse collocation.
_TWO_DOF = ("Omega=0.97:1.03", "ntst=30")
_BEAM = ("ntst=30",)
_SHELL = ("order=3", "Omega=144:150.2", "ntst=30")

#: name -> (problem, recipe, ``--set`` items).  The cases of the default run must stay under
#: 150 s of CPU on an idle 2-core machine (the default CI run); see :data:`SLOW`.
CASES = {
    "two-dof/frc-po": ("two-dof", "frc-po", ()),
    "two-dof/frc-qo": ("two-dof", "frc-qo", (*_TWO_DOF, "qo_steps=150")),
    "two-dof/pd-curves": ("two-dof", "pd-curves", (*_TWO_DOF, "qo_steps=150", "labels=4", "steps=10")),
    "two-dof/sn-curves": ("two-dof", "sn-curves", (*_TWO_DOF, "qo_steps=45", "labels=2", "steps=10")),
    "two-dof/cascade": ("two-dof", "cascade", (*_TWO_DOF, "qo_steps=150", "depth=1", "steps=10")),
    "two-dof/tinf": ("two-dof", "tinf", (*_TWO_DOF, "eps=0.01", "period=220", "steps=10")),
    "two-dof/isolas": ("two-dof", "isolas", (*_TWO_DOF, "qo_steps=45", "steps=10", "transient=500")),
    "two-dof/attractors": ("two-dof", "attractors", ("Omega=0.97:0.98", "n_values=3", "transient=300",
                                                      "record=150")),
    "two-dof/frc-po-full": ("two-dof", "frc-po-full", ("Omega=1.04:1.06", "ntst=20")),
    "two-dof/validate": ("two-dof", "validate", (*_TWO_DOF, "qo_steps=45", "periods=20")),
    "beam/frc-po": ("beam", "frc-po", ()),
    "beam/frc-qo": ("beam", "frc-qo", (*_BEAM, "qo_steps=45")),
    "beam/pd-curves": ("beam", "pd-curves", (*_BEAM, "qo_steps=45", "labels=2", "steps=10")),
    "beam/sn-curves": ("beam", "sn-curves", (*_BEAM, "qo_steps=45", "steps=10")),
    "beam/cascade": ("beam", "cascade", (*_BEAM, "qo_steps=45", "depth=1", "steps=10")),
    "beam/tinf": ("beam", "tinf", (*_BEAM, "period=100", "steps=10")),
    "beam/isolas": ("beam", "isolas", (*_BEAM, "qo_steps=45", "steps=10", "transient=500")),
    "beam/attractors": ("beam", "attractors", ("Omega=39.2:39.21", "n_values=3", "transient=300", "record=150")),
    "beam/frc-po-full": ("beam", "frc-po-full", ("Omega=39.2:39.3", "ntst=20")),
    "beam/validate": ("beam", "validate", (*_BEAM, "qo_steps=45", "periods=20")),
    "shell/frc-po": ("shell", "frc-po", _SHELL[:2]),
    "shell/frc-qo": ("shell", "frc-qo", (*_SHELL, "qo_steps=60")),
    "shell/pd-curves": ("shell", "pd-curves", (*_SHELL, "qo_steps=60", "steps=10")),
    "shell/sn-curves": ("shell", "sn-curves", (*_SHELL, "qo_steps=60", "steps=10")),
    "shell/cascade": ("shell", "cascade", (*_SHELL, "qo_steps=60", "depth=1", "steps=10")),
    "shell/tinf": ("shell", "tinf", ("order=3", "Omega=148.5:153", "ntst=30", "period=5.5", "steps=10")),
    "shell/isolas": ("shell", "isolas", (*_SHELL, "qo_steps=60", "steps=10", "transient=500")),
    "shell/attractors": ("shell", "attractors", ("order=3", "Omega=149.0:149.1", "n_values=3", "transient=300",
                                                 "record=150")),
    "shell/frc-po-full": ("shell", "frc-po-full", ("n_width=4", "n_length=8", "Omega=144.0:144.3")),
    "shell/validate": ("shell", "validate", (*_SHELL, "qo_steps=60", "periods=1", "transient_periods=0",
                                             "full_steps=3")),
}


#: Cases kept out of the default run (``pytest -m slow``): the shell's recipes that start from
#: its FRC-PO over the fold at 145-147.5 rad/s (540 points of a 1320-DOF model's outputs,
#: about 15 s each), where no start nearer the HB points converges from the linear response,
#: the shell's ``frc-po-full`` (Newmark shooting of the FE model, ~45 s even on a coarse mesh)
#: the beam's ``validate`` (its full 10-DOF FRC-PO by collocation over the window, ~1 min), and
#: the shell's ``frc-qo`` (about 20 s with its resume; the default run's 10-minute budget).
SLOW = {"beam/validate", "shell/frc-qo", "shell/frc-po-full", "shell/pd-curves", "shell/sn-curves", "shell/cascade",
        "shell/tinf", "shell/isolas", "shell/attractors", "shell/validate"}


def cli_arguments(case: str, folder) -> list:
    """``contcore`` arguments that run ``case`` into ``folder``."""
    problem, recipe, items = CASES[case]
    args = ["run", problem, recipe, "--out", str(folder)]
    for item in items:
        args += ["--set", item]
    return args


def run_case(case: str, folder) -> dict:
    """Run ``case`` through the command line into ``folder`` and return its summary."""
    code = main(cli_arguments(case, folder))
    if code != 0:
        raise AssertionError(f"contcore {' '.join(cli_arguments(case, folder))} exited with {code}")
    problem = CASES[case][0]
    outputs = problems(get_plugin_manager())[problem].outputs
    return summarize(Study(folder), outputs)


def _number(value) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def summarize(study: Study, outputs) -> dict:
    """The golden summary of every run and recipe file of ``study``."""
    runs = {}
    for name in study.runs:
        branch = study.load(name)
        points = []
        for sp_ in branch.special_points:
            entry = {"label": sp_.label, "type": sp_.kind,
                     "params": {k: _number(v) for k, v in sorted(sp_.params.items())}}
            amps = {o: _number(branch.columns[f"amp.{o}"][sp_.index]) for o in outputs
                    if f"amp.{o}" in branch.columns}
            if amps:
                entry["amp"] = amps
            points.append(entry)
        runs[name] = {"status": branch.status, "n_points": branch.n_points, "special_points": points}
    summary = {"runs": runs}
    validation = study.folder / "validation.json"
    if validation.exists():
        data = json.loads(validation.read_text())
        summary["validation"] = {
            "torus": {k: _number(data["torus"][k]) for k in ("Omega", "T", "max_distance", "mean_distance")},
            "bifurcations": [{"kind": row["kind"], "label": row["label"], "Omega": row["Omega"],
                              "full_Omega": row["full_Omega"]} for row in data.get("bifurcations", [])],
        }
    diagram = study.folder / "attractors" / "diagram.npz"
    if diagram.exists():
        with np.load(diagram) as arrays:
            omega, section, fixed = arrays["omega"], arrays["section"], arrays["fixed"]
            summary["attractors"] = [
                {"Omega": float(w), "n": int(np.sum(omega == w)), "fixed": int(np.sum(fixed[omega == w])),
                 "section_max": float(np.max(section[omega == w]))}
                for w in np.unique(omega)]
    return summary


def _finished(status: str) -> str:
    """A run's status class: ``ok`` and ``stopped`` (ended by a bound or the step count, the
    vocabulary of issue 15 for what was ``ok`` before) are both a finished run."""
    return "finished" if status in ("ok", "stopped") else status


def _close(new, old, kind) -> bool:
    if old is None or new is None:
        return old is None and new is None
    rtol, atol = TOLERANCES[kind]
    return abs(new - old) <= atol + rtol * abs(old)


def compare(new: dict, old: dict) -> list:
    """Differences between a fresh summary and the stored one (empty when they agree)."""
    problems_ = []
    if sorted(new["runs"]) != sorted(old["runs"]):
        return [f"runs {sorted(new['runs'])} != stored {sorted(old['runs'])}"]
    for name, run in old["runs"].items():
        got = new["runs"][name]
        if _finished(got["status"]) != _finished(run["status"]):
            problems_.append(f"{name}: status {got['status']!r} != stored {run['status']!r}")
        kinds = [p["type"] for p in got["special_points"]]
        stored = [p["type"] for p in run["special_points"]]
        if kinds != stored:
            problems_.append(f"{name}: special points {kinds} != stored {stored}")
            continue
        for p, q in zip(got["special_points"], run["special_points"]):
            where = f"{name} label {q['label']} ({q['type']})"
            for key, value in q["params"].items():
                if not _close(p["params"].get(key), value, "param"):
                    problems_.append(f"{where}: {key} = {p['params'].get(key)!r}, stored {value!r}")
            for key, value in q.get("amp", {}).items():
                if not _close(p.get("amp", {}).get(key), value, "amp"):
                    problems_.append(f"{where}: amp.{key} = {p.get('amp', {}).get(key)!r}, stored {value!r}")
    problems_ += _compare_validation(new.get("validation"), old.get("validation"))
    problems_ += _compare_attractors(new.get("attractors"), old.get("attractors"))
    return problems_


def _compare_validation(new, old) -> list:
    if old is None or new is None:
        return [] if old is new else [f"validation.json: {'missing' if new is None else 'unexpected'}"]
    out = [f"validation torus {k} = {new['torus'][k]!r}, stored {v!r}" for k, v in old["torus"].items()
           if not _close(new["torus"][k], v, "validation")]
    if len(new["bifurcations"]) != len(old["bifurcations"]):
        return out + [f"validation: {len(new['bifurcations'])} bifurcation rows, stored {len(old['bifurcations'])}"]
    for a, b in zip(new["bifurcations"], old["bifurcations"]):
        if (a["kind"], a["label"]) != (b["kind"], b["label"]) or not (
                _close(a["Omega"], b["Omega"], "param") and _close(a["full_Omega"], b["full_Omega"], "param")):
            out.append(f"validation bifurcation {a} != stored {b}")
    return out


def _compare_attractors(new, old) -> list:
    if old is None or new is None:
        return [] if old is new else [f"attractors/diagram.npz: {'missing' if new is None else 'unexpected'}"]
    if len(new) != len(old):
        return [f"attractors: {len(new)} Omega values, stored {len(old)}"]
    return [f"attractors {a} != stored {b}" for a, b in zip(new, old)
            if (a["n"], a["fixed"]) != (b["n"], b["fixed"])
            or not (_close(a["Omega"], b["Omega"], "param") and _close(a["section_max"], b["section_max"], "attractor"))]


def dump(golden: dict) -> str:
    """``golden.json`` text: one line per special point, so that a diff shows what moved."""
    lines = ["{"]
    cases = list(golden)
    for i, case in enumerate(cases):
        body = dict(golden[case])
        runs = body.pop("runs")
        lines.append(f"  {json.dumps(case)}: {{")
        lines.append('    "runs": {')
        for j, (name, run) in enumerate(runs.items()):
            head = json.dumps({k: v for k, v in run.items() if k != "special_points"})[1:-1]
            lines.append(f"      {json.dumps(name)}: {{{head}, \"special_points\": [")
            points = run["special_points"]
            lines += [f"        {json.dumps(p)}" + ("," if k < len(points) - 1 else "") for k, p in enumerate(points)]
            lines.append("      ]}" + ("," if j < len(runs) - 1 else ""))
        lines.append("    }" + ("," if body else ""))
        for j, (key, value) in enumerate(body.items()):
            lines.append(f"    {json.dumps(key)}: {json.dumps(value)}" + ("," if j < len(body) - 1 else ""))
        lines.append("  }" + ("," if i < len(cases) - 1 else ""))
    lines.append("}")
    return "\n".join(lines) + "\n"


def load_golden() -> dict:
    """The stored summaries by case name."""
    return json.loads(GOLDEN_FILE.read_text()) if GOLDEN_FILE.exists() else {}
