"""Independent runs of a recipe through an executor, stored as the serial order stores them.

A recipe that starts several runs which do not read each other (the PD or SN curve from each
label, the branches of a cascade level, the isola runs) describes each by a :class:`RunJob`:
its run name and a module-level ``build(*args)`` returning ``(problem, study_run_kwargs)``.
:func:`run_jobs` then either runs them one after the other into the study (no executor) or
sends them to an executor (``concurrent.futures``: the local process pool, dask, ...): each
worker builds its problem and writes its run into a scratch study of its own (a hidden folder
inside the study, so that the move into place is a rename), and the parent adopts the finished
runs (:meth:`contcore.study.Study.adopt`) in job order.  The points of a run do not depend on
the process that computes it, and the runs and the edges of the branch graph are added in the
same order as the serial path adds them, so both give the same study.  A job that raises
stops the batch as it stops the serial loop: the runs before it are adopted, its own (saved
as ``failed`` by its worker) too, later ones are discarded, and the error is raised.  A
Ctrl-C of the parent keeps the runs adopted so far; the runs still in the workers' scratch
studies are removed with them (the parent never moves a run its worker may still write).

The executor comes from the ``workers`` / ``executor`` recipe options (:func:`executor_for`):
``workers = 1`` runs serially in this process, otherwise the registered executor ``executor``
(``process`` by default, ``dask`` for a ``dask.distributed`` cluster) with ``workers``
processes.
"""

from __future__ import annotations

import logging
import shutil
import tempfile
from concurrent.futures import Executor
from pathlib import Path
from typing import Callable

from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore.executor import make_executor
from contcore.plugin_manager import executors, get_plugin_manager
from contcore.study import Study

log = logging.getLogger(__name__)


@frozen(kw_only=True)
class RunJob:
    """One independent run: ``study.run(name, problem, **kwargs)`` with
    ``(problem, kwargs) = build(*args)``.

    ``build`` must be a module-level function and ``args`` must pickle (they travel to worker
    processes); the problem, whose test functions are closures, is built where it runs.
    """

    name: str
    build: Callable
    args: tuple = field(converter=tuple)


def executor_for(workers: int = 1, name: str = "process") -> Executor | None:
    """The executor of the recipe options ``workers`` and ``executor`` (``None``: serial here).

    Raises :class:`ProblemSpecError` for ``workers < 1`` or an executor name no plugin
    registers (also with one worker: a misspelt name is never ignored).
    """
    workers = int(workers)
    if workers < 1:
        raise ProblemSpecError(f"`workers` = {workers} must be >= 1")
    known = executors(get_plugin_manager())
    if name not in known:
        raise ProblemSpecError(f"`executor` = {name!r} is not a registered executor; known: {sorted(known)}")
    # the kernel's seam checks what the plugin made against the Executor protocol
    return None if workers == 1 else make_executor(get_plugin_manager(), name, workers)


def run_jobs(study: Study, jobs, executor: Executor | None = None) -> list:
    """Run ``jobs`` (:class:`RunJob`) into ``study``; the names of the runs, in job order.

    Parameters
    ----------
    study : Study
        Where the runs are stored.
    jobs : sequence of RunJob
        Independent runs (no job reads another's run).
    executor : concurrent.futures.Executor or None
        Where to compute them; ``None`` runs them here one after the other.  The caller owns
        (and shuts down) the executor.
    """
    jobs = list(jobs)
    if executor is None:
        for job in jobs:
            problem, kwargs = job.build(*job.args)
            _report(study.run(job.name, problem, **kwargs))
        return [job.name for job in jobs]
    from contcore_dynamics.executors import check_picklable

    check_picklable(_run_in_scratch, [(None, job, 1) for job in jobs])
    scratch = Path(tempfile.mkdtemp(prefix=".jobs-", dir=study.folder))
    try:
        futures = [executor.submit(_run_in_scratch, str(scratch), job, study.save_every) for job in jobs]
        for job, future in zip(jobs, futures):
            try:
                future.result()
            except Exception:
                for later in futures:
                    later.cancel()
                if (scratch / job.name / job.name / "run.json").exists():
                    study.adopt(scratch / job.name, job.name)  # the failed run, saved by its worker
                raise
            _report(study.adopt(scratch / job.name, job.name))
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return [job.name for job in jobs]


def _run_in_scratch(scratch: str, job: RunJob, save_every: int) -> str:
    """Worker side: build the job's problem and run it into a scratch study of its own,
    ``scratch/<name>`` (one writer per study: workers never wait for each other's lock)."""
    problem, kwargs = job.build(*job.args)
    Study(Path(scratch) / job.name, save_every=save_every).run(job.name, problem, **kwargs)
    return job.name


def _report(branch) -> None:
    log.info("%s: %d points, %s", branch.name, branch.n_points, branch.message)
