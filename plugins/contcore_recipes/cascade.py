r"""Cascades of period doublings of quasi-periodic orbits.

At a ``PD`` label of a run of ROM limit cycles (a torus of the full system losing
stability to a torus of doubled slow period) the doubled cycles are started with
:func:`contcore_po.doubled_cycles` and continued in ``Omega`` (period ``T`` free); at the
``PD`` labels of that branch the next doubling starts, down to ``depth`` doublings (paper
Fig. L3_x2: PD9 -> period-2 -> period-4).  Every run has ``parent = (run, label)``, so the
cascade is a path in the study's branch graph.
"""

from __future__ import annotations

import logging
from functools import partial

from contcore.errors import ProblemSpecError
from contcore.restart import planned_job
from contcore.settings import Settings
from contcore.study import Study
from contcore_recipes.concurrent_runs import RunJob, run_jobs
from contcore_recipes.outputs import add_torus_outputs
from contcore_recipes.rebuilders import resumable

log = logging.getLogger(__name__)

CASCADE_SETTINGS = Settings(h0=1e-2, hmin=1e-9, hmax=2.0, max_steps=400, directions=(1,),
                            event_tol=1e-7)
ACTIVE = ("Omega", "T")


def _pd_point(branch, label: int, run: str):
    for point in branch.special("PD"):
        if point.label == label:
            return point
    raise ProblemSpecError(
        f"run {run!r} has no PD point with label {label}; its PD labels are "
        f"{[p.label for p in branch.special('PD')]}"
    )


def period_doubling_cascade(study: Study, rom, run: str, label: int, *, depth: int = 2,
                            omega_range=None, amplitude: float = 1e-3,
                            settings: Settings | None = None, max_branches: int = 2,
                            prefix: str = "cascade", outputs=None, executor=None) -> list:
    """Follow period doublings from ``PD`` point ``label`` of ``run`` for ``depth`` levels.

    Parameters
    ----------
    study : Study
        Holds ``run`` (a ``contcore_po`` run of ``rom.cartesian`` cycles, e.g. FRC-QO).
    rom : ReducedModel
        The reduced model.
    run : str
        The run with the first PD point.
    label : int
        The PD label to switch at (paper: PD9).
    depth : int
        Number of doublings: 1 gives the period-2 branch, 2 also the period-4 branches.
    omega_range : (float, float) or None
        ``Omega`` bounds (default: those of ``run``).
    amplitude : float
        Size of the perturbation along the Floquet eigenfunction at each switch.
    settings : Settings or None
        Continuation settings (default :data:`CASCADE_SETTINGS`: away from the PD point
        along growing doubling amplitude; the opposite direction is the same family shifted
        by half its period).
    max_branches : int
        At most this many PD labels of each doubled branch start the next level.
    prefix : str
        Runs are named ``f"{prefix}_p{2**level}_{parent label}"``.
    outputs : sequence of str or None
        Outputs of the ``amp.<output>`` torus columns.
    executor : concurrent.futures.Executor or None
        Where the branches of each level are computed, concurrently (the same study as the
        serial order, :mod:`contcore_recipes.concurrent_runs`); ``None``: one after the other here.

    Returns
    -------
    list of str
        New run names, level by level.
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    if depth < 1:
        raise ProblemSpecError(f"`depth` = {depth} must be >= 1")
    parents = [(run, _pd_point(study.load(run), int(label), run))]
    omega = tuple(omega_range or study.load(run).settings["bounds"]["Omega"])
    names = []
    for level in range(1, depth + 1):
        # the branches of one level are independent: concurrent through the executor
        jobs = [RunJob(name=f"{prefix}_p{2 ** level}_{point.label}", build=planned_job,
                       args=(str(study.folder), parent_run, point.label,
                             _doubled_run(rom, amplitude, omega, settings or CASCADE_SETTINGS, outputs)))
                for parent_run, point in parents]
        children = []
        for name in run_jobs(study, jobs, executor):
            branch = study.load(name)
            log.info("%s: %d PD", name, len(branch.special("PD")))
            names.append(name)
            children += [(name, p) for p in branch.special("PD")[:max_branches]]
        parents = children
        if not parents:
            break
    return names


def _doubled_run(rom, amplitude, omega, settings, outputs) -> dict:
    """The :func:`contcore.restart.plan_from` arguments of the doubled branch from a PD label
    (``contcore_po``'s PD switch, the torus outputs added; picklable for a worker process)."""
    return {"active": ACTIVE, "options": {"field": rom.cartesian, "amplitude": amplitude},
            "extend": partial(add_torus_outputs, rom=rom, outputs=outputs, omega_range=omega),
            "bounds": {"Omega": omega}, "uz": {}, "stop": {}, "settings": settings}
