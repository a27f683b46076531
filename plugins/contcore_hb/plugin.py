"""Registration of the ``hb`` toolbox with the contcore plugin manager."""

from contcore import hookimpl
from contcore.registry import RebuilderEntry, ToolboxEntry


@hookimpl
def contcore_register_toolboxes():
    """The harmonic-balance toolbox and the special points it detects."""
    return [
        ToolboxEntry(
            name="hb",
            description="forced periodic orbits by harmonic balance (AFT): Hill exponents, SN/NS/PD",
            special_points=("PD", "SN", "NS"),
        )
    ]


@hookimpl
def contcore_register_rebuilders():
    """``hb.orbit``: harmonic-balance FRC runs restarted from a saved label."""
    from contcore_hb.frc import rebuild_orbit

    return [RebuilderEntry(name="hb.orbit", build=rebuild_orbit,
                           description="forced periodic orbit by harmonic balance, at a saved point")]
