"""Registration of the equilibrium toolbox."""

from contcore.hookspecs import hookimpl
from contcore.registry import RebuilderEntry, ToolboxEntry


@hookimpl
def contcore_register_toolboxes():
    return [ToolboxEntry(name="ep", description="equilibria of x' = f(x, p): SN, HB, BP; branch switching; fold and Hopf curves",
                         special_points=("SN", "HB", "BP", "CP", "BT", "GH"))]


@hookimpl
def contcore_register_rebuilders():
    """``ep.equilibrium``: equilibrium problems at a saved point (``contcore resume``)."""
    from contcore_ep.equilibrium import rebuild_equilibrium

    return [RebuilderEntry(name="ep.equilibrium", build=rebuild_equilibrium,
                           description="equilibria of a rebuilt vector field at a saved point")]


@hookimpl
def contcore_branch_switch(point, rebuild, active, run_active, plugins, options):
    """BP -> the crossing equilibria; SN / HB with two parameters -> fold / Hopf curves."""
    from contcore_ep.branch_switch import branch_switch

    return branch_switch(point, rebuild, active, run_active, plugins, options)
