"""contcore_ssm: spectral-submanifold reduction of forced mechanical systems.

Public API
----------
``MechanicalSystem(M, C, K, nonlinearity=(PolynomialTensor, ...), forcing=HarmonicForcing(...), eps, outputs)``
    ``M x'' + C x' + K x + f(x, x') = eps (a_c cos Omega t + a_s sin Omega t)``;
    ``system.first_order_field()`` is the full system as a forced ``VectorField``
    (parameters ``("Omega", "eps")``, analytic Jacobians), the independent reference.
``linear_spectrum(system, n_modes=None, method="auto") -> LinearSpectrum``
    Underdamped modes sorted by frequency (dense QZ, proportional-damping shortcut, or sparse
    shift-invert), gauge ``||v|| = 1``, largest displacement entry real positive, ``u^* B v = 1``.
``reduce(system, master, order, resonance=None, *, formulation="second", reltol=0.5, frequency_tol=0.05,
         spectrum=None, spectral_method="auto", use_symmetry=True, forcing_order=0,
         gauge="normal-form") -> ReducedModel``
    The SSM over the master modes with the declared internal resonance ``(m_1, ..., m_M)``
    (``ResonanceError``, a ``ProblemSpecError``, if the spectrum contradicts it), normal-form reduced dynamics, and the
    forced part: leading order (``forcing_order=0``, the paper's) or the terms ``eps q^k`` up to
    ``k = forcing_order <= order - 1`` (:mod:`contcore_ssm.forced_ssm`).  ``gauge="ssmtool"``
    takes SSMTool's (the paper's) minimum-norm solutions at exact resonances, ``"normal-form"``
    the bordered ``u_i^* B W_m = 0`` ones (:mod:`contcore_ssm.homological`).

``ReducedModel`` (frozen):

* ``.polar``, ``.cartesian``: ``VectorField`` s (state ``(rho1, theta1, ...)`` /
  ``(Rez1, Imz1, ...)``, parameters ``("Omega", "eps")``, analytic ``dfdx``/``dfdp``, vectorised);
* ``.eps``, ``.order``, ``.master``, ``.resonance``, ``.spectrum``, ``.master_eigenvalues``,
  ``.modal_force``, ``.base_frequency``, ``.ssm`` (``W_m``, ``R_m``), ``.dynamics`` (``beta``, ``r``);
* ``.resonant_monomials`` (tuple of ``ResonantMonomial``) and ``.resonance_report()``;
* ``.initial_fixed_point(Omega, eps=None, guess=None)``: Cartesian fixed point by Newton;
* ``.periodic_orbit(state, Omega, eps=None, n_samples=128, coordinates="cartesian") -> PeriodicResponse``;
* ``.torus(times, states, Omega, eps=None, period=None, n_phase=128) -> TorusResponse``
  (``.poincare_curve``), ``.poincare_points(states, Omega, eps=None)``,
  ``.trajectory(times, states, Omega, eps=None)`` (a reduced trajectory mapped to the full state);
* ``.amplitude(output, response)``: ``max |x_output|`` over the samples;
  ``.fixed_point_amplitudes(outputs, state, Omega)`` and ``.torus_amplitudes(outputs, times, states, Omega)``
  give the same numbers for many outputs without forming the full state (large models);
* ``.forced_response_coefficient(Omega)``: ``x_0(Omega)``; ``.forcing_order`` and ``.forced``
  (``ForcedSSM``: ``X_{m,+1}``, ``S_{m,+1}``; ``None`` at leading order);
* ``.invariance_residual(radius)``: relative residual of the invariance equation.

Responses carry ``.initial_state`` for full-system simulations.
"""

from contcore_ssm.physical_response import PeriodicResponse, TorusResponse
from contcore_ssm.reduced_model import ReducedModel, reduce
from contcore_ssm.resonance import ResonanceError, ResonantMonomial
from contcore_ssm.spectrum import LinearSpectrum, linear_spectrum

__all__ = [
    "LinearSpectrum",
    "PeriodicResponse",
    "ReducedModel",
    "ResonanceError",
    "ResonantMonomial",
    "TorusResponse",
    "linear_spectrum",
    "reduce",
]
