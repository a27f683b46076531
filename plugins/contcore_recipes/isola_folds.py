r"""Fold curves of tori through an isola and the one-parameter branches they predict (paper Sect. 4.4).

A fold (SN) point of a branch of ROM cycles (e.g. an isola from :mod:`contcore_recipes.isola_loops`)
is continued in ``(Omega, eps)`` with :func:`contcore_po.cycle_fold_curve` (multiplier +1
double).  Every run starts at a labelled point through the one restart idiom,
:meth:`contcore.study.Study.continue_from` (the fold curve and the family through a point of it
are ``contcore_po``'s branch switches).  Along the curve

* ``EX`` events mark the extrema of ``eps`` (``d eps / d s = 0``, kernel option
  ``extrema=("eps",)``): the isola births (IB) and the simple bifurcations (SB) where two
  isolas, or an isola and the main FRC-QO, merge (paper Figs. isolapo2SN, isolapo2SN_3D);
* ``UZ`` events at given levels ``eps = eps_j`` locate the curve's crossings exactly: each
  crossing is a fold cycle of the one-parameter family at ``eps_j``.

:func:`level_branches` continues that family: from each crossing not yet on a computed
branch, the fold cycle (the cycles through a point of the curve) is continued in
``Omega`` at fixed ``eps_j`` both ways.  Its own SN points are located by the one-parameter
run's test function, independently of the curve: at every crossing of the level by the curve
the family has a fold at the same ``Omega`` (and no other fold).
"""

from __future__ import annotations

import logging

import attrs
import numpy as np

from contcore.errors import ProblemSpecError
from contcore.settings import Settings
from contcore_po import periodic_orbit_at
from contcore_recipes.amplitudes import add_torus_amplitudes
from contcore_recipes.rebuilders import resumable

log = logging.getLogger(__name__)

FOLD_CURVE_SETTINGS = Settings(h0=1e-2, hmin=1e-9, hmax=0.5, max_steps=400, directions=(1, -1))
LEVEL_SETTINGS = Settings(h0=1e-2, hmin=1e-9, hmax=5.0, max_steps=150, directions=(1, -1), event_tol=1e-7)


def fold_curve(study, rom, run: str, label: int, *, name: str, omega_range, eps_range=(1e-4, 0.015),
               levels=(), settings: Settings | None = None, outputs=None, n_cycle: int = 256):
    """Continue the fold of cycles at SN ``label`` of ``run`` in ``(Omega, eps)``; EX at extrema of ``eps``.

    ``levels`` are ``eps`` values where UZ points are placed.  Returns the branch, with
    ``amp.<output>`` columns (``n_cycle`` samples per cycle).
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    point = study.load(run).point(int(label))
    if point.kind != "SN":
        raise ProblemSpecError(f"label {label} of run {run!r} is a {point.kind} point, not SN")
    branch = study.continue_from(run, point.label, name=name, active=("Omega", "eps"), extrema=("eps",),
                                 options={"field": rom.cartesian},
                                 bounds={"Omega": tuple(omega_range), "eps": tuple(eps_range)},
                                 uz={"eps": tuple(float(v) for v in levels)} if len(levels) else {}, stop={},
                                 settings=settings or FOLD_CURVE_SETTINGS)
    log.info("%s: %d points, %s", name, branch.n_points, branch.message)
    return add_torus_amplitudes(study, name, rom, outputs, n_cycle=int(n_cycle))


def eps_extrema(branch) -> list:
    """``(Omega, eps)`` of the ``EX`` points (extrema of ``eps``) of a fold-curve run, by ``eps``."""
    return sorted(((p.params["Omega"], p.params["eps"]) for p in branch.special("EX")), key=lambda w: w[1])


def eps_minima(branch) -> list:
    """``(Omega, eps)`` of the ``EX`` points where ``eps`` has a local minimum along the curve, by ``eps``.

    The side is read from the neighbouring points of the run (``eps`` larger on both sides).
    On the curved beam's fold curves the simple bifurcations SBA / SBB (two isolas merge as
    ``eps`` grows through them) are such minima; maxima are cusps and isola deaths.
    """
    e = branch.column("eps")
    found = []
    for p in branch.special("EX"):
        before, after = e[max(p.index - 2, 0)], e[min(p.index + 2, e.size - 1)]
        if before > p.params["eps"] and after > p.params["eps"]:
            found.append((p.params["Omega"], p.params["eps"]))
    return sorted(found, key=lambda w: w[1])


def level_points(branch, level: float, tol: float = 1e-9) -> list:
    """The UZ points of ``branch`` at ``eps = level``, sorted by ``Omega``."""
    found = [p for p in branch.special("UZ") if abs(p.params["eps"] - float(level)) < tol]
    return sorted(found, key=lambda p: p.params["Omega"])


def level_branches(study, rom, curve_run: str, level: float, *, prefix: str, omega_range,
                   settings: Settings | None = None, outputs=None, n_cycle: int = 256,
                   same_tol: float = 1e-6) -> list:
    """One-parameter runs at ``eps = level`` through the fold cycles where ``curve_run`` crosses it.

    A crossing whose ``Omega`` is within ``same_tol`` of an SN of an earlier run of this
    level is on that run already and starts nothing.  Returns the branches (with
    ``amp.<output>`` columns).
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    curve = study.load(curve_run)
    points = level_points(curve, level)
    if not points:
        raise ProblemSpecError(f"run {curve_run!r} has no UZ point at eps = {level}; pass it in `levels`")
    branches = []
    for point in points:
        omega = point.params["Omega"]
        if any(abs(p.params["Omega"] - omega) < same_tol for b in branches for p in b.special("SN")):
            continue
        name = f"{prefix}_{len(branches)}"
        # the cycles through the curve's fold cycle (po's switch from a point of a curve of
        # cycles: its orbit unknowns, and the start hyperplane T = T_0 across the fold in Omega)
        study.continue_from(curve_run, point.label, name=name, active=("Omega", "T"),
                            options={"field": rom.cartesian}, bounds={"Omega": tuple(omega_range)}, uz={},
                            stop={}, settings=settings or LEVEL_SETTINGS)
        branches.append(add_torus_amplitudes(study, name, rom, outputs, n_cycle=int(n_cycle)))
        log.info("%s: from the fold at Omega = %.7f: %s", name, omega, branches[-1].message)
    return branches


