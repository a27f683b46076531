"""Rebuilding a problem from a saved point through rebuilders registered by installed plugins.

A run saves, next to its points, *how* its problem was made: a :class:`RebuildSpec` per piece,
the registered name of a rebuilder and JSON keyword arguments.  The first spec builds the
base problem at a labelled point (a toolbox: equilibria, cycles, a curve of PD points), every
further spec re-adds one function that was added to it (a recipe's collapse test, a user's
test), in the order they were added (COCO's toolbox stacking, rebuilt from saved data).

Rebuilders come only from :func:`contcore.plugin_manager.rebuilders` (the hook
``contcore_register_rebuilders``): a name in a study file selects one of the installed
functions and is never imported, so a study folder cannot make contcore execute its code.
"""

from __future__ import annotations

import json
import re
from typing import Any, Mapping

from attrs import field, frozen

from contcore.errors import PluginError, ProblemSpecError, StorageError

_NAME = re.compile(r"^[a-z][a-z0-9_-]*(\.[a-z0-9][a-z0-9_-]*)+$")


def _json_kwargs(kwargs) -> dict:
    kwargs = dict(kwargs)
    try:
        # a round trip keeps exactly what run.json will hold (tuples become lists)
        return json.loads(json.dumps(kwargs, allow_nan=False))
    except (TypeError, ValueError) as exc:
        raise ProblemSpecError(
            f"rebuild keyword arguments must be JSON data (numbers, strings, lists, dicts), got "
            f"{kwargs!r} ({exc})") from None


@frozen(kw_only=True)
class RebuildSpec:
    """A registered rebuilder's name and its JSON keyword arguments.

    Parameters
    ----------
    name : str
        Dotted lower-case name under which a plugin registers the rebuilder (``po.orbit``).
    kwargs : dict
        JSON keyword arguments of the rebuilder (stored in ``run.json``).
    """

    name: str
    kwargs: Mapping[str, Any] = field(factory=dict, converter=_json_kwargs)

    def __attrs_post_init__(self):
        if not isinstance(self.name, str) or not _NAME.match(self.name):
            raise ProblemSpecError(
                f"rebuilder name {self.name!r} must be dotted lower-case words such as 'po.orbit'")

    def as_json(self) -> dict:
        """``{"name": ..., "kwargs": {...}}``."""
        return {"name": self.name, "kwargs": dict(self.kwargs)}

    @classmethod
    def from_json(cls, data, where: str) -> "RebuildSpec":
        """The spec of a ``run.json`` entry; :class:`StorageError` naming ``where`` if malformed."""
        if not isinstance(data, dict) or set(data) != {"name", "kwargs"} or not isinstance(data["kwargs"], dict):
            raise StorageError(f"{where}: rebuild entry {data!r} is not {{'name': ..., 'kwargs': {{...}}}}")
        try:
            return cls(name=data["name"], kwargs=data["kwargs"])
        except ProblemSpecError as exc:
            raise StorageError(f"{where}: {exc}") from None


def resolve(plugins, spec: RebuildSpec, point, problem=None):
    """Call the installed rebuilder ``spec.name`` with ``spec.kwargs``."""
    from contcore.plugin_manager import rebuilders

    known = rebuilders(plugins)
    if spec.name not in known:
        raise PluginError(
            f"no installed plugin registers the rebuilder {spec.name!r} named by the run; installed "
            f"rebuilders: {sorted(known)}. Install the package that wrote the study, or pass the "
            "problem to resume")
    return known[spec.name].build(point, problem, plugins, **spec.kwargs)


def rebuild_problem(plugins, specs, point):
    """The problem of a saved run at ``point``: the base spec, then every added function's."""
    if not specs:
        raise ProblemSpecError("no rebuild specification to rebuild the problem from")
    problem = None
    for spec in specs:
        problem = resolve(plugins, spec, point, problem)
    if problem.dim != point.u.size:
        raise PluginError(
            f"rebuilder {specs[0].name!r} built a problem of {problem.dim} unknowns at label "
            f"{point.label}, whose solution has {point.u.size}")
    return problem


def rebuilt_argument(name: str, rebuild, point, plugins, options: dict):
    """An object a run's base problem was built with: ``options[name]`` when given, else
    rebuilt from the argument ``name`` of the run's base :class:`RebuildSpec` (a spec itself).

    Branch switches use it to recover what they continue (a toolbox's ``field``) from saved
    data alone, so that one toolbox can leave another's run without importing it.
    """
    if options.get(name) is not None:
        return options[name]
    if not rebuild:
        raise ProblemSpecError(
            f"label {point.label} ({point.kind}): the run saved no rebuild specification, so its {name} "
            f"cannot be rebuilt; pass it as options={{{name!r}: ...}}")
    if name not in rebuild[0].kwargs:
        raise ProblemSpecError(
            f"label {point.label} ({point.kind}): the run's rebuilder {rebuild[0].name!r} saved no "
            f"argument {name!r}; pass it as options={{{name!r}: ...}}")
    return resolve(plugins, RebuildSpec.from_json(rebuild[0].kwargs[name], rebuild[0].name), point)
