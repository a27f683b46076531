"""Registration of ``two-dof`` through the pluggy hook, as a third-party package does it."""

from contcore import plugin_manager
from contcore_oscillators import TwoDOFParameters, plugin
from contcore_model.mechanical_system import MechanicalSystem


def _entry():
    pm = plugin_manager.get_plugin_manager(load_entry_points=False, plugins=[plugin])
    return plugin_manager.problem(pm, "two-dof")


def test_hook_registers_two_dof_with_its_outputs():
    entry = _entry()
    assert entry.outputs == ("x1", "x2")
    assert entry.parameters == {"c1": 0.005, "c2": 0.01, "b1": 1.0, "b2": 1.0, "f1": 1.0, "f2": 0.0, "eps": 0.01}


def test_registered_factory_builds_from_the_registered_parameters():
    entry = _entry()
    system = entry.build(**{**entry.parameters, "eps": 0.02})
    assert isinstance(system, MechanicalSystem)
    assert system.parameters == {**entry.parameters, "eps": 0.02}
    assert TwoDOFParameters(**system.parameters).eps == 0.02
