"""Registration of the shell problem through the contcore hook."""

import pluggy

from contcore.hookspecs import PROJECT
from contcore import hookspecs
from contcore_shell import plugin
from contcore_shell.shell_model import shell


def _manager():
    pm = pluggy.PluginManager(PROJECT)
    pm.add_hookspecs(hookspecs)
    pm.register(plugin)
    return pm


def test_hook_registers_the_shell_problem():
    (entries,) = _manager().hook.contcore_register_problems()
    (entry,) = entries
    assert entry.name == "shell" and entry.build is shell
    assert entry.outputs == ("z_out1", "z_out2") and entry.parameters["rise"] == 0.041


def test_registered_factory_builds_with_overrides():
    (entries,) = _manager().hook.contcore_register_problems()
    system = entries[0].build(n_width=2, n_length=4)
    assert system.n == 6 * 15 - 18
