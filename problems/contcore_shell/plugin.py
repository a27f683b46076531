"""Registration of the shallow-shell problem and its recipes with contcore's plugin manager."""

from __future__ import annotations

import attrs

import contcore
from contcore.registry import ProblemEntry
from contcore_model import ProblemDefaults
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
            figure=("Omega", f"amp.{tuple(OUTPUT_POINTS)[0]}"),
        )
    ]


@contcore.hookimpl
def contcore_problem_defaults():
    """The paper's analyses of the shell (Sect. 5): SSM O(5) on modes 1-2, Omega in [144, 153].

    ``frc-po`` continues the reduced fixed points (2 SN + 2 HB + 2 SN at eps = 0.03);
    ``frc-qo`` adds the quasi-periodic orbits born at HB1; ``frc-po-full`` traces the full
    model's orbits by Newmark shooting (200 steps per period) continued by the kernel, or with
    ``method=hb`` by harmonic balance in the shell's own setting (``H = 3``, one LU per orbit);
    ``validate`` simulates the FE model by Newmark's average-acceleration rule (an explicit method would need
    steps far below the forcing period to stay stable on its high modes).
    """
    from contcore_shell.full_frc import frc_po_shooting
    from contcore_shell.hb_frc import frc_po_balance

    return [ProblemDefaults(
        problem="shell", build=shell, parameters=attrs.asdict(ShellParameters()),
        master=(0, 1), resonance=(1, 2), order=5, omega_range=(144.0, 153.0),
        outputs=tuple(OUTPUT_POINTS), full_frc=frc_po_shooting, full_hb=frc_po_balance, at=149.4,
        integrator="newmark",
    )]
