"""contcore_dynamics: time integration, Poincare sections, spectra, Lyapunov exponents,
attractor bifurcation diagrams, shooting for forced periodic orbits, and batch executors.

The numerics of large finite-element models live here too, for any ``MechanicalSystem``: the
replayable period map (:mod:`~contcore_dynamics.period_map`), matrix-free Newton-Krylov
shooting (:mod:`~contcore_dynamics.krylov_shooting`) and its continuation
(:mod:`~contcore_dynamics.krylov_shooting_continuation`), and the stroboscopic torus
reference (:mod:`~contcore_dynamics.torus_reference`).

Importing the package imports no optional dependency: dask is loaded only when a
:class:`~contcore_dynamics.executors.DaskExecutor` is created.
"""

from contcore_dynamics.attractor_diagram import (
    AttractorBranch,
    AttractorDiagram,
    AttractorSample,
    attractor_diagram,
)
from contcore_dynamics.classification import Evidence, SteadyStateClass, classify_steady_state
from contcore_dynamics.discrete_map import DiscreteMap
from contcore_dynamics.executors import (
    DaskExecutor,
    SerialExecutor,
    dask_executor,
    process_pool,
    run_batch,
)
from contcore_dynamics.first_order import first_order_field
from contcore_dynamics.implicit_schemes import ImplicitScheme, generalized_alpha, newmark
from contcore_dynamics.krylov_shooting import KrylovOrbit, shoot_krylov
from contcore_dynamics.krylov_shooting_continuation import ShootingModel, krylov_shooting_problem
from contcore_dynamics.lyapunov import LyapunovEstimate, lyapunov_spectrum, map_lyapunov_spectrum
from contcore_dynamics.observables import Observable
from contcore_dynamics.ode_integration import forcing_period, integrate
from contcore_dynamics.poincare import (
    SectionPoints,
    event_section,
    stroboscopic_section,
    stroboscopic_section_mechanical,
)
from contcore_dynamics.shooting import OdeShooting, PeriodicOrbit, StructuralShooting, shoot
from contcore_dynamics.shooting_continuation import ShootingOrbits, shooting_problem
from contcore_dynamics.spectrum import PowerSpectrum, power_spectral_density
from contcore_dynamics.structural_integration import (
    DiscreteFlow,
    NewtonSettings,
    integrate_mechanical,
    integrate_with_sensitivities,
)
from contcore_dynamics.trajectory import Trajectory

__all__ = [
    "AttractorBranch", "AttractorDiagram", "AttractorSample", "DaskExecutor", "DiscreteFlow",
    "DiscreteMap", "Evidence", "ImplicitScheme", "KrylovOrbit", "LyapunovEstimate", "NewtonSettings",
    "Observable", "OdeShooting", "PeriodicOrbit", "PowerSpectrum", "SectionPoints",
    "SerialExecutor", "ShootingModel", "ShootingOrbits", "SteadyStateClass", "StructuralShooting",
    "Trajectory", "attractor_diagram", "classify_steady_state", "dask_executor", "event_section",
    "first_order_field", "forcing_period", "generalized_alpha", "integrate",
    "integrate_mechanical", "integrate_with_sensitivities", "krylov_shooting_problem",
    "lyapunov_spectrum", "map_lyapunov_spectrum", "newmark", "power_spectral_density",
    "process_pool", "run_batch", "shoot", "shoot_krylov",
    "shooting_problem", "stroboscopic_section", "stroboscopic_section_mechanical",
]
