"""contcore_po: periodic orbits by collocation, Floquet multipliers, PD/SN/NS/Tinf, switching.

Build a problem with :func:`periodic_orbit` (autonomous or forced), :func:`forced_periodic_orbit`,
or a branch switch (:func:`cycles_from_hopf`, :func:`doubled_cycles`,
:func:`cycles_from_branch_point`), then continue it with the kernel
(``contcore.atlas.Continuation``).
"""

from contcore.lazy_exports import lazy_exports

_EXPORTS = {
    "ns_curve": "contcore_po.codim2",
    "FloquetMultipliers": "contcore_po.floquet",
    "floquet_multipliers": "contcore_po.floquet",
    "monodromy": "contcore_po.floquet",
    "periodic_multipliers": "contcore_po.floquet",
    "PERIOD": "contcore_po.periodic_orbit",
    "OrbitSpec": "contcore_po.periodic_orbit",
    "forced_periodic_orbit": "contcore_po.periodic_orbit",
    "multipliers_at": "contcore_po.periodic_orbit",
    "orbit_problem": "contcore_po.periodic_orbit",
    "periodic_orbit": "contcore_po.periodic_orbit",
    "periodic_orbit_at": "contcore_po.periodic_orbit",
    "segment_of": "contcore_po.periodic_orbit",
    "cycle_fold_curve": "contcore_po.codim2",
    "fixed_period_family": "contcore_po.codim2",
    "pd_curve": "contcore_po.codim2",
    "lpc_curve_from_bautin": "contcore_po.codim2",
    "ns_curve_from_zero_hopf": "contcore_po.codim2",
    "ns_curves_from_hopf_hopf": "contcore_po.codim2",
    "CollocationOrbit": "contcore_po.periodic_orbit",
    "BranchStart": "contcore_po.switching",
    "cycles_from_branch_point": "contcore_po.switching",
    "cycles_from_hopf": "contcore_po.switching",
    "doubled_cycles": "contcore_po.switching",
}

__all__ = [
    "PERIOD",
    "BranchStart",
    "CollocationOrbit",
    "FloquetMultipliers",
    "OrbitSpec",
    "cycle_fold_curve",
    "cycles_from_branch_point",
    "cycles_from_hopf",
    "doubled_cycles",
    "fixed_period_family",
    "floquet_multipliers",
    "forced_periodic_orbit",
    "lpc_curve_from_bautin",
    "monodromy",
    "multipliers_at",
    "ns_curve",
    "ns_curve_from_zero_hopf",
    "ns_curves_from_hopf_hopf",
    "orbit_problem",
    "pd_curve",
    "periodic_multipliers",
    "periodic_orbit",
    "periodic_orbit_at",
    "segment_of",
]

__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
