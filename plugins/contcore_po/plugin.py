"""Registration of the ``po`` toolbox with the contcore plugin manager."""

from contcore import hookimpl
from contcore.registry import RebuilderEntry, ToolboxEntry


@hookimpl
def contcore_register_toolboxes():
    """The collocation and periodic-orbit toolboxes, and the special points they detect."""
    return [
        ToolboxEntry(
            name="coll",
            description="trajectory segments by Gauss collocation with mesh adaptation "
                        "(contcore_po.collocation)",
            special_points=(),
        ),
        ToolboxEntry(
            name="po",
            description="periodic orbits by collocation: Floquet multipliers, PD/SN/NS/Tinf, switching; "
                        "LPC/PD/NS curves and their codimension-two points",
            special_points=("PD", "SN", "BP", "NS", "Tinf", "R1", "R2", "R3", "R4", "LPPD", "LPNS",
                            "PDNS", "NSNS", "CPC", "GPD", "CH"),
        )
    ]


@hookimpl
def contcore_register_rebuilders():
    """``po.orbit``, ``po.eigenfunction-curve``, ``po.ns-curve``: cycles, PD / fold and NS curves
    at a saved point."""
    from contcore_po.codim2.extended_orbit import rebuild_eigenfunction_curve
    from contcore_po.codim2.ns_curve import rebuild_ns_curve
    from contcore_po.periodic_orbit import rebuild_orbit

    return [
        RebuilderEntry(name="po.orbit", build=rebuild_orbit,
                       description="periodic orbits (autonomous or forced) on a saved point's mesh"),
        RebuilderEntry(name="po.eigenfunction-curve", build=rebuild_eigenfunction_curve,
                       description="PD and fold curves of cycles at a saved point"),
        RebuilderEntry(name="po.ns-curve", build=rebuild_ns_curve,
                       description="Neimark-Sacker (torus) curves of cycles at a saved point"),
    ]


@hookimpl
def contcore_branch_switch(point, rebuild, active, run_active, plugins, options):
    """HB -> cycles; PD -> doubled cycles; BP of cycles -> second family; PD / SN / NS curves;
    GH / ZH / HH of equilibrium curves -> LPC / NS curves."""
    from contcore_po.branch_switch import branch_switch

    return branch_switch(point, rebuild, active, run_active, plugins, options)
