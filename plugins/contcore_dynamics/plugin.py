"""The hook implementations of contcore_dynamics (entry point ``contcore: dynamics``)."""

from __future__ import annotations

from contcore import hookimpl
from contcore.registry import ExecutorEntry, RebuilderEntry, ToolboxEntry
from contcore_dynamics.executors import dask_executor, process_pool, serial_executor


@hookimpl
def contcore_register_executors():
    """The serial, local process-pool and dask executors."""
    return [
        ExecutorEntry(name="serial", make=serial_executor,
                      description="run jobs one after another in this process"),
        ExecutorEntry(name="process", make=process_pool,
                      description="local process pool (concurrent.futures), the default"),
        ExecutorEntry(name="dask", make=dask_executor,
                      description="dask.distributed LocalCluster of worker processes (contcore[dask])"),
    ]


@hookimpl
def contcore_register_toolboxes():
    """contcore_dynamics as a toolbox (it detects no special points)."""
    return [ToolboxEntry(name="dynamics",
                         description="time integration, Poincare sections, PSD, Lyapunov exponents, "
                                     "attractor diagrams, shooting")]


@hookimpl
def contcore_register_rebuilders():
    """``dynamics.krylov-shooting``: matrix-free shooting runs restarted from a saved label."""
    from contcore_dynamics.krylov_shooting_continuation import rebuild_krylov_shooting

    return [RebuilderEntry(name="dynamics.krylov-shooting", build=rebuild_krylov_shooting,
                           description="forced periodic orbit by matrix-free Newmark shooting, at a saved point")]
