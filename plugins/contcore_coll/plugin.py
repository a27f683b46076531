"""Registration of the ``coll`` toolbox with the contcore plugin manager."""

from contcore import hookimpl
from contcore.registry import ToolboxEntry


@hookimpl
def contcore_register_toolboxes():
    """The collocation toolbox (no special points of its own)."""
    return [
        ToolboxEntry(
            name="coll",
            description="trajectory segments by Gauss collocation with mesh adaptation",
            special_points=(),
        )
    ]
