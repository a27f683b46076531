"""The seam between sweeps and where their jobs run (the executor hook).

A sweep (an attractor diagram over ``Omega``, a batch of shootings) hands independent jobs
to an *executor*; plugins register executor factories through
``contcore_register_executors`` (:class:`contcore.registry.ExecutorEntry`: serial, a local
process pool, dask), and :func:`make_executor` builds one by name.

To implement an executor you need a factory ``make(workers) -> executor`` whose result:

1. has ``submit(fn, *args, **kwargs) -> future`` with the ``concurrent.futures.Future``
   interface (``result()`` returns ``fn``'s value or raises its exception);
2. has ``shutdown(wait=True)``, after which no job of it runs or is left behind;
3. is a context manager (``__enter__`` returns the executor, ``__exit__`` shuts it down);
4. runs ``fn`` on exactly the arguments given (pickled copies in other processes are
   fine; sweeps pass module-level functions and plain data), so that the results do not
   depend on the executor or the number of workers (bit-identical sweeps);
5. refuses ``workers < 1`` with a :class:`~contcore.errors.ProblemSpecError`, and a missing
   optional dependency with a :class:`~contcore.errors.PluginError` saying what to install.

:func:`check_executor` refuses, with a :class:`~contcore.errors.PluginError` naming the
factory, an object that lacks this interface.
"""

from __future__ import annotations

from typing import Any, Callable, Protocol, runtime_checkable

from contcore.errors import PluginError, ProblemSpecError

#: what sweeps call on an executor
METHODS = ("submit", "shutdown", "__enter__", "__exit__")


@runtime_checkable
class Executor(Protocol):
    """A ``concurrent.futures.Executor``-like object (see the module checklist)."""

    def submit(self, fn: Callable, /, *args, **kwargs) -> Any:
        """Schedule ``fn(*args, **kwargs)``; return its future."""

    def shutdown(self, wait: bool = True) -> None:
        """Stop accepting jobs and release the workers."""

    def __enter__(self) -> "Executor":
        """The executor itself."""

    def __exit__(self, *exc) -> Any:
        """Shut down."""


def check_executor(executor, source: str) -> Executor:
    """``executor`` if it has every method of :data:`METHODS`, else a :class:`PluginError`
    naming ``source`` (the factory) and the methods it lacks."""
    missing = [m for m in METHODS if not callable(getattr(executor, m, None))]
    if missing:
        raise PluginError(
            f"executor {source!r} returned {type(executor).__name__}, which lacks {missing}; an "
            "executor has the concurrent.futures.Executor interface (see contcore.executor)")
    return executor


def make_executor(plugins, name: str, workers: int = 1) -> Executor:
    """The executor ``name`` registered through ``contcore_register_executors``, with ``workers``."""
    from contcore.plugin_manager import executors

    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ProblemSpecError(f"`workers` = {workers!r} must be an integer >= 1")
    known = executors(plugins)
    if name not in known:
        raise PluginError(f"no installed plugin registers the executor {name!r}; installed executors: "
                          f"{sorted(known)}")
    return check_executor(known[name].make(workers), name)
