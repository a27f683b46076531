"""Order convergence of the paper's headline numbers in both gauges (``docs/fidelity.md``).

For each quantity the script computes its value from the SSM-reduced model at the requested
orders (default O(3), O(5), O(7)) in the gauges ``"ssmtool"`` (the paper's) and
``"normal-form"`` (see ``contcore_ssm.homological``), and, where the codebase can, the value of
the full system; it prints one markdown row per quantity: ``quantity | paper | full system |
<gauge> O(q) ... | k`` (the last column, the order of the non-autonomous part, is the
leading order ``k = 0`` until the forced terms of higher order exist).

Two-dof rows (``--problem two-dof``, all computed):

* ``hb``: the HB points of the FRC-PO at eps = 0.01, run from both ends of [0.7, 1.1] (full
  system: NS points of the forced collocation FRC, ``frc_po_full``);
* ``sn``: its four SN points (full system: SN/BP points of the same runs; the far-left fold lies
  outside the window and is left out);
* ``qo``: PD / SN counts of the FRC-QO from HB1 at eps = 0.005, 0.01, 0.0135 (paper, O(7):
  10 / 20 / 22 of each);
* ``tinf``: at eps = 0.03, Omega where the cycles from HB1 reach T = 5000 (Omega_homo, paper
  0.9963) and the smallest eps of the T = 5000 family (eps_crit, paper 0.0232);
* ``curves``: the paper's way of counting the FRC-QO's PD / SN at eps = 0.005 and 0.0135 (its
  PD and SN curves of tori are started from the eps = 0.01 points only, Fig. po2PD_x1): every
  PD / SN point of the eps = 0.01 FRC-QO is continued in ``(Omega, eps)`` over eps in
  ``--curve-eps`` (default the paper's [1e-4, 0.03]; a narrower window around the levels is
  cheaper, but a curve that leaves it and comes back is cut there) with ``pd_curves`` /
  ``sn_curves``, and the curves' crossings of each level are
  counted (``level_crossings``, repeats closer than 1e-5 merged), next to how many of them are
  PD / SN points of that level's one-parameter FRC-QO from HB1 (within 1e-4) and how many
  points that branch has (``--curve-steps``, ``--curve-hmax``: the curves' step limit, default
  400, and largest step, default 0.5; the steps are at ``hmax`` almost everywhere);
* ``unreached`` (with ``curves``): every PD / SN point of a level's FRC-QO that no curve from
  eps = 0.01 crosses is continued itself, over eps between the level and 0.01 (0.0005 beyond
  each), and the script reports where its curve goes: the level's other points it passes
  through, whether it reaches eps = 0.01, its eps extrema (``EX``) and cusps of cycles (``CPC``)
  in between, and why each direction ended; a pair of such points joined by an eps extremum or
  a cusp between 0.01 and the level is born (or dies) there, so no curve from eps = 0.01 can
  reach it inside that band;
* ``upper`` (with ``qo``): every PD / SN point of a level's FRC-QO (the levels other than
  0.01) continued upward, over eps from just below the level to the top of ``--curve-eps``
  (the paper's 0.03): the crossings of the level that are not points of the branch from HB1
  (more than 1e-4 from each of its points of that kind) are folds / PDs of other families that
  the paper's curves, run to its eps = 0.03, cross and count: the paper's count at the level
  is the branch points that the ``curves`` row's curves reach plus the off-branch crossings
  of the arms above those points (its eps = 0.0135 SN: 20 + 2, ``docs/fidelity.md``); also
  the arms' EX / CPC points and why each ended;
* ``cascade``: the two PDs of the period-2 branch from the FRC-QO's PD nearest Omega = 1.0005
  (paper: about 1.0025 and 1.003);
* ``mle``: the maximum Lyapunov exponent at Omega = 1.0027, eps = 0.01 (paper 0.001), from the
  state of ``examples/fig_chaos_x2.py``, 5000 forcing periods after 1500.

Beam rows (``--problem beam``; the gauges coincide on the beam because its 1:2 resonance is
detuned by 1.3e-4, above ``EXACT_RESONANCE_TOL``): ``hb``, ``sn`` (FRC-PO over [39.2, 39.7]),
``qo`` (PD/SN counts of the FRC-QO, ``amplitude=3e-3, collapse=4e-3``, at ``--qo-eps``, default
0.01; with the ``Omega`` turning points counted from the stored points, independently of the SN
test), ``mle`` (the two strange attractors at Omega = 39.4745 / 39.4834 from the basin starts
of ``contcore_beam.coexisting_attractors``, 5000 time units after 3000; paper 0.0038 / 0.0041)
and ``sb`` (eps_SBA / eps_SBB: the local minima of eps in (0.01, 0.011) along the fold curves of
tori through SN1 of Isola1 and SN7 of Isola2, the kernel's EX events, as in
``examples/fig_isolapo2SN_3D.py``; the isolas are the branches through the stable cycles E and F
at eps = 0.01; paper: figure only, between its levels 0.01 and 0.011) and ``isola`` (the SN / PD
counts on the first turn of each isola through E and F at eps = 0.01, as
``examples/fig_isola_q2_L3.py``; paper Sect. 4.4: 4 SN and 2 PD each).

Shell rows (``--problem shell``, eps = 0.03, gauges coincide, detuning 1.1e-3): ``hb``, ``sn``
(FRC-PO over [144, 153]), ``qo`` (PD/SN counts of the FRC-QO from HB1 up to its first approach
to HB2: the run can step over the collapse and retrace the family, see
``docs/problems/shell.md``) and ``mle`` (Omega = 149.41, from the perturbed fixed point after
300 s, 1000 s with QR every 1 s, in 1/s; paper 0.0534).

Run: ``nice python benchmarks/fidelity_table.py --problem two-dof [--orders 3 5 7]
[--gauges ssmtool normal-form] [--rows hb sn qo tinf cascade mle] [--full]`` (two-dof, all rows,
three orders, two gauges: about an hour on 2 cores; ``--full`` adds the full system's FRC and,
with ``mle`` in ``--rows``, its exponents on the same attractors: two-dof and beam).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import logging  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from contcore import Study  # noqa: E402
from contcore_recipes import frc_po, frc_qo, period_doubling_cascade  # noqa: E402
from contcore_recipes.full_system import frc_po_full  # noqa: E402
from contcore_recipes.isola_folds import distinct  # noqa: E402
from contcore_recipes.homoclinic import (TINF_ADAPTATION, critical_eps, frc_po_from_above,  # noqa: E402
                                         large_period_cycles, tinf_curve)
from contcore_ssm import reduce  # noqa: E402

PAPER = {
    "two-dof": {"hb": "two (figure only)", "sn": "four (figure only)",
                "qo": "10 / 20 / 22 PD and SN (O(7))", "Omega_homo": "0.9963", "eps_crit": "0.0232",
                "cascade": "~1.0025, ~1.003", "mle": "0.001"},
    "beam": {"hb": "two (figure: in [39.44, 39.52])", "sn": "four (figure only)", "qo": "20 PD, 20 SN",
             "mle": "0.0038, 0.0041", "sb": "figure only (in (0.01, 0.011))",
             "isola": "E: 4 SN / 2 PD, F: 4 SN / 2 PD"},
    "shell": {"hb": "two (figure)", "sn": "four (figure)", "qo": "12 PD, 6 SN", "mle": "0.0534"},
}
QO_EPS = (0.005, 0.01, 0.0135)
# the beam's isola fold curves: Omega windows of Isola1 / Isola2 and of the isola runs
# (examples/fig_isolapo2SN_3D.py), and the eps interval the paper samples eps_SB in
ISOLA_CURVE_WINDOWS = ((39.47, 39.476), (39.482, 39.486))
ISOLA_WINDOW = (39.46, 39.50)
SB_RANGE = (0.01, 0.011)


def _study():
    return Study(tempfile.mkdtemp(prefix="fidelity_"), save_every=100000)


def _omegas(branch, kinds):
    return sorted(p.params["Omega"] for k in kinds for p in branch.special(k))


def _build(problem, eps):
    if problem == "two-dof":
        from contcore_oscillators.two_dof import two_dof
        return two_dof(eps=eps), (0.7, 1.1)
    if problem == "shell":
        from contcore_shell import shell
        return shell(eps=0.03), (144.0, 153.0)
    from contcore_beam import beam
    return beam(eps=eps), (39.2, 39.7)


def _first_pass(branch, hb_omegas):
    """Special points of an FRC-QO up to its smallest cycle on the HB2 side of the window: a run
    that steps over the collapse at HB2 retraces the family back to HB1 and would count every
    point twice (the shell, ``docs/problems/shell.md``)."""
    size = np.max([branch.column(c) for c in branch.columns if c.startswith("ptp.")], axis=0)
    far = branch.column("Omega") >= 0.5 * (min(hb_omegas) + max(hb_omegas))
    stop = int(np.flatnonzero(far)[np.argmin(size[far])]) if far.any() else branch.n_points
    return [p for p in branch.special_points if p.index <= stop]


def _turning_points(branch):
    """Turning points of Omega along the stored points (independent of the SN test function)."""
    w = branch.column("Omega")
    return int(np.count_nonzero(np.sign(np.diff(w[1:])) != np.sign(np.diff(w[:-1]))))


def _po_through_the_hopf_points(study, rom, window, eps=None):
    """``(run, hb)``: an FRC-PO run passing both HB points and the index of HB1 (smallest Omega) in it.

    At larger eps or order the branch from the lower window end folds back to it before the
    resonance (two-dof: eps = 0.0135 at O(3), eps = 0.01 at O(5)); then the run from the upper
    end is used.
    """
    po = frc_po(study, rom, window, eps=eps, name="frc_po")
    if len(po.special("HB")) < 2:
        po = frc_po_from_above(study, rom, window, eps=eps, name="frc_po_down")
    hbs = [p.params["Omega"] for p in po.special("HB")]
    return po.name, int(np.argmin(hbs))


def rom_rows(problem, order, gauge, rows, qo_eps=QO_EPS, forcing_order=0, curve_eps=(1e-4, 0.03),
             curve_settings=None):
    """``{quantity: value}`` of the reduced model at one order, gauge and non-autonomous order
    ``forcing_order`` (the ``eps q^k`` terms, ``k <= order - 1``; FRC-QO at ``qo_eps``; the
    curves of the ``curves`` row over ``eps in curve_eps``, with ``curve_settings``, default
    ``contcore_recipes.curves.CURVE_SETTINGS``)."""
    out = {}
    system, window = _build(problem, 0.01)
    rom = reduce(system, master=(0, 1), order=order, resonance=(1, 2), gauge=gauge, forcing_order=forcing_order)
    study = _study()
    po = frc_po(study, rom, window)
    # at O(5)/O(7) the branch from the lower end can fold back to it: run from the upper end too
    above = frc_po_from_above(study, rom, window, name="frc_po_above")
    for kind in ("HB", "SN"):
        out[kind.lower()] = sorted({round(w, 6) for b in (po, above) for w in _omegas(b, (kind,))})
    qo_options = {"amplitude": 3e-3, "collapse": 4e-3} if problem == "beam" else {}
    if problem == "shell":
        qo_eps = (0.03,)
        qo_options = {"outputs": ("z_out1",)}
    qo_runs = {}  # eps -> (study, FRC-QO, its first pass): the cascade and curves rows start from eps = 0.01
    if "qo" in rows:
        counts = []
        for eps in qo_eps:
            s = _study()
            run, hb = _po_through_the_hopf_points(s, rom, window, eps)
            qo = frc_qo(s, rom, run, hb=hb, **qo_options)
            first = _first_pass(qo, [p.params["Omega"] for p in s.load(run).special("HB")])
            qo_runs[eps] = (s, qo, first)
            counts.append((eps, sum(p.kind == "PD" for p in first), sum(p.kind == "SN" for p in first)))
            out.setdefault("turning_points", []).append((eps, _turning_points(qo)))
        out["qo"] = counts
    if "curves" in rows and problem == "two-dof":
        if 0.01 not in qo_runs:
            raise SystemExit("the curves row starts from the qo row's eps = 0.01 FRC-QO: pass --rows qo curves")
        out["curves"], cuts = _curve_crossings(rom, qo_runs, [e for e in qo_eps if e != 0.01], curve_eps,
                                               curve_settings)
        if "unreached" in rows:
            out["unreached"] = _unreached(rom, qo_runs, cuts, curve_settings)
    if "upper" in rows and problem == "two-dof":
        if not qo_runs:
            raise SystemExit("the upper row starts from the qo row's FRC-QOs: pass --rows qo upper")
        out["upper"] = _upper_arms(rom, qo_runs, [e for e in qo_eps if e != 0.01], curve_eps, curve_settings)
    if "mle" in rows and problem != "two-dof":
        out["mle"] = _mle(problem, rom)
    if "sb" in rows and problem == "beam":
        out["sb"], out["sb_extrema"] = _isola_merges(rom)
    if "isola" in rows and problem == "beam":
        out["isola"] = _isola_counts(rom)
    if problem != "two-dof":
        return out
    if "cascade" in rows:
        if 0.01 in qo_runs:
            s, qo, _ = qo_runs[0.01]
        else:
            s = _study()
            run, hb = _po_through_the_hopf_points(s, rom, window)
            qo = frc_qo(s, rom, run, hb=hb)
        pds = qo.special("PD")
        start = min(pds, key=lambda p: abs(p.params["Omega"] - 1.0005))
        runs = period_doubling_cascade(s, rom, qo.name, start.label, depth=1)
        # the period-2 branch is run both ways from its start: each PD is found twice
        out["cascade"] = (start.params["Omega"], distinct(_omegas(s.load(runs[0]), ("PD",)), tol=1e-8).tolist())
    if "tinf" in rows:
        rom03 = reduce(_build(problem, 0.03)[0], master=(0, 1), order=order, resonance=(1, 2), gauge=gauge,
                       forcing_order=forcing_order)
        s = _study()
        po03 = frc_po_from_above(s, rom03, (0.8, 1.3))
        hb1 = int(np.argmin([p.params["Omega"] for p in po03.special("HB")]))
        approach = large_period_cycles(s, rom03, "frc_po", hb=hb1, period=5000.0, ntst=80,
                                       adaptation=TINF_ADAPTATION)
        out["Omega_homo"] = approach.special_points[-1].params["Omega"]
        out["eps_crit"] = min(critical_eps(tinf_curve(s, rom03, "tinf_approach", adaptation=TINF_ADAPTATION)))
    if "mle" in rows:
        from contcore_dynamics import lyapunov_spectrum
        period = 2 * np.pi / 1.0027
        lyap = lyapunov_spectrum(rom.cartesian, np.array([0.01, 0.0, 0.0, 0.0]), [1.0027, 0.01],
                                 t_total=5000 * period, t_transient=1500 * period, dt=10 * period,
                                 rtol=1e-8, atol=1e-10)
        out["mle"] = lyap.maximum
    return out


def _mle(problem, rom):
    """Maximum Lyapunov exponents of the paper's strange attractors of the beam / shell ROM."""
    from contcore_dynamics import integrate, lyapunov_spectrum
    if problem == "beam":
        from contcore_beam.coexisting_attractors import attractor_start
        return [lyapunov_spectrum(rom.cartesian, attractor_start(w, "chaotic"), [w, 0.01], t_total=5000.0,
                                  t_transient=3000.0, dt=5.0, rtol=1e-8, atol=1e-10).maximum
                for w in (39.4745, 39.4834)]
    p = np.array([149.41, 0.03])
    x = rom.initial_fixed_point(149.41, 0.03)
    x = x + 1e-2 * np.max(np.abs(x)) * np.ones(x.size)  # off the unstable periodic orbit (fig_chaos_z1)
    x = integrate(rom.cartesian, x, p, (0.0, 300.0), t_eval=[300.0], rtol=1e-9, atol=1e-11).state[:, -1]
    return lyapunov_spectrum(rom.cartesian, x, p, t_total=1000.0, dt=1.0, rtol=1e-8, atol=1e-10).maximum


