"""Building the pluggy plugin manager (never at import time)."""

from __future__ import annotations

import logging
from importlib import metadata

import pluggy

from contcore import hookspecs
from contcore.errors import PluginError

log = logging.getLogger(__name__)


def get_plugin_manager(load_entry_points: bool = True, plugins=()) -> pluggy.PluginManager:
    """Return a fresh plugin manager with contcore's hook specifications.

    Parameters
    ----------
    load_entry_points : bool
        Load every package registered in the entry-point group ``contcore`` (the built-in
        plugins and problems are registered there too).  A package that fails to import
        is logged, skipped and listed by :func:`skipped_plugins`: one broken third-party
        plugin must not take the others down.
    plugins : iterable
        Extra plugin objects or modules to register (tests pass fakes here).
    """
    pm = pluggy.PluginManager(hookspecs.PROJECT)
    pm.add_hookspecs(hookspecs)
    for plugin in plugins:
        pm.register(plugin)
    pm.contcore_skipped = []
    if load_entry_points:
        for ep in metadata.entry_points(group=hookspecs.PROJECT):
            if pm.get_plugin(ep.name) is not None or pm.is_blocked(ep.name):
                continue
            try:
                pm.register(ep.load(), name=ep.name)
            except Exception as exc:  # an installed package broke on import or registration
                reason = (f"{ep.value}: {type(exc).__name__}: {exc}; reinstall or uninstall the "
                          "package that provides it")
                log.warning("plugin %r skipped: %s", ep.name, reason)
                pm.contcore_skipped.append((ep.name, reason))
    return pm


def skipped_plugins(pm: pluggy.PluginManager) -> list:
    """``(entry-point name, reason)`` of each package :func:`get_plugin_manager` could not load."""
    return list(getattr(pm, "contcore_skipped", ()))


_KEYS = {"recipe": lambda entry: (entry.problem, entry.name), "problem defaults": lambda entry: entry.problem}


def _collect(results, kind: str) -> dict:
    key_of = _KEYS.get(kind, lambda entry: entry.name)
    entries = {}
    for group in results:
        for entry in group or ():
            key = key_of(entry)
            if key in entries:
                raise PluginError(f"two packages register the {kind} {key!r}; uninstall one")
            entries[key] = entry
    return entries


def problems(pm: pluggy.PluginManager) -> dict:
    """Registered problems by name."""
    return _collect(pm.hook.contcore_register_problems(), "problem")


def problem_defaults(pm: pluggy.PluginManager) -> dict:
    """The analysis defaults problems declare (``contcore_problem_defaults``), by problem name."""
    return _collect(pm.hook.contcore_problem_defaults(), "problem defaults")


def recipes(pm: pluggy.PluginManager) -> dict:
    """Registered recipes keyed by ``(problem, recipe)``, given every problem's declared defaults."""
    declared = tuple(problem_defaults(pm).values())
    return _collect(pm.hook.contcore_register_recipes(problem_defaults=declared), "recipe")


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
