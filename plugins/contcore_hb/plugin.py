"""Registration of the ``hb`` toolbox with the contcore plugin manager."""

from contcore import hookimpl
from contcore.registry import ToolboxEntry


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
