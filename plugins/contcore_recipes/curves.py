r"""Curves of period doublings and folds of quasi-periodic orbits in ``(Omega, eps)``.

Every ``PD`` (or ``SN``) label of an FRC-QO run is a limit cycle of the reduced model whose
Floquet multiplier is ``-1`` (``+1``); the curve through it in the ``(Omega, eps)`` plane is
continued with :func:`contcore_po.pd_curve` (:func:`contcore_po.cycle_fold_curve`) on
``rom.cartesian``, started through the one restart idiom (:func:`contcore.restart.plan_from`:
``contcore_po``'s switch at a PD / SN label with two parameters) (paper Fig. po2PD_x1; spec ssm.md §7.3).  ``EX`` events mark extrema of
``eps`` along the curve: isola births and simple bifurcations of the FRC-QO (paper Sect. 4).
Each curve is a run of its own, with ``parent = (qo_run, label)`` in the branch graph, and
``amp.<output>`` columns of the full system's tori along it; the curves are independent and
run concurrently through an executor (:mod:`contcore_recipes.concurrent_runs`).
"""

from __future__ import annotations

from functools import partial

import numpy as np

from contcore.errors import ProblemSpecError
from contcore.restart import planned_job
from contcore.settings import Settings
from contcore.study import Study
from contcore_recipes.concurrent_runs import RunJob, run_jobs
from contcore_recipes.outputs import add_torus_outputs
from contcore_recipes.rebuilders import resumable

CURVE_SETTINGS = Settings(h0=1e-2, hmin=1e-9, hmax=0.5, max_steps=400, directions=(1, -1))
CURVE_PARAMETERS = ("Omega", "eps")
KINDS = ("PD", "SN")


def _labelled(branch, kind: str, labels, run: str) -> list:
    points = branch.special(kind)
    if labels is None:
        return points
    by_label = {p.label: p for p in points}
    missing = sorted(set(labels) - set(by_label))
    if missing:
        raise ProblemSpecError(
            f"run {run!r} has no {kind} point(s) with label(s) {missing}; its {kind} labels are "
            f"{sorted(by_label)}"
        )
    return [by_label[label] for label in labels]


def bifurcation_curves(study: Study, rom, qo_run: str, kind: str, *, labels=None, omega_range=None,
                       eps_range=(1e-4, 0.03), settings: Settings | None = None, prefix=None,
                       outputs=None, executor=None) -> list:
    """Continue the ``kind`` (``"PD"`` or ``"SN"``) curve through labels of ``qo_run``.

    Parameters
    ----------
    study : Study
        Holds ``qo_run``; the curves are written next to it.
    rom : ReducedModel
        The reduced model whose ``cartesian`` field the run continued.
    qo_run : str
        A run of ROM limit cycles (e.g. from :func:`contcore_recipes.frc_qo`).
    kind : {"PD", "SN"}
        Period doublings (multiplier ``-1``) or folds of cycles (multiplier ``+1``).
    labels : sequence of int or None
        Which labels of that kind (default: all).
    omega_range : (float, float) or None
        ``Omega`` window (default: the bounds of ``qo_run``).
    eps_range : (float, float)
        ``eps`` window, ``[1e-4, eps_max]`` in the paper.
    settings : Settings or None
        Continuation settings (default :data:`CURVE_SETTINGS`, both directions).
    prefix : str or None
        Run names are ``f"{prefix}{label}"`` (default ``"pd_curve_"`` / ``"sn_curve_"``).
    outputs : sequence of str or None
        Outputs of the ``amp.<output>`` columns (default: all the system's outputs).
    executor : concurrent.futures.Executor or None
        Where the curves are computed, concurrently (:func:`contcore_recipes.concurrent_runs.run_jobs`:
        the same study as the serial order); ``None`` runs them here one after the other.

    Returns
    -------
    list of str
        The names of the new runs, in label order.
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    if kind not in KINDS:
        raise ProblemSpecError(f"`kind` = {kind!r} must be one of {sorted(KINDS)}")
    lo, hi = map(float, eps_range)
    if not 0 < lo < hi:
        raise ProblemSpecError(f"`eps_range` = {eps_range} must satisfy 0 < lo < hi")
    qo = study.load(qo_run)
    omega = tuple(omega_range or qo.settings["bounds"]["Omega"])
    prefix = prefix or f"{kind.lower()}_curve_"
    arguments = {"active": CURVE_PARAMETERS, "options": {"field": rom.cartesian},
                 "extend": partial(add_torus_outputs, rom=rom, outputs=outputs, omega_range=omega),
                 "bounds": {"Omega": omega, "eps": (lo, hi)}, "uz": {}, "stop": {},
                 "settings": settings or CURVE_SETTINGS}
    # contcore_po's switch at a PD / SN label with two parameters: the curve through it
    jobs = [RunJob(name=f"{prefix}{point.label}", build=planned_job,
                   args=(str(study.folder), qo_run, point.label, arguments))
            for point in _labelled(qo, kind, labels, qo_run)]
    return run_jobs(study, jobs, executor)


def level_crossings(branch, eps: float) -> np.ndarray:
    """``Omega`` where a curve run crosses the level ``eps`` (linear interpolation between points).

    Intersecting the PD / SN curves with an ``eps`` level counts and places the PD / SN points
    of the FRC-QO at that forcing amplitude (paper Fig. po2PD_x1).
    """
    e, w = branch.column("eps") - float(eps), branch.column("Omega")
    k = np.flatnonzero(np.sign(e[:-1]) * np.sign(e[1:]) < 0)
    return w[k] + (w[k + 1] - w[k]) * e[k] / (e[k] - e[k + 1])


def pd_curves(study: Study, rom, qo_run: str, **options) -> list:
    """PD curves of tori from the PD labels of ``qo_run`` (see :func:`bifurcation_curves`)."""
    return bifurcation_curves(study, rom, qo_run, "PD", **options)


def sn_curves(study: Study, rom, qo_run: str, **options) -> list:
    """Fold curves of tori from the SN labels of ``qo_run`` (see :func:`bifurcation_curves`)."""
    return bifurcation_curves(study, rom, qo_run, "SN", **options)
