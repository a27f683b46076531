"""Turning a problem package's defaults into registered recipes.

``recipe_entries(defaults)`` returns the :class:`~contcore.registry.RecipeEntry` objects a
problem package returns from ``contcore_register_recipes``.  Every recipe accepts
``settings``: the problem's parameters (``eps=0.03``), ``order`` of the SSM, and ranges
such as ``Omega=(0.7, 1.1)``.
"""

from __future__ import annotations

from typing import Callable

from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore.registry import RecipeEntry
from contcore.study import Study
from contcore_recipes.frc import frc_po, frc_qo
from contcore_ssm import reduce


@frozen(kw_only=True)
class ProblemDefaults:
    """What a problem package fixes for the paper's analyses.

    Parameters
    ----------
    problem : str
        Registered problem name.
    build : callable
        ``build(**params) -> MechanicalSystem``.
    parameters : dict
        Default problem parameters (the keys ``--set`` may override).
    master, resonance : tuple of int
        Master modes and their internal resonance for :func:`contcore_ssm.reduce`.
    order : int
        Default SSM order.
    omega_range : (float, float)
        Default ``Omega`` window of the FRC.
    outputs : tuple of str
        Outputs whose amplitudes are reported.
    """

    problem: str
    build: Callable
    parameters: dict = field(factory=dict)
    master: tuple = (0, 1)
    resonance: tuple = (1, 2)
    order: int = 3
    omega_range: tuple = (0.7, 1.1)
    outputs: tuple = ()


RECIPE_KEYS = {"order", "Omega", "ntst", "workers"}  # workers: used by sweep recipes


def split_settings(defaults: ProblemDefaults, settings: dict):
    """``(problem parameters, recipe options)``; unknown names raise ProblemSpecError."""
    unknown = set(settings) - set(defaults.parameters) - RECIPE_KEYS
    if unknown:
        raise ProblemSpecError(
            f"unknown setting(s) {sorted(unknown)} for problem {defaults.problem!r}; it takes "
            f"{sorted(defaults.parameters)} and the recipe options {sorted(RECIPE_KEYS)}"
        )
    params = {k: v for k, v in settings.items() if k in defaults.parameters}
    options = {k: v for k, v in settings.items() if k in RECIPE_KEYS}
    order = int(options.get("order", defaults.order))
    if order < 1:
        raise ProblemSpecError(f"SSM `order` must be >= 1, got {order}")
    omega = tuple(float(w) for w in options.get("Omega", defaults.omega_range))
    if len(omega) != 2:
        raise ProblemSpecError(f"`Omega` must be a range lo:hi, got {options['Omega']!r}")
    return params, order, omega, int(options.get("ntst", 60))


def _rom(defaults, params, order):
    system = defaults.build(**params)
    return reduce(system, master=defaults.master, order=order, resonance=defaults.resonance)


def run_frc_po(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """SSM reduction and the FRC of periodic orbits."""
    params, order, omega, _ = split_settings(defaults, settings)
    rom = _rom(defaults, params, order)
    frc_po(study, rom, omega, outputs=defaults.outputs)
    return ["frc_po"]


def run_frc_qo(defaults: ProblemDefaults, study: Study, **settings) -> list:
    """SSM reduction, FRC-PO, and the FRC of quasi-periodic orbits from HB1."""
    params, order, omega, ntst = split_settings(defaults, settings)
    rom = _rom(defaults, params, order)
    frc_po(study, rom, omega, outputs=defaults.outputs)
    frc_qo(study, rom, "frc_po", hb=0, ntst=ntst, outputs=defaults.outputs)
    return ["frc_po", "frc_qo"]


def recipe_entries(defaults: ProblemDefaults) -> list:
    """The registered recipes of one problem."""
    def bind(fn):
        return lambda study, **settings: fn(defaults, study, **settings)

    return [
        RecipeEntry(problem=defaults.problem, name="frc-po", run=bind(run_frc_po),
                    description="SSM reduction; periodic orbits over Omega (SN, HB)"),
        RecipeEntry(problem=defaults.problem, name="frc-qo", run=bind(run_frc_qo),
                    description="FRC-PO, then quasi-periodic orbits (ROM cycles) from HB1 (PD, SN, NS)"),
    ]
