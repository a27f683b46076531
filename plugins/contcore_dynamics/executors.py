"""Executors for batches of independent jobs, all behind ``concurrent.futures.Executor``.

* ``serial``: runs each job at submission, in this process (debugging, tiny batches);
* ``process``: a local :class:`concurrent.futures.ProcessPoolExecutor` (the default);
* ``dask``: a ``dask.distributed`` client -- a :class:`LocalCluster` of worker processes
  started here, or an existing scheduler given by its address (install ``contcore[dask]``).

Jobs cross process boundaries by pickling, so a job's function must be defined at module
level and its data must pickle: a :class:`VectorField` built from lambdas or closures does
not. Build fields from module-level functions or from methods of (frozen attrs) objects, as
:mod:`contcore_dynamics.reference_systems` and :mod:`contcore_dynamics.first_order` do.
:func:`run_batch` checks this up front and names the offending job.
"""

from __future__ import annotations

import logging
import pickle
from concurrent.futures import Executor, Future, ProcessPoolExecutor

from contcore.errors import PluginError, ProblemSpecError

logger = logging.getLogger(__name__)


class SerialExecutor(Executor):
    """Runs every submitted call immediately in the calling process."""

    def submit(self, fn, /, *args, **kwargs) -> Future:
        """Call ``fn(*args, **kwargs)`` now; its result or exception is in the returned future."""
        future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as exc:  # the future carries the failure to the caller
            future.set_exception(exc)
        return future


def serial_executor(workers: int = 1) -> SerialExecutor:
    """A :class:`SerialExecutor` (``workers`` is ignored: there is one)."""
    return SerialExecutor()


def process_pool(workers: int = 2) -> ProcessPoolExecutor:
    """A local process pool of ``workers`` processes."""
    if int(workers) < 1:
        raise ProblemSpecError(f"`workers` = {workers} must be >= 1")
    return ProcessPoolExecutor(max_workers=int(workers))


class DaskExecutor(Executor):
    """A ``dask.distributed`` client seen as a ``concurrent.futures.Executor``.

    Parameters
    ----------
    workers : int
        Worker processes of the :class:`distributed.LocalCluster` started when no
        ``address`` is given (one thread each).
    address : str or None
        Address of a running scheduler (``tcp://host:8786``) to use instead.

    Shutting the executor down closes the client and the cluster it started.
    """

    def __init__(self, workers: int = 2, address: str | None = None):
        try:
            import distributed
        except ImportError as exc:
            raise PluginError(
                "the 'dask' executor needs dask.distributed; install it with "
                "`pip install contcore[dask]`"
            ) from exc
        if address is None and int(workers) < 1:
            raise ProblemSpecError(f"`workers` = {workers} must be >= 1")
        self._cluster = None
        if address is None:
            self._cluster = distributed.LocalCluster(
                n_workers=int(workers), threads_per_worker=1, processes=True,
                dashboard_address=":0",  # any free port: never clash with another cluster
            )
            address = self._cluster
        self._client = distributed.Client(address)
        self._executor = self._client.get_executor(pure=False)
        logger.info("dask executor on %s", self._client.scheduler.address)

    def submit(self, fn, /, *args, **kwargs) -> Future:
        """Schedule ``fn(*args, **kwargs)`` on the cluster."""
        return self._executor.submit(fn, *args, **kwargs)

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        """Wait for (or cancel) running jobs, then close the client and own cluster."""
        self._executor.shutdown(wait=wait and not cancel_futures)
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


def dask_executor(workers: int = 2) -> DaskExecutor:
    """A :class:`DaskExecutor` on a new local cluster of ``workers`` processes."""
    return DaskExecutor(workers=workers)


def check_picklable(function, jobs) -> None:
    """Raise :class:`ProblemSpecError` naming the first of ``function``/``jobs`` that cannot pickle."""
    for label, obj in [("the job function", function)] + [(f"job {k}", j) for k, j in enumerate(jobs)]:
        try:
            pickle.dumps(obj)
        except (pickle.PicklingError, AttributeError, TypeError) as exc:
            raise ProblemSpecError(
                f"{label} cannot be sent to worker processes ({exc}); define functions at module "
                "level and build VectorFields from module-level functions or methods of attrs "
                "objects instead of lambdas or closures, or use the 'serial' executor"
            ) from exc


def run_batch(function, jobs, executor: Executor | None = None) -> list:
    """``[function(job) for job in jobs]`` through ``executor``, results in job order.

    Parameters
    ----------
    function : callable
        A module-level function of one argument.
    jobs : sequence
        Its arguments (picklable unless ``executor`` is a :class:`SerialExecutor`).
    executor : concurrent.futures.Executor or None
        Where to run; ``None`` runs serially here. The caller owns (and shuts down) it.
    """
    jobs = list(jobs)
    if executor is None or isinstance(executor, SerialExecutor):
        return [function(job) for job in jobs]
    check_picklable(function, jobs)
    futures = [executor.submit(function, job) for job in jobs]
    return [f.result() for f in futures]
