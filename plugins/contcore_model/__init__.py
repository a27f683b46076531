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
    "ProblemDefaults": "contcore_model.problem_defaults",
}

__all__ = ["HarmonicForcing", "MechanicalSystem", "PolynomialTensor", "ProblemDefaults", "VectorField"]

__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