def _curve_crossings(rom, qo_runs, levels, eps_range, settings=None):
    """``({kind: [(level, crossings, of them on the level's FRC-QO, that FRC-QO's points)]}, cuts)``.

    The PD / SN curves through every such point of the eps = 0.01 FRC-QO (the paper's curves)
    cut at each level, against the one-parameter FRC-QO run at that level (``qo_runs``);
    ``cuts[(kind, level)]`` are the crossings' Omega.
    """
    from contcore_recipes.curves import bifurcation_curves, level_crossings
    study, qo, _ = qo_runs[0.01]
    out, cuts = {}, {}
    for kind in ("PD", "SN"):
        curves = [study.load(n) for n in bifurcation_curves(study, rom, qo.name, kind, eps_range=eps_range,
                                                             settings=settings)]
        rows = []
        for level in levels:
            cut = distinct(np.concatenate([level_crossings(c, level) for c in curves]), tol=1e-5)
            points = np.array([p.params["Omega"] for p in qo_runs[level][2] if p.kind == kind])
            on = int(sum(points.size and np.min(np.abs(points - w)) < 1e-4 for w in cut))
            rows.append((level, int(cut.size), on, int(points.size)))
            cuts[kind, level] = cut
        out[kind] = rows
    return out, cuts


def _unreached(rom, qo_runs, cuts, settings=None):
    """``{f"{kind} at {level}": [record]}``: the curves through the level's points that no curve from 0.01 cuts.

    Each crossing of the 0.01 curves is matched to its nearest point of the level's FRC-QO
    (so of two points closer than the matching tolerance only one counts as reached); each
    unmatched point's own curve is run over eps between the level and 0.01.  A record is
    ``(label, Omega, the level's other points on the curve, reaches 0.01, [(kind, Omega, eps)]
    of its EX / CPC points, end message)``.
    """
    from contcore_recipes.curves import bifurcation_curves, level_crossings
    out = {}
    for (kind, level), cut in cuts.items():
        study, _, first = qo_runs[level]
        points = [p for p in first if p.kind == kind]
        omegas = np.array([p.params["Omega"] for p in points])
        reached = {int(np.argmin(np.abs(omegas - w))) for w in cut if np.min(np.abs(omegas - w)) < 1e-4}
        labels = [p.label for i, p in enumerate(points) if i not in reached]
        window = (min(level, 0.01) - 5e-4, max(level, 0.01) + 5e-4)
        names = bifurcation_curves(study, rom, "frc_qo", kind, labels=labels, eps_range=window, settings=settings,
                                   prefix=f"unreached_{kind.lower()}_{level:g}_", outputs=())
        records = []
        for label, name in zip(labels, names):
            curve = study.load(name)
            mine = next(p.params["Omega"] for p in points if p.label == label)
            through = [float(w) for w in distinct(level_crossings(curve, level), tol=1e-5)
                       if abs(w - mine) > 1e-5 and np.min(np.abs(omegas - w)) < 1e-4]
            marks = [(p.kind, p.params["Omega"], p.params["eps"]) for p in curve.special_points if p.kind in ("EX", "CPC")]
            records.append((label, mine, through, bool(level_crossings(curve, 0.01).size), marks, curve.message))
        out[f"{kind} at {level:g}"] = records
    return out


