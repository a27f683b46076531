r"""The Floquet stability and codimension-one bifurcation tests of a periodic orbit, for every method.

A periodic orbit's nontrivial Floquet multipliers ``mu_i`` (the eigenvalues of the monodromy
matrix, the trivial multiplier 1 of an autonomous orbit removed) decide its stability and its
codimension-one bifurcations (Kuznetsov, *Elements of Applied Bifurcation Theory*, Sect. 5.4;
Dankowicz & Schilder 2013, Sect. 18): a multiplier through ``-1`` is a period doubling (PD),
through ``+1`` a fold or branch point (SN), a complex pair through the unit circle a
Neimark-Sacker point (NS).  How the multipliers are computed depends on the method
(collocation's product-free pencil, the monodromy of a shooting run, Ritz values of a
matrix-free monodromy, Hill's exponents of harmonic balance); what is done with them does not,
and lives here, once:

* :func:`bifurcation_tests`: smooth test functions whose zeros are PD, SN and NS;
* :func:`crossing_tests` and :func:`on_circle`: the same events from a partial spectrum (the
  dominant multipliers of a matrix-free monodromy);
* :func:`is_neimark_sacker`: tells an NS point from a neutral saddle (both zeros of ``NS``);
* :func:`count_unstable`: the column ``n_unstable``;
* :class:`CycleStability`: one point's multipliers, instability count and extra columns, as
  the kernel's :class:`~contcore.problem.TestResult` and as the classification of a located
  event (:class:`contcore_model.periodic_orbit_method.PeriodicOrbitMethod` wires it into a
  problem).
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly_complex
from contcore.problem import TestResult

#: The events of the cycle test, in the order of its values.
CYCLE_EVENTS = ("PD", "SN", "NS")


def bifurcation_tests(mu: np.ndarray) -> dict:
    """Smooth test functions whose zeros are the codimension-one bifurcations of cycles.

    With the scaling ``s(z) = 1 + |z|`` (positive, so it changes neither the sign nor the
    zeros, but keeps the products bounded for strongly stable or unstable spectra):

    * ``PD = Re prod_i (mu_i + 1) / s(mu_i)``: a multiplier through -1;
    * ``SN = Re prod_i (mu_i - 1) / s(mu_i)``: a multiplier through +1 (fold or branch point);
    * ``NS = Re prod_{i<j} (mu_i mu_j - 1) / s(mu_i mu_j)``: a pair with product 1, i.e. a
      complex pair on the unit circle (Neimark-Sacker) or a real neutral saddle.

    These are COCO's ``po`` tests (Dankowicz & Schilder 2013, Sect. 18) with the scaling added;
    a multiplier beyond the floating-point range contributes its limit ``mu / |mu|``.
    """
    mu = np.asarray(mu, complex)
    pd = np.real(np.prod(_scaled(mu, 1.0)))
    sn = np.real(np.prod(_scaled(mu, -1.0)))
    i, j = np.triu_indices(mu.size, k=1)
    with np.errstate(over="ignore", invalid="ignore"):
        pairs = mu[i] * mu[j]
    ns = np.real(np.prod(_scaled(pairs, -1.0, np.angle(mu[i]) + np.angle(mu[j]))))
    return {"PD": float(pd), "SN": float(sn), "NS": float(ns)}


#: A partial spectrum's event is kept where a multiplier of its kind has ``|log |mu|| / (2 pi)``
#: below this (harmonic balance's ``ON_AXIS_TOL`` for ``|Re lambda| / Omega``, the same quantity).
ON_CIRCLE_TOL = 1e-5


def multiplier_kinds(mu: np.ndarray, imag_tol: float = 1e-6) -> np.ndarray:
    """``"SN"`` (real positive), ``"PD"`` (real negative) or ``"NS"`` (complex) for each multiplier."""
    mu = np.asarray(mu, complex)
    real = np.abs(mu.imag) <= imag_tol * np.abs(mu)
    kinds = np.full(mu.shape, "NS", dtype=object)
    kinds[real & (mu.real > 0)] = "SN"
    kinds[real & (mu.real < 0)] = "PD"
    return kinds


def crossing_tests(mu: np.ndarray) -> dict:
    r"""Test values ``{PD, SN, NS}`` of a partial spectrum closed under conjugation (the
    dominant multipliers, a complex pair at the cut kept whole):

    * ``PD = Re prod_i (1 + mu_i) / s(mu_i)``;
    * ``SN = Re prod_i (1 - mu_i) / s(mu_i)``;
    * ``NS = Re prod_{i<j} (1 - mu_i mu_j) / s(mu_i mu_j)``,

    i.e. :func:`bifurcation_tests` times ``(-1)^m`` (SN) and ``(-1)^{m (m - 1) / 2}`` (NS) for
    ``m`` multipliers: the same zeros, smooth where a complex pair turns real, and every
    factor of a multiplier inside the circle at the cut is positive (``1 - mu > 0`` for a real
    one, ``|1 - mu|^2`` for a pair, ``1 - |mu|^2`` in NS), so that a multiplier entering or
    leaving the computed set changes no sign.  The plain products do change sign then (a real
    ``mu - 1 < 0``, a pair's ``|mu|^2 - 1 < 0``): on the shell by shooting (issue 19) the
    membership of the 12 dominant multipliers changed along the saddle branch, and they
    reported an SN at 146.85 and an NS at 145.79 with no multiplier near the circle.  What is
    left: a real multiplier at the cut whose product with an unstable real one exceeds 1 (a
    neutral saddle across the cut) flips NS; :func:`on_circle` discards such an event.
    """
    mu = np.asarray(mu, complex)
    m = mu.size
    tests = bifurcation_tests(mu)
    return {"PD": tests["PD"], "SN": (-1.0) ** m * tests["SN"], "NS": (-1.0) ** (m * (m - 1) // 2) * tests["NS"]}


def on_circle(mu: np.ndarray, event: str, tol: float = ON_CIRCLE_TOL, imag_tol: float = 1e-6) -> bool:
    """Whether a multiplier of the kind ``event`` (:func:`multiplier_kinds`) lies within ``tol``
    of the unit circle (in ``|log |mu|| / (2 pi)``): a crossing, not a neutral saddle (an NS
    zero of two real multipliers) or a sign change across the cut of a partial spectrum."""
    mu = np.asarray(mu, complex)
    near = np.abs(np.log(np.abs(mu))) / (2 * np.pi) <= tol
    return bool(np.any(near & (multiplier_kinds(mu, imag_tol) == event)))


def _scaled(z: np.ndarray, shift: float, phase: np.ndarray | None = None) -> np.ndarray:
    """``(z + shift) / (1 + |z|)``, with its limit ``e^{i phase}`` where ``|z|`` overflowed
    (``phase`` defaults to the argument of ``z``)."""
    phase = np.angle(z) if phase is None else phase
    huge = np.isinf(z)
    with np.errstate(invalid="ignore"):
        out = (z + shift) / (1.0 + np.abs(z))
    out[huge] = np.exp(1j * phase[huge])
    return out


def is_neimark_sacker(mu: np.ndarray, imag_tol: float = 1e-6) -> bool:
    """True if the pair closest to product 1 is a complex pair on the unit circle.

    Tells a Neimark-Sacker point from a neutral saddle (two real multipliers with product 1),
    both zeros of the ``NS`` test.
    """
    mu = np.asarray(mu, complex)
    complex_mu = mu[np.abs(mu.imag) > imag_tol * np.maximum(1.0, np.abs(mu))]
    if complex_mu.size == 0:
        return False
    on_circle = np.min(np.abs(np.abs(complex_mu) ** 2 - 1.0))
    real_mu = np.real(mu[np.abs(mu.imag) <= imag_tol * np.maximum(1.0, np.abs(mu))])
    i, j = np.triu_indices(real_mu.size, k=1)
    saddle = np.min(np.abs(real_mu[i] * real_mu[j] - 1.0)) if i.size else np.inf
    return bool(on_circle <= saddle)


def count_unstable(mu: np.ndarray, tol: float = 1e-6) -> int:
    """Number of multipliers with ``|mu| > 1 + tol`` (NaN entries, unknown ones, do not count)."""
    return int(np.sum(np.abs(np.asarray(mu, complex)) > 1.0 + tol))


@frozen(kw_only=True, eq=False)
class CycleStability:
    """The Floquet stability of one periodic orbit, as its method computed it.

    Parameters
    ----------
    multipliers : (k,) complex array
        The nontrivial multipliers (``inf`` beyond the floating-point range; NaN padding
        where a method computed only some of them).
    n_unstable : int
        Multipliers outside the unit circle (:func:`count_unstable`, or the method's own
        count where it is more robust, e.g. from log-moduli).
    reliable : bool
        Whether the multipliers are accurate enough to decide PD/SN/NS: if not, the test
        values are NaN (the kernel locates no event across them) and a located event is
        discarded.
    tests : dict or None
        ``{"PD", "SN", "NS"}`` test values where the method does not use
        :func:`bifurcation_tests` of ``multipliers`` (e.g. a partial spectrum's crossing
        tests); default those of ``multipliers``.
    columns : dict
        The method's own columns, recorded after ``n_unstable`` and ``multipliers``.
    extra_values : tuple of float
        Values of the method's further events, after PD, SN, NS (e.g. collocation's ``Tinf``).
    """

    multipliers: np.ndarray = field(converter=readonly_complex)
    n_unstable: int
    reliable: bool = True
    tests: dict | None = None
    columns: dict = field(factory=dict)
    extra_values: tuple = ()

    @classmethod
    def of(cls, mu, unstable_tol: float = 1e-6, **options) -> "CycleStability":
        """From the multipliers alone, counting ``|mu| > 1 + unstable_tol`` as unstable."""
        return cls(multipliers=mu, n_unstable=count_unstable(mu, unstable_tol), **options)

    def values(self) -> np.ndarray:
        """``[PD, SN, NS, *extra_values]``, the first three NaN if not :attr:`reliable`."""
        if not self.reliable:
            cycle = [np.nan, np.nan, np.nan]
        else:
            tests = bifurcation_tests(self.multipliers) if self.tests is None else self.tests
            cycle = [tests[event] for event in CYCLE_EVENTS]
        return np.array(cycle + list(self.extra_values))

    def result(self) -> TestResult:
        """The kernel's test result: :meth:`values`, then the columns ``n_unstable``,
        ``multipliers`` and the method's own."""
        return TestResult(values=self.values(), columns={"n_unstable": self.n_unstable,
                                                         "multipliers": self.multipliers, **self.columns})

    def classify(self, event: str) -> str | None:
        """A located cycle event as it is: ``None`` if the multipliers are not reliable here,
        or if an ``NS`` zero is a neutral saddle (:func:`is_neimark_sacker`)."""
        if event in CYCLE_EVENTS and not self.reliable:
            return None
        if event == "NS":
            return "NS" if is_neimark_sacker(self.multipliers) else None
        return event