def distinct(values, tol: float = 1e-6) -> np.ndarray:
    """Sorted ``values`` with repeats closer than ``tol`` merged (a loop run both ways finds each point twice)."""
    values = np.sort(np.asarray(values, float))
    if values.size == 0:
        return values
    keep = np.concatenate([[True], np.diff(values) > tol])
    return values[keep]


def isola_fold_study(study, rom, starts, *, eps: float, isola_window, levels=(), eps_range=(1e-4, 0.015),
                     curve_settings: Settings | None = None, level_settings: Settings | None = None,
                     level_runs=(), outputs=("q2",)) -> list:
    """Isolas from simulated cycles, the fold curve through the first SN of each, branches at levels.

    Parameters
    ----------
    starts : sequence of (omega, x0, omega_window)
        Simulation frequency, ROM initial state in the stable cycle's basin, ``Omega`` window
        of that isola's fold curve and level runs.
    eps : float
        Forcing amplitude of the isolas.
    isola_window : (float, float)
        ``Omega`` bounds of the isola runs.
    levels : sequence of float
        UZ levels of ``eps`` on the fold curves.
    level_runs : sequence of float
        Levels (among ``levels``) at which :func:`level_branches` runs are started.

    Returns
    -------
    list of dict
        Per start: ``isola`` (first turn, :func:`contcore_recipes.isola_loops.isola_turn`),
        ``gap``, ``sn_label`` (the isola's first SN along the run), ``curve`` (run name),
        ``levels`` (``{level: [run names]}``).
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    from contcore_recipes.isola_loops import isola_turn

    found = []
    for k, (omega, x0, window) in enumerate(starts):
        isola, gap, report = isola_turn(study, rom, omega, x0, eps=eps, name=f"isola{k + 1}",
                                        omega_range=isola_window, outputs=outputs)
        if isola is None:
            raise ProblemSpecError(f"the branch from the cycle at Omega = {omega} did not close (gap {gap:.3g})")
        first_sn = min(isola.special("SN"), key=lambda p: p.index)
        curve = f"fold_curve{k + 1}"
        fold_curve(study, rom, report.run, first_sn.label, name=curve, omega_range=window, eps_range=eps_range,
                   levels=levels, settings=curve_settings, outputs=outputs)
        runs = {}
        for level in level_runs:
            branches = level_branches(study, rom, curve, level, prefix=f"level{k + 1}_{_tag(level)}",
                                      omega_range=window, settings=level_settings, outputs=outputs)
            runs[level] = [b.name for b in branches]
        found.append({"isola": isola, "gap": gap, "run": report.run, "sn_label": first_sn.label,
                      "curve": curve, "levels": runs})
    return found


def _tag(level: float) -> str:
    return f"{level:.6g}".replace(".", "p")


def level_branch_through(study, rom, run: str, label: int, level: float, *, name: str, omega_range,
                         eps_step_settings: Settings | None = None, settings: Settings | None = None,
                         outputs=None, n_cycle: int = 256):
    """The one-parameter family at ``eps = level`` through the cycle continued from ``label`` of ``run``.

    The labelled cycle is first continued in ``eps`` at its own ``Omega`` (``T`` free) to a UZ
    point at ``level`` (run ``f"{name}_eps"``), then in ``Omega`` at that level (run ``name``).
    Used where the level is not crossed by a fold curve with a UZ there, e.g. at an ``EX``
    value of ``eps`` (a simple bifurcation) found after the curve was run.
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    point = study.load(run).point(int(label))
    e0 = float(point.params["eps"])
    lo, hi = sorted((e0, float(level)))
    span = hi - lo
    probe = study.continue_from(run, point.label, name=f"{name}_eps", switch=False, active=("eps", "T"),
                                problem=lambda at: periodic_orbit_at(rom.cartesian, at),
                                bounds={"eps": (lo - span, hi + span)}, uz={"eps": (float(level),)}, stop={},
                                settings=eps_step_settings or attrs.evolve(LEVEL_SETTINGS, max_steps=100))
    hits = [p for p in probe.special("UZ") if abs(p.params["eps"] - float(level)) < 1e-9]
    if not hits:
        raise ProblemSpecError(f"the cycle at label {label} of {run!r} did not reach eps = {level} in eps ({probe.message})")
    start = min(hits, key=lambda p: p.index)
    study.continue_from(probe.name, start.label, name=name, switch=False, active=("Omega", "T"),
                        problem=lambda at: periodic_orbit_at(rom.cartesian, at), bounds={"Omega": tuple(omega_range)},
                        uz={}, stop={}, settings=settings or LEVEL_SETTINGS)
    return add_torus_amplitudes(study, name, rom, outputs, n_cycle=int(n_cycle))