def _upper_arms(rom, qo_runs, levels, eps_range, settings=None):
    """``{f"{kind} at {level}": [record]}``: where the arms above each point of a level's FRC-QO go.

    Each PD / SN point of the level's FRC-QO (``qo_runs``) is continued over eps in
    ``(level - 1e-4, eps_range[1])``: the arm below stops at once, the one above runs to the
    top or turns in eps and comes back through the level; an arm that comes back is resumed
    from its end below the level down to ``eps_range[0]`` (it may turn and cross the level
    again).  A record is ``(label, Omega, [Omega of its crossings of the level more than 1e-4
    from every point of that kind of the FRC-QO], [(kind, Omega, eps)] of its EX / CPC points,
    end messages)``.
    """
    from contcore_recipes.curves import bifurcation_curves, level_crossings
    out = {}
    for level in levels:
        study, _, first = qo_runs[level]
        for kind in ("PD", "SN"):
            points = [p for p in first if p.kind == kind]
            if not points:
                out[f"{kind} at {level:g}"] = []
                continue
            omegas = np.array([p.params["Omega"] for p in points])
            names = bifurcation_curves(study, rom, "frc_qo", kind, labels=[p.label for p in points],
                                       eps_range=(level - 1e-4, eps_range[1]), settings=settings, outputs=(),
                                       prefix=f"upper_{kind.lower()}_{level:g}_")
            records = []
            for point, name in zip(points, names):
                pieces = [study.load(name)]
                eps, direction = pieces[0].column("eps"), pieces[0].column("direction")
                for end in pieces[0].special("EP"):
                    arm = direction == direction[end.index]
                    if end.params["eps"] < level and eps[arm].max() > level + 1e-4:  # went up and came back
                        bounds = {**study.manifest(name)["settings"]["bounds"], "eps": tuple(eps_range)}
                        pieces.append(study.resume(name, end.label, new_name=f"{name}_on", bounds=bounds))
                cut = distinct(np.concatenate([level_crossings(c, level) for c in pieces]), tol=1e-5)
                off = [float(w) for w in cut if np.min(np.abs(omegas - w)) > 1e-4]
                marks = [(p.kind, p.params["Omega"], p.params["eps"]) for c in pieces for p in c.special_points
                         if p.kind in ("EX", "CPC")]
                records.append((point.label, point.params["Omega"], off, marks, "; ".join(c.message for c in pieces)))
            out[f"{kind} at {level:g}"] = records
    return out


