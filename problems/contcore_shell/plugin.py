"""Registration of the shallow-shell problem with contcore's plugin manager."""

from __future__ import annotations

import attrs

import contcore
from contcore.registry import ProblemEntry
from contcore_shell.shell_model import OUTPUT_POINTS, ShellParameters, shell


@contcore.hookimpl
def contcore_register_problems():
    """The 1320-DOF finite-element shallow shell with 1:2 internal resonance (paper Sect. 5)."""
    return [
        ProblemEntry(
            name="shell",
            build=shell,
            description="FE shallow shell, 400 flat facets, 1320 DOF, 1:2 internal resonance (paper Sect. 5)",
            parameters=attrs.asdict(ShellParameters()),
            outputs=tuple(OUTPUT_POINTS),
        )
    ]
