"""contcore_po: periodic orbits by collocation, Floquet multipliers, PD/SN/NS/Tinf, switching.

Build a problem with :func:`periodic_orbit` (autonomous or forced), :func:`forced_periodic_orbit`,
or a branch switch (:func:`cycles_from_hopf`, :func:`doubled_cycles`,
:func:`cycles_from_branch_point`), then continue it with the kernel
(``contcore.atlas.Continuation``).
"""

from contcore_po.floquet import FloquetMultipliers, bifurcation_tests, floquet_multipliers, monodromy
from contcore_po.periodic_orbit import (
    PERIOD,
    OrbitSpec,
    forced_periodic_orbit,
    multipliers_at,
    orbit_problem,
    periodic_orbit,
    periodic_orbit_at,
    segment_of,
)
from contcore_po.codim2 import cycle_fold_curve, fixed_period_family, ns_curve, pd_curve
from contcore_po.switching import BranchStart, cycles_from_branch_point, cycles_from_hopf, doubled_cycles

__all__ = [
    "PERIOD",
    "BranchStart",
    "FloquetMultipliers",
    "OrbitSpec",
    "bifurcation_tests",
    "cycle_fold_curve",
    "cycles_from_branch_point",
    "cycles_from_hopf",
    "doubled_cycles",
    "fixed_period_family",
    "floquet_multipliers",
    "forced_periodic_orbit",
    "monodromy",
    "multipliers_at",
    "ns_curve",
    "orbit_problem",
    "pd_curve",
    "periodic_orbit",
    "periodic_orbit_at",
    "segment_of",
]