def _isola_merges(rom):
    """``({"SBA": [(Omega, eps)], "SBB": [...]}, extrema)`` of the beam's isola fold curves.

    Each isola is continued from the stable cycle E (F) of ``rom`` at eps = 0.01, its first SN
    is continued in ``(Omega, eps)`` (:func:`contcore_recipes.isola_folds.isola_fold_study`,
    800 steps of at most 5 each way) and the curve's local minima of eps inside ``SB_RANGE``
    are the simple bifurcations where two isolas merge; ``extrema`` lists every EX point of
    the two curves.
    """
    import attrs
    from contcore_beam.coexisting_attractors import EPS, OMEGA_E, OMEGA_F, attractor_start
    from contcore_recipes.isola_folds import FOLD_CURVE_SETTINGS, eps_extrema, eps_minima, isola_fold_study
    study = _study()
    starts = [(w, attractor_start(w, "quasi-periodic"), window)
              for w, window in zip((OMEGA_E, OMEGA_F), ISOLA_CURVE_WINDOWS)]
    found = isola_fold_study(study, rom, starts, eps=EPS, isola_window=ISOLA_WINDOW, eps_range=(1e-4, 0.015),
                             curve_settings=attrs.evolve(FOLD_CURVE_SETTINGS, hmax=5.0, max_steps=800))
    curves = [study.load(item["curve"]) for item in found]
    merges = {name: [(w, e) for w, e in eps_minima(c) if SB_RANGE[0] < e < SB_RANGE[1]]
              for name, c in zip(("SBA", "SBB"), curves)}
    return merges, {name: eps_extrema(c) for name, c in zip(("SBA", "SBB"), curves)}


