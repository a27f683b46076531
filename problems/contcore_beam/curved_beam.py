r"""The shallow curved beam as a forced mechanical system (paper Sect. 4, eq. system 2).

Galerkin projection of the dimensionless beam equation (paper eq. dimensionless system) on
``n`` sine modes gives

.. math::

    \ddot q + 2\bar\mu \dot q + (K + H) q
    + \kappa\left[(d^T q) B q + \tfrac12 (q^T B q) d + \tfrac12 (q^T B q) B q\right]
    = \epsilon f \cos \Omega \tau ,

with the closed-form integrals of :mod:`contcore_beam.galerkin`. The paper writes the
bracket for ``kappa = 1``; ``kappa`` multiplies the whole axial-stretching force, so it
multiplies the nonlinear terms as well as ``H``.
"""

from __future__ import annotations

from collections import defaultdict

import attrs
import numpy as np
from attrs import field, frozen

from contcore_beam import galerkin
from contcore.parameters import integer, real_number, with_overrides
from contcore_model.mechanical_system import HarmonicForcing, MechanicalSystem, PolynomialTensor

OUTPUTS = ("q1", "q2", "w")


@frozen(kw_only=True)
class BeamParameters:
    """Parameters of eq. (system 2), paper defaults (dimensionless, paper eq. overL).

    Parameters
    ----------
    n : int
        Number of sine modes (>= 2, so that the antisymmetric mode ``q2`` is present).
    mu : float
        Damping ``mu_bar``: ``C = 2 mu I`` (>= 0).
    kappa : float
        Slenderness ``A L^2 / I`` (> 0).
    eps : float
        Forcing amplitude (>= 0).
    F : float
        Point-load magnitude ``F_bar``.
    a0 : float
        Rise of the initial shape ``phi0 = 4 a0 xi (1 - xi)``; the default 14.2365 puts the
        first two linear frequencies in 1:2 resonance (see :func:`contcore_beam.tune_a0`).
    forcing_point : float
        Position ``xi`` of the point load in ``[0, 1]``.
    deflection_point : float
        Position ``xi`` in ``[0, 1]`` of the deflection output ``w``.
    """

    n: int = field(default=5, validator=integer(minimum=2))
    mu: float = field(default=0.01, validator=real_number(minimum=0.0))
    kappa: float = field(default=1.0, validator=real_number(minimum=0.0, strict=True))
    eps: float = field(default=0.01, validator=real_number(minimum=0.0))
    F: float = field(default=5.0, validator=real_number())
    a0: float = field(default=14.2365, validator=real_number())
    forcing_point: float = field(default=0.25, validator=real_number(minimum=0.0, maximum=1.0))
    deflection_point: float = field(default=0.25, validator=real_number(minimum=0.0, maximum=1.0))


def _tensor(n: int, terms: dict) -> PolynomialTensor:
    """A :class:`PolynomialTensor` from ``{(row, sorted cols): coefficient}``, zeros dropped."""
    items = [(key, value) for key, value in terms.items() if value != 0.0]
    return PolynomialTensor(
        n=n,
        rows=[row for (row, _), _ in items],
        cols=[cols for (_, cols), _ in items],
        values=[value for _, value in items],
    )


def nonlinear_tensors(n: int, kappa: float, a0: float) -> tuple[PolynomialTensor, PolynomialTensor]:
    r"""Quadratic and cubic parts of the axial-stretching force.

    With ``B = diag(b)``:

    * quadratic, row ``i``: :math:`\kappa \sum_a (d_a b_i\, q_a q_i + \tfrac12 b_a d_i\, q_a^2)`;
    * cubic, row ``i``: :math:`\tfrac12 \kappa \sum_a b_a b_i\, q_a^2 q_i`.

    Monomials are stored once, with sorted indices (coefficients of equal monomials summed).
    """
    b = galerkin.second_derivative_diagonal(n)
    d = galerkin.curvature_load(n, a0)
    quadratic, cubic = defaultdict(float), defaultdict(float)
    for i in range(n):
        for a in range(n):
            quadratic[(i, tuple(sorted((a, i))))] += kappa * d[a] * b[i]
            quadratic[(i, (a, a))] += 0.5 * kappa * b[a] * d[i]
            cubic[(i, tuple(sorted((a, a, i))))] += 0.5 * kappa * b[a] * b[i]
    return _tensor(n, quadratic), _tensor(n, cubic)


def beam(params: BeamParameters | None = None, **overrides) -> MechanicalSystem:
    """The Galerkin model of the shallow curved beam, eq. (system 2), as a :class:`MechanicalSystem`.

    ``M = I``, ``C = 2 mu I``, stiffness ``K + H``, quadratic and cubic tensors of
    :func:`nonlinear_tensors`, load ``eps f cos(Omega tau)`` with ``f_j = F Phi_j(forcing_point)``.

    Parameters
    ----------
    params : BeamParameters or None
        Parameters; ``None`` for the paper's defaults.
    **overrides
        Individual parameters replacing those of ``params`` (e.g. ``n=7``).

    Returns
    -------
    MechanicalSystem
        With outputs ``q1``, ``q2`` (first two Galerkin coordinates) and ``w`` (the deflection
        ``eta(deflection_point) = sum_j Phi_j(deflection_point) q_j``).
    """
    p = with_overrides(params, BeamParameters, overrides)
    n, kappa, a0 = p.n, float(p.kappa), float(p.a0)
    return MechanicalSystem(
        M=np.eye(n),
        C=2.0 * float(p.mu) * np.eye(n),
        K=galerkin.linear_stiffness(n, kappa, a0),
        nonlinearity=nonlinear_tensors(n, kappa, a0),
        forcing=HarmonicForcing(amplitude_cos=galerkin.point_load(n, float(p.F), float(p.forcing_point))),
        eps=float(p.eps),
        outputs={"q1": 0, "q2": 1, "w": galerkin.mode_shapes(n, float(p.deflection_point))},
        name="beam",
        parameters=attrs.asdict(p),
    )
