"""Registration of the coll and po toolboxes (both from contcore_po's plugin) through the plugin manager."""

import contcore_po.plugin

from contcore.plugin_manager import get_plugin_manager, toolboxes


def test_toolboxes_are_registered():
    pm = get_plugin_manager(load_entry_points=False, plugins=(contcore_po.plugin,))
    boxes = toolboxes(pm)
    assert set(boxes) == {"coll", "po"}
    assert set(boxes["po"].special_points) == {"PD", "SN", "BP", "NS", "Tinf", "R1", "R2", "R3", "R4", "LPPD",
                                               "LPNS", "PDNS", "NSNS", "CPC", "GPD", "CH"}