def _isola_counts(rom):
    """``{"E": (closed, SN, PD), "F": ...}``: the SN / PD points of the first turn of each beam isola.

    Each isola is the branch of cycles of ``rom`` continued in one direction from the stable
    cycle reached by simulation at E (F) at eps = 0.01 (:func:`contcore_recipes.isola_loops.isola_turn`,
    as ``examples/fig_isola_q2_L3.py``); ``closed`` says whether it came back to its start
    within the run (paper Sect. 4.4: 4 SN and 2 PD on each).
    """
    from contcore_beam.coexisting_attractors import EPS, OMEGA_E, OMEGA_F, attractor_start
    from contcore_recipes.isola_loops import isola_turn
    study = _study()
    counts = {}
    for point, omega in zip("EF", (OMEGA_E, OMEGA_F)):
        branch, _, _ = isola_turn(study, rom, omega, attractor_start(omega, "quasi-periodic"), eps=EPS,
                                  name=f"isola_{point}", omega_range=ISOLA_WINDOW, outputs=("q1", "q2"))
        counts[point] = ((False, 0, 0) if branch is None
                         else (True, len(branch.special("SN")), len(branch.special("PD"))))
    return counts


def full_rows(problem, rows=("hb", "sn")):
    """``{"hb": NS points, "sn": folds}`` of the full system's FRC-PO at eps = 0.01, and with
    ``"mle"`` in ``rows`` the full system's exponents on the paper's strange attractors
    (:func:`_full_mle`)."""
    system, window = _build(problem, 0.01)
    out = {}
    if {"hb", "sn"} & set(rows):
        study = _study()
        runs = [study.load(r) for r in frc_po_full(study, system, window)]
        out["hb"] = sorted({round(w, 6) for b in runs for w in _omegas(b, ("NS",))})
        out["sn"] = sorted({round(w, 5) for b in runs for w in _omegas(b, ("SN", "BP"))})
    if "mle" in rows and problem != "shell":
        out["mle"] = _full_mle(problem, system)
    return out


