"""Registration of the coupled-oscillator problem with contcore (entry point ``contcore``)."""

from __future__ import annotations

import attrs

import contcore
from contcore.registry import ProblemEntry
from contcore_oscillators.two_dof import OUTPUTS, TwoDOFParameters, two_dof


@contcore.hookimpl
def contcore_register_problems():
    """The ``two-dof`` problem: eq. (system1) with the paper's parameters as defaults."""
    return [
        ProblemEntry(
            name="two-dof",
            build=two_dof,
            description="two coupled oscillators with 1:2 internal resonance (paper eq. system1)",
            parameters=attrs.asdict(TwoDOFParameters()),
            outputs=OUTPUTS,
            figure=("Omega", f"amp.{OUTPUTS[0]}"),
            demo="frc-qo",
        )
    ]


@contcore.hookimpl
def contcore_register_recipes():
    """The paper's analyses of the two-dof system (Sect. 3): O(3), Omega in [0.7, 1.1]."""
    from contcore_recipes.registry import ProblemDefaults, recipe_entries

    return recipe_entries(ProblemDefaults(
        problem="two-dof", build=two_dof, parameters=attrs.asdict(TwoDOFParameters()),
        master=(0, 1), resonance=(1, 2), order=3, omega_range=(0.7, 1.1), outputs=OUTPUTS, at=0.9884,
    ))
