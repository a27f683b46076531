"""Building the pluggy plugin manager (never at import time)."""

from __future__ import annotations

import pluggy

from contcore import hookspecs
from contcore.errors import PluginError


def get_plugin_manager(load_entry_points: bool = True, plugins=()) -> pluggy.PluginManager:
    """Return a fresh plugin manager with contcore's hook specifications.

    Parameters
    ----------
    load_entry_points : bool
        Load every package registered in the entry-point group ``contcore`` (the built-in
        plugins and problems are registered there too).
    plugins : iterable
        Extra plugin objects or modules to register (tests pass fakes here).
    """
    pm = pluggy.PluginManager(hookspecs.PROJECT)
    pm.add_hookspecs(hookspecs)
    for plugin in plugins:
        pm.register(plugin)
    if load_entry_points:
        try:
            pm.load_setuptools_entrypoints(hookspecs.PROJECT)
        except Exception as exc:  # an installed package broke on import
            raise PluginError(
                f"loading the entry points of group 'contcore' failed: {exc!r}; "
                "reinstall the offending package or uninstall it"
            ) from exc
    return pm


def _collect(results, kind: str) -> dict:
    entries = {}
    for group in results:
        for entry in group or ():
            key = entry.name if kind != "recipe" else (entry.problem, entry.name)
            if key in entries:
                raise PluginError(f"two packages register the {kind} {key!r}; uninstall one")
            entries[key] = entry
    return entries


def problems(pm: pluggy.PluginManager) -> dict:
    """Registered problems by name."""
    return _collect(pm.hook.contcore_register_problems(), "problem")


def recipes(pm: pluggy.PluginManager) -> dict:
    """Registered recipes keyed by ``(problem, recipe)``."""
    return _collect(pm.hook.contcore_register_recipes(), "recipe")


def toolboxes(pm: pluggy.PluginManager) -> dict:
    """Registered toolboxes by name."""
    return _collect(pm.hook.contcore_register_toolboxes(), "toolbox")


def executors(pm: pluggy.PluginManager) -> dict:
    """Registered executor factories by name."""
    return _collect(pm.hook.contcore_register_executors(), "executor")


def rebuilders(pm: pluggy.PluginManager) -> dict:
    """Registered rebuilders by name (:mod:`contcore.rebuild`)."""
    return _collect(pm.hook.contcore_register_rebuilders(), "rebuilder")


def problem(pm: pluggy.PluginManager, name: str):
    """The problem entry called ``name``; a :class:`PluginError` lists the known ones."""
    known = problems(pm)
    if name not in known:
        raise PluginError(f"no problem named {name!r}; installed problems: {sorted(known)}")
    return known[name]
