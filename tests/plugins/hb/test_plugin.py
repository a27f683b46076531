"""Registration of the hb toolbox through the plugin manager."""

import contcore_hb.plugin

from contcore.plugin_manager import get_plugin_manager, toolboxes


def test_toolbox_is_registered_with_its_special_points():
    pm = get_plugin_manager(load_entry_points=False, plugins=(contcore_hb.plugin,))
    boxes = toolboxes(pm)
    assert set(boxes) == {"hb"}
    assert set(boxes["hb"].special_points) == {"PD", "SN", "NS"}


def test_entry_point_loads_the_toolbox():
    assert "hb" in toolboxes(get_plugin_manager())
