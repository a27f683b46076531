"""Registration of the curved-beam problem with contcore (entry point ``contcore``)."""

from __future__ import annotations

import attrs

import contcore
from contcore.registry import ProblemEntry
from contcore_beam.coexisting_attractors import OMEGA_E
from contcore_beam.curved_beam import OUTPUTS, BeamParameters, beam


@contcore.hookimpl
def contcore_register_problems():
    """The ``beam`` problem: eq. (system 2) with the paper's parameters as defaults."""
    return [
        ProblemEntry(
            name="beam",
            build=beam,
            description=(
                "shallow curved beam, Galerkin on sine modes, 1:2 internal resonance "
                "(paper eq. system 2)"
            ),
            parameters=attrs.asdict(BeamParameters()),
            outputs=OUTPUTS,
            figure=("Omega", f"amp.{OUTPUTS[0]}"),
        )
    ]


@contcore.hookimpl
def contcore_register_recipes():
    """The paper's analyses of the curved beam (Sect. 4): O(3), Omega in [39.2, 39.7]."""
    from contcore_recipes.registry import ProblemDefaults, recipe_entries

    return recipe_entries(ProblemDefaults(
        problem="beam", build=beam, parameters=attrs.asdict(BeamParameters()),
        master=(0, 1), resonance=(1, 2), order=3, omega_range=(39.2, 39.7), outputs=("q1", "q2"), at=OMEGA_E,
    ))