def _full_mle(problem, system):
    """Maximum Lyapunov exponent(s) of the full system on the attractors of the ``mle`` row.

    The full model starts from the full state of the O(3) reduced model's attractor (paper's
    gauge; ``rom.poincare_points`` of its state after a whole number of forcing periods, the
    ``mle`` row's transient), settles for a transient of its own (two-dof: 500 forcing
    periods; beam: 1000 time units) and is averaged over the ``mle`` row's time (two-dof 5000
    forcing periods, QR every 10; beam 5000 time units, QR every 5): an independent check of
    the reduced model's exponents (the paper gives the beam's for both models).
    """
    from contcore_dynamics import integrate, lyapunov_spectrum
    rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    field = system.first_order_field()
    if problem == "two-dof":
        period = 2 * np.pi / 1.0027
        cases = [(1.0027, np.array([0.01, 0.0, 0.0, 0.0]), 1500, 500 * period, 5000 * period, 10 * period)]
    else:
        from contcore_beam.coexisting_attractors import attractor_start
        cases = [(w, attractor_start(w, "chaotic"), int(round(3000.0 * w / (2 * np.pi))), 1000.0, 5000.0, 5.0)
                 for w in (39.4745, 39.4834)]
    values = []
    for omega, start, n_transient, t_transient, t_total, dt in cases:
        t_end = n_transient * 2 * np.pi / omega
        z = integrate(rom.cartesian, start, [omega, 0.01], (0.0, t_end), t_eval=[t_end], rtol=1e-9, atol=1e-11).state
        x0 = rom.poincare_points(z, omega, 0.01)[:, -1]
        values.append(lyapunov_spectrum(field, x0, [omega, 0.01], t_total=t_total, t_transient=t_transient, dt=dt,
                                        rtol=1e-8, atol=1e-10).maximum)
    return values[0] if problem == "two-dof" else values


