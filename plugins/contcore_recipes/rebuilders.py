"""What the recipes register so that every run they write can be resumed from a saved label.

The recipes build their fields from a registered problem (``contcore_register_problems``):
the SSM-reduced model of the problem at given parameters (``recipes.rom``, the Cartesian
field ``rom.cartesian``) or the full first-order system (``recipes.full-field``).  Each field
they hand to a toolbox carries the :class:`~contcore.rebuild.RebuildSpec` of its source, so
the toolbox's own rebuilder (``ep.equilibrium``, ``po.orbit``, ...) can re-create it (the
toolboxes that take the model itself, harmonic balance and shooting, get its source
``recipes.full-system``); the
functions the recipes add to the toolbox problems carry theirs (``recipes.collapse``, and
the amplitude outputs of :mod:`contcore_recipes.outputs`).
"""

from __future__ import annotations

import attrs

from contcore.errors import PluginError
from contcore.plugin_manager import problems
from contcore.rebuild import RebuildSpec
from contcore_ssm import reduce


def rom_spec(problem: str, parameters: dict, master, resonance, order: int, *, gauge: str,
             forcing_order: int) -> RebuildSpec:
    """The spec of ``reduce(build(**parameters), master, order, resonance, gauge=, forcing_order=).cartesian``."""
    return RebuildSpec(name="recipes.rom", kwargs={
        "problem": problem, "parameters": dict(parameters), "master": list(master),
        "resonance": list(resonance), "order": int(order), "gauge": str(gauge),
        "forcing_order": int(forcing_order)})


def with_rebuild(rom, spec: RebuildSpec):
    """``rom`` whose Cartesian field carries ``spec`` (what recipes continue)."""
    return attrs.evolve(rom, cartesian=attrs.evolve(rom.cartesian, rebuild=spec))


def full_field_spec(problem: str, parameters: dict) -> RebuildSpec:
    """The spec of ``build(**parameters).first_order_field()``."""
    return RebuildSpec(name="recipes.full-field", kwargs={"problem": problem, "parameters": dict(parameters)})


def full_system_spec(problem: str, parameters: dict) -> RebuildSpec:
    """The spec of the full model ``build(**parameters)`` itself (harmonic balance, shooting)."""
    return RebuildSpec(name="recipes.full-system", kwargs={"problem": problem, "parameters": dict(parameters)})


def _system(plugins, problem: str, parameters: dict):
    known = problems(plugins)
    if problem not in known:
        raise PluginError(f"the run was computed for problem {problem!r}, which no installed package "
                          f"registers; installed problems: {sorted(known)}")
    return known[problem].build(**parameters)


def reduced_model(plugins, source: dict):
    """The reduced model a ``recipes.rom`` spec (as JSON) describes, its field carrying the spec."""
    spec = RebuildSpec.from_json(source, "recipes.rom")
    kw = spec.kwargs
    rom = reduce(_system(plugins, kw["problem"], kw["parameters"]), master=tuple(kw["master"]),
                 order=int(kw["order"]), resonance=tuple(kw["resonance"]), gauge=str(kw["gauge"]),
                 forcing_order=int(kw["forcing_order"]))
    return with_rebuild(rom, spec)


def full_system(plugins, source: dict):
    """``(system, field)`` of a ``recipes.full-field`` spec (as JSON), the field carrying the spec."""
    spec = RebuildSpec.from_json(source, "recipes.full-field")
    system = _system(plugins, spec.kwargs["problem"], spec.kwargs["parameters"])
    return system, attrs.evolve(system.first_order_field(), rebuild=spec)


def rebuild_rom(point, base, plugins, **kwargs):
    """Field source ``recipes.rom``: the reduced model's Cartesian field, reduced again."""
    return reduced_model(plugins, {"name": "recipes.rom", "kwargs": kwargs}).cartesian


def rebuild_full_system(point, base, plugins, *, problem, parameters):
    """System source ``recipes.full-system``: the registered problem's full model."""
    return _system(plugins, problem, parameters)


def rebuild_full_field(point, base, plugins, **kwargs):
    """Field source ``recipes.full-field``: the full system's first-order field."""
    return full_system(plugins, {"name": "recipes.full-field", "kwargs": kwargs})[1]
