"""Registration of the ``po`` toolbox with the contcore plugin manager."""

from contcore import hookimpl
from contcore.registry import ToolboxEntry


@hookimpl
def contcore_register_toolboxes():
    """The periodic-orbit toolbox and the special points it detects."""
    return [
        ToolboxEntry(
            name="po",
            description="periodic orbits by collocation: Floquet multipliers, PD/SN/NS/Tinf, switching",
            special_points=("PD", "SN", "BP", "NS", "Tinf"),
        )
    ]