def _fmt(value):
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list) and value and isinstance(value[0], tuple) and len(value[0]) == 2:
        return " / ".join(f"{n}" for _, n in value)
    if isinstance(value, list) and value and isinstance(value[0], tuple):
        return " / ".join(f"{pd} PD, {sn} SN" for _, pd, sn in value)
    if isinstance(value, dict) and all(isinstance(v, list) and v and len(v[0]) == 4 for v in value.values()):
        return "; ".join(f"{kind} at {lev:g}: {n} crossings, {on} on the FRC-QO (of its {m})"
                         for kind, found in value.items() for lev, n, on, m in found)
    if (isinstance(value, dict) and any(value.values())
            and all(isinstance(v, list) and (not v or len(v[0]) == 5) for v in value.values())):
        return "; ".join(
            f"{where}: " + str(sum(len(off) for _, _, off, _, _ in found)) + " off-branch crossings ("
            + (", ".join(f"{label} ({w:.6f}) -> " + ", ".join(f"{x:.6f}" for x in off)
                         for label, w, off, _, _ in found if off) or "none") + ")"
            for where, found in value.items())
    if isinstance(value, dict) and all(isinstance(v, list) and (not v or len(v[0]) == 6) for v in value.values()):
        return "; ".join(
            f"{where}: " + (", ".join(
                f"{label} ({w:.6f}: with " + (", ".join(f"{x:.6f}" for x in through) or "no other point")
                + (", reaches 0.01" if reaches else "") + "; " + (", ".join(f"{k} {e:.6f}" for k, _, e in marks) or "no EX")
                + ")" for label, w, through, reaches, marks, _ in found) or "none")
            for where, found in value.items())
    if isinstance(value, dict) and value and all(isinstance(v, tuple) and len(v) == 3 for v in value.values()):
        return ", ".join(f"{name}: {sn} SN / {pd} PD" + ("" if closed else " (not closed)")
                         for name, (closed, sn, pd) in value.items())
    if isinstance(value, dict):
        return "; ".join(f"{name} " + (", ".join(f"{e:.7f} (Omega {w:.6f})" for w, e in found) or "none")
                         for name, found in value.items())
    if isinstance(value, tuple):
        return f"from {value[0]:.6f}: " + ", ".join(f"{w:.6f}" for w in value[1])
    if isinstance(value, list):
        return ", ".join(f"{w:.5f}" for w in value)
    return str(value)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problem", default="two-dof", choices=("two-dof", "beam", "shell"))
    parser.add_argument("--orders", type=int, nargs="+", default=[3, 5, 7])
    parser.add_argument("--gauges", nargs="+", default=["ssmtool", "normal-form"])
    parser.add_argument("--rows", nargs="+", default=["hb", "sn", "qo", "curves", "tinf", "cascade", "mle", "sb", "isola"])
    parser.add_argument("--forcing", type=int, nargs="+", default=[0],
                        help="non-autonomous orders k (eps q^k terms; k <= order - 1 is run)")
    parser.add_argument("--qo-eps", type=float, nargs="+", default=None,
                        help="eps levels of the qo row (two-dof default 0.005 0.01 0.0135, beam 0.01)")
    parser.add_argument("--curve-eps", type=float, nargs=2, default=(1e-4, 0.03),
                        help="eps window of the curves row's PD / SN curves (default the paper's)")
    parser.add_argument("--curve-steps", type=int, default=None,
                        help="step limit of each PD / SN curve, each direction (default 400)")
    parser.add_argument("--curve-hmax", type=float, default=None, help="largest step of the curves (default 0.5)")
    parser.add_argument("--full", action="store_true",
                        help="also the full system: its FRC-PO (forced collocation) and, with the mle row, its exponents")
    parser.add_argument("--json", default=None, help="write the values here as well")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.ERROR)
    results, timing = {}, {}
    curve_settings = None
    if args.curve_steps or args.curve_hmax:
        import attrs
        from contcore_recipes.curves import CURVE_SETTINGS
        curve_settings = attrs.evolve(CURVE_SETTINGS, max_steps=args.curve_steps or CURVE_SETTINGS.max_steps,
                                      hmax=args.curve_hmax or CURVE_SETTINGS.hmax)
    qo_eps = tuple(args.qo_eps) if args.qo_eps else (QO_EPS if args.problem == "two-dof" else (0.01,))
    for gauge in args.gauges:
        for order in args.orders:
            for k in (k for k in args.forcing if k <= order - 1):
                column = f"{gauge} O({order}) k={k}"
                t0 = time.perf_counter()
                results[column] = rom_rows(args.problem, order, gauge, set(args.rows), qo_eps, k, tuple(args.curve_eps),
                                           curve_settings)
                timing[column] = time.perf_counter() - t0
                print(f"# {column} done in {timing[column]:.0f} s: {results[column]}", file=sys.stderr, flush=True)
                if args.json:  # after every column, so an interrupted run keeps what it has
                    _dump(args.json, results, {}, timing)
    full = full_rows(args.problem, args.rows) if args.full else {}
    columns = list(results)
    quantities = [q for q in ("hb", "sn", "qo", "turning_points", "curves", "unreached", "upper", "Omega_homo", "eps_crit", "cascade", "mle", "sb", "isola")
                  if any(q in r for r in results.values())]
    print("| quantity | paper | full system | " + " | ".join(columns) + " |")
    print("|---" * (len(columns) + 3) + "|")
    for q in quantities:
        cells = [_fmt(results[c].get(q)) for c in columns]
        print(f"| {q} | {PAPER[args.problem].get(q, '-')} | {_fmt(full.get(q))} | " + " | ".join(cells) + " |")
    if args.json:
        _dump(args.json, results, full, timing)


def _dump(path, results, full, timing):
    Path(path).write_text(json.dumps({"rom": results, "full": full, "seconds": timing}, indent=1,
                                     default=lambda o: o.tolist() if hasattr(o, "tolist") else str(o)))


if __name__ == "__main__":
    main()
