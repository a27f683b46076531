"""contcore_model: the model layer shared by every plugin and problem package.

The definitions a continuation is *about*, independent of how it is discretised or reduced:

``VectorField``
    ``x' = f(x, p)`` or ``x' = f(t, x, p)`` with optional analytic Jacobians, vectorised over
    states (:mod:`contcore_model.vector_field`); equilibria, collocation, shooting and harmonic
    balance all continue one.
``MechanicalSystem``, ``PolynomialTensor``, ``HarmonicForcing``
    ``M x'' + C x' + K x + f(x, x') = eps (a_c cos Omega t + a_s sin Omega t)``, the paper's
    eq. (eom-second-full) (:mod:`contcore_model.mechanical_system`); the SSM reduction, the
    integrators and harmonic balance take one.  ``system.first_order_field()`` is the same
    system as a forced ``VectorField`` (:mod:`contcore_model.first_order_field`).
``PeriodicOrbitMethod``, ``CycleStability``, ``bifurcation_tests``, ``is_neimark_sacker``
    The interface every periodic-orbit method (collocation, shooting, matrix-free shooting,
    harmonic balance) implements, with its one Floquet test
    (:mod:`contcore_model.periodic_orbit_method`, :mod:`contcore_model.cycle_stability`).
``HopfData``, ``hopf_data``
    frequency and critical eigenvector of ``f_x`` at a Hopf point (:mod:`contcore_model.hopf`):
    where equilibria hand over to the cycles born there.
``check_curve_parameters``, :mod:`contcore_model.directional_derivatives`
    the two parameters of a codimension-two curve checked against a field's, and second and
    third derivatives of a field along directions by central differences: shared by the
    equilibrium and the periodic-orbit toolboxes' codimension-two curves and normal forms.
``ProblemDefaults``
    what a problem fixes for its analyses (master modes, resonance, window, outputs), declared
    through the hook ``contcore_problem_defaults`` (:mod:`contcore_model.problem_defaults`).

This package imports only the kernel (``contcore``), numpy, scipy and attrs: every plugin may
import it, and it imports no plugin.
"""

from contcore.lazy_exports import lazy_exports

_EXPORTS = {
    "VectorField": "contcore_model.vector_field",
    "MechanicalSystem": "contcore_model.mechanical_system",
    "PolynomialTensor": "contcore_model.mechanical_system",
    "HarmonicForcing": "contcore_model.mechanical_system",
    "PeriodicOrbitMethod": "contcore_model.periodic_orbit_method",
    "CycleStability": "contcore_model.cycle_stability",
    "bifurcation_tests": "contcore_model.cycle_stability",
    "count_unstable": "contcore_model.cycle_stability",
    "is_neimark_sacker": "contcore_model.cycle_stability",
    "ProblemDefaults": "contcore_model.problem_defaults",
    "HopfData": "contcore_model.hopf",
    "hopf_data": "contcore_model.hopf",
    "check_curve_parameters": "contcore_model.vector_field",
}

__all__ = ["CycleStability", "HarmonicForcing", "HopfData", "MechanicalSystem", "PeriodicOrbitMethod",
           "PolynomialTensor", "ProblemDefaults", "VectorField", "bifurcation_tests", "check_curve_parameters",
           "count_unstable", "hopf_data", "is_neimark_sacker"]

__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
