"""contcore_hb: forced periodic orbits of mechanical systems by harmonic balance.

Truncated Fourier series (:mod:`contcore_hb.fourier`), the alternating frequency-time residual
and its sparse Jacobian (:mod:`contcore_hb.balance`; of a forced first-order ``VectorField``:
:mod:`contcore_hb.first_order`), Floquet exponents by Hill's method
(:mod:`contcore_hb.hill`), the continuation problem (:func:`harmonic_balance_orbit`) and the
FRC over ``Omega`` (:func:`frc_po_hb`).  Mathematics: ``spec/harmonic_balance.md``.
"""

from contcore_hb.balance import HarmonicBalance
from contcore_hb.first_order import FieldBalance, first_order_orbit
from contcore_hb.fourier import FourierBasis, alias_free_samples, peak
from contcore_hb.frc import frc_po_hb
from contcore_hb.hill import HillExponents, hill_exponents
from contcore_hb.orbit import BalanceSpec, HarmonicBalanceOrbit, exponents_at, harmonic_balance_orbit, linear_coefficients

__all__ = [
    "BalanceSpec",
    "FieldBalance",
    "FourierBasis",
    "HarmonicBalance",
    "HarmonicBalanceOrbit",
    "HillExponents",
    "alias_free_samples",
    "exponents_at",
    "first_order_orbit",
    "frc_po_hb",
    "harmonic_balance_orbit",
    "hill_exponents",
    "linear_coefficients",
    "peak",
]
