"""Package attributes imported on first access (PEP 562), so that importing a package is cheap.

``import contcore`` must not import scipy.sparse, networkx or matplotlib: command-line start-up
and light scripts pay only for what they use.  A package declares ``{name: module}`` and
installs the returned ``__getattr__`` and ``__dir__``; ``from package import name`` then
imports ``module`` once and caches the attribute in the package namespace, and
``package.submodule`` imports the submodule as an explicit import would.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import types


def lazy_exports(namespace: dict, exports: dict):
    """``(__getattr__, __dir__)`` for the package whose globals are ``namespace``.

    Parameters
    ----------
    namespace : dict
        The package's ``globals()`` (the attribute is cached there after its first import).
    exports : dict
        ``{attribute name: module that defines it}``.
    """
    package = namespace["__name__"]

    def __getattr__(name):
        module = exports.get(name)
        if module is None:  # ``package.submodule`` keeps working without an explicit import
            if name.startswith("_") or importlib.util.find_spec(f"{package}.{name}") is None:
                raise AttributeError(f"module {package!r} has no attribute {name!r}")
            return importlib.import_module(f"{package}.{name}")
        value = getattr(importlib.import_module(module), name)
        namespace[name] = value
        return value

    def __dir__():
        return sorted(set(namespace) | set(exports))

    sys.modules[package].__class__ = _exports_win(exports)
    return __getattr__, __dir__


def _exports_win(exports: dict) -> type:
    """A module class on which an export keeps its name when the same-named submodule is
    imported (``contcore_po.periodic_orbit`` the function, not the module), as with eager
    ``from .periodic_orbit import periodic_orbit`` in ``__init__``."""

    class Package(types.ModuleType):
        def __setattr__(self, name, value):
            if name in exports and isinstance(value, types.ModuleType):
                return
            super().__setattr__(name, value)

    return Package
