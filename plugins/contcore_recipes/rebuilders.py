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

from contcore.errors import PluginError, ProblemSpecError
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


#: arguments of :func:`~contcore_ssm.reduce` that a ``recipes.rom`` spec may record besides those
#: of :func:`rom_spec` (the specs the registered recipes write leave them at reduce's defaults)
REDUCE_OPTIONS = ("formulation", "reltol", "frequency_tol", "spectral_method", "use_symmetry")

#: what to do with a run whose reduced model cannot be rebuilt
PASS_THE_PROBLEM = ("resume it in Python with the problem: study.resume(run, label, problem=lambda point: ...) "
                    "(or study.continue_from(run, label, problem=...)), rebuilding the run's problem at the point")


def script_rom_spec(rom) -> RebuildSpec | None:
    """The ``recipes.rom`` spec of a reduced model made by :func:`~contcore_ssm.reduce` in a script.

    It records the problem its system names (``system.name``: the registered problem's build
    is expected to be what made it), the parameters it was built from (``system.parameters``),
    the arguments of ``reduce`` and the system's :meth:`~contcore_model.MechanicalSystem.fingerprint`;
    the rebuilder checks the problem is installed and builds the same system.  ``None``
    where the model cannot be made again from saved data: modes passed to ``reduce``
    (``spectrum=``: their normalisation fixes the reduced coordinates), or parameters that are
    not JSON data.
    """
    arguments = dict(getattr(rom, "arguments", {}) or {})
    if not arguments or arguments.get("spectrum"):
        return None
    try:
        spec = rom_spec(rom.system.name, dict(rom.system.parameters), arguments["master"], arguments["resonance"],
                        arguments["order"], gauge=arguments["gauge"], forcing_order=arguments["forcing_order"])
        return RebuildSpec(name=spec.name, kwargs={**spec.kwargs, **{k: arguments[k] for k in REDUCE_OPTIONS},
                                                   "fingerprint": rom.system.fingerprint()})
    except ProblemSpecError:
        return None  # parameters that are not JSON data: nothing to record them by


def resumable(rom):
    """``rom`` whose Cartesian field carries a rebuild spec where one can be made: its own (the
    registered recipes' :func:`rom_spec`), else :func:`script_rom_spec`.  Every recipe function
    that continues a reduced model calls it first, so that its runs resume from a label."""
    if rom.cartesian.rebuild is not None:
        return rom
    spec = script_rom_spec(rom)
    return rom if spec is None else with_rebuild(rom, spec)


def with_rebuild(rom, spec: RebuildSpec):
    """``rom`` whose Cartesian field carries ``spec`` (what recipes continue)."""
    return attrs.evolve(rom, cartesian=attrs.evolve(rom.cartesian, rebuild=spec))


def full_field_spec(problem: str, parameters: dict) -> RebuildSpec:
    """The spec of ``build(**parameters).first_order_field()``."""
    return RebuildSpec(name="recipes.full-field", kwargs={"problem": problem, "parameters": dict(parameters)})


def full_system_spec(problem: str, parameters: dict) -> RebuildSpec:
    """The spec of the full model ``build(**parameters)`` itself (harmonic balance, shooting)."""
    return RebuildSpec(name="recipes.full-system", kwargs={"problem": problem, "parameters": dict(parameters)})


def _system(plugins, problem: str, parameters: dict, fingerprint: str | None = None):
    """The registered ``problem`` built with ``parameters``; where the run recorded its system's
    ``fingerprint``, checked to be that system."""
    known = problems(plugins)
    if problem not in known:
        raise PluginError(f"the run was computed for a system named {problem!r}, which no installed package "
                          f"registers as a problem (installed problems: {sorted(known)}); install the package that "
                          f"registers it, or {PASS_THE_PROBLEM}")
    try:
        system = known[problem].build(**parameters)
    except (TypeError, ProblemSpecError) as exc:  # recorded parameters its build does not take
        raise ProblemSpecError(f"problem {problem!r} cannot be built from the run's recorded parameters "
                               f"{parameters} ({exc}); {PASS_THE_PROBLEM}") from None
    if fingerprint is not None and system.fingerprint() != fingerprint:
        raise ProblemSpecError(
            f"problem {problem!r} built with the run's recorded parameters {parameters} is not the system the run "
            f"was computed with (its matrices, nonlinearity, forcing or eps differ: the system was changed after it "
            f"was built, or the package changed); {PASS_THE_PROBLEM}")
    return system


def reduced_model(plugins, source: dict):
    """The reduced model a ``recipes.rom`` spec (as JSON) describes, its field carrying the spec."""
    spec = RebuildSpec.from_json(source, "recipes.rom")
    kw = spec.kwargs
    system = _system(plugins, kw["problem"], kw["parameters"], kw.get("fingerprint"))
    rom = reduce(system, master=tuple(kw["master"]), order=int(kw["order"]), resonance=tuple(kw["resonance"]),
                 gauge=str(kw["gauge"]), forcing_order=int(kw["forcing_order"]),
                 **{k: kw[k] for k in REDUCE_OPTIONS if k in kw})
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
