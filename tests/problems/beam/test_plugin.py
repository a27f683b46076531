"""Registration of ``beam`` through the pluggy hook, as a third-party package does it."""

import attrs

from contcore import plugin_manager
from contcore_beam import BeamParameters, plugin
from contcore_model.mechanical_system import MechanicalSystem


def _entry():
    pm = plugin_manager.get_plugin_manager(load_entry_points=False, plugins=[plugin])
    return plugin_manager.problem(pm, "beam")


def test_hook_registers_beam_with_its_outputs():
    entry = _entry()
    assert entry.outputs == ("q1", "q2", "w")
    assert entry.parameters == attrs.asdict(BeamParameters())
    assert entry.parameters["a0"] == 14.2365


def test_registered_factory_builds_from_the_registered_parameters():
    entry = _entry()
    system = entry.build(**{**entry.parameters, "n": 3})
    assert isinstance(system, MechanicalSystem)
    assert system.n == 3
    assert set(system.outputs) == set(entry.outputs)
