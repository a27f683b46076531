"""Registration of the equilibrium toolbox."""

from contcore.hookspecs import hookimpl
from contcore.registry import ToolboxEntry


@hookimpl
def contcore_register_toolboxes():
    return [ToolboxEntry(name="ep", description="equilibria of x' = f(x, p): SN, HB, BP; branch switching; fold and Hopf curves",
                         special_points=("SN", "HB", "BP", "CP", "BT", "GH"))]
