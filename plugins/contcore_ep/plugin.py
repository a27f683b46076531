"""Registration of the equilibrium toolbox."""

from contcore.hookspecs import hookimpl
from contcore.registry import RebuilderEntry, ToolboxEntry


@hookimpl
def contcore_register_toolboxes():
    return [ToolboxEntry(name="ep", description="equilibria of x' = f(x, p): SN, HB, BP; branch switching; fold and Hopf curves",
                         special_points=("SN", "HB", "BP", "CP", "BT", "GH"))]


@hookimpl
def contcore_register_rebuilders():
    """``ep.equilibrium``, ``ep.fold-curve``, ``ep.hopf-curve``: equilibria and their fold and Hopf
    curves at a saved point (``contcore resume``)."""
    from contcore_ep.equilibrium import rebuild_equilibrium
    from contcore_ep.fold_curve import rebuild_fold_curve
    from contcore_ep.hopf_curve import rebuild_hopf_curve

    return [RebuilderEntry(name="ep.equilibrium", build=rebuild_equilibrium,
                           description="equilibria of a rebuilt vector field at a saved point"),
            RebuilderEntry(name="ep.fold-curve", build=rebuild_fold_curve,
                           description="fold curves of equilibria at a saved point"),
            RebuilderEntry(name="ep.hopf-curve", build=rebuild_hopf_curve,
                           description="Hopf curves of equilibria at a saved point")]


@hookimpl
def contcore_branch_switch(point, rebuild, active, run_active, plugins, options):
    """BP -> the crossing equilibria; SN / HB with two parameters -> fold / Hopf curves."""
    from contcore_ep.branch_switch import branch_switch

    return branch_switch(point, rebuild, active, run_active, plugins, options)
