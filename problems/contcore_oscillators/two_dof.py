r"""Two coupled oscillators with a 1:2 internal resonance (paper Sect. 3.1, eq. system1).

.. math::

    \ddot x_1 + c_1 \dot x_1 + x_1 + b_1 x_1 x_2 &= \epsilon f_1 \cos \Omega t, \\
    \ddot x_2 + c_2 \dot x_2 + 4 x_2 + b_2 x_1^2 &= \epsilon f_2 \cos \Omega t.

The undamped linear natural frequencies are exactly 1 and 2; with ``c2 = 2 c1`` (the paper's
values) the complex eigenvalues satisfy ``lambda_2 = 2 lambda_1`` exactly as well.
"""

from __future__ import annotations

import attrs
import numpy as np
from attrs import field, frozen

from contcore.parameters import real_number, with_overrides
from contcore_model.mechanical_system import HarmonicForcing, MechanicalSystem, PolynomialTensor

OUTPUTS = ("x1", "x2")


@frozen(kw_only=True)
class TwoDOFParameters:
    """Parameters of eq. (system1), paper defaults (dimensionless).

    Parameters
    ----------
    c1, c2 : float
        Linear viscous damping of the first and second oscillator (>= 0).
    b1, b2 : float
        Quadratic coupling coefficients of ``x1 x2`` (first equation) and ``x1^2`` (second).
    f1, f2 : float
        Forcing shape on the two oscillators.
    eps : float
        Forcing amplitude (>= 0).
    """

    c1: float = field(default=0.005, validator=real_number(minimum=0.0))
    c2: float = field(default=0.01, validator=real_number(minimum=0.0))
    b1: float = field(default=1.0, validator=real_number())
    b2: float = field(default=1.0, validator=real_number())
    f1: float = field(default=1.0, validator=real_number())
    f2: float = field(default=0.0, validator=real_number())
    eps: float = field(default=0.01, validator=real_number(minimum=0.0))


def two_dof(params: TwoDOFParameters | None = None, **overrides) -> MechanicalSystem:
    """The coupled oscillators of eq. (system1) as a :class:`MechanicalSystem`.

    ``M = I``, ``C = diag(c1, c2)``, ``K = diag(1, 4)``; the nonlinearity is the quadratic
    tensor ``f = (b1 x1 x2, b2 x1^2)``; the load is ``eps (f1, f2) cos(Omega t)``.

    Parameters
    ----------
    params : TwoDOFParameters or None
        Parameters; ``None`` for the paper's defaults.
    **overrides
        Individual parameters replacing those of ``params`` (e.g. ``eps=0.03``).

    Returns
    -------
    MechanicalSystem
        With outputs ``x1`` and ``x2`` (the two displacements).
    """
    p = with_overrides(params, TwoDOFParameters, overrides)
    quadratic = PolynomialTensor(
        n=2, rows=[0, 1], cols=[[0, 1], [0, 0]], values=[float(p.b1), float(p.b2)]
    )
    return MechanicalSystem(
        M=np.eye(2),
        C=np.diag([float(p.c1), float(p.c2)]),
        K=np.diag([1.0, 4.0]),
        nonlinearity=(quadratic,),
        forcing=HarmonicForcing(amplitude_cos=[float(p.f1), float(p.f2)]),
        eps=float(p.eps),
        outputs={name: k for k, name in enumerate(OUTPUTS)},
        name="two-dof",
        parameters=attrs.asdict(p),
    )
