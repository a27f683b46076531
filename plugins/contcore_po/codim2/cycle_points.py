r"""Codimension-two points on fold (LPC), period-doubling (PD) and Neimark-Sacker (NS) curves of cycles.

Along a curve the critical multipliers (``+1`` on an LPC curve, ``-1`` on a PD curve,
``e^{+- i theta}`` on an NS curve) are removed from the nontrivial Floquet multipliers
(:func:`remaining_multipliers`); the codimension-one tests of
:func:`contcore_model.cycle_stability.bifurcation_tests` on the rest vanish where a second multiplier
reaches the unit circle, and the normal-form coefficient of the curve's own bifurcation
(:mod:`contcore_po.codim2.cycle_normal_forms`) vanishes where it degenerates:

============  ==============================================  ==============================
curve         multipliers of the rest                         coefficient
============  ==============================================  ==============================
LPC           ``R1`` (+1: 1:1 resonance), ``LPPD`` (-1),      ``CPC`` (``b = 0``, cusp of
              ``LPNS`` (pair on the circle)                   cycles)
PD            ``LPPD`` (+1), ``R2`` (-1: 1:2 resonance),      ``GPD`` (``c = 0``, generalized
              ``PDNS`` (pair on the circle)                   period doubling)
NS            ``LPNS`` (+1), ``PDNS`` (-1), ``NSNS``          ``CH`` (``d = 0``, Chenciner)
              (second pair on the circle)
============  ==============================================  ==============================

(the NS curve's own resonances ``R1`` .. ``R4`` are zeros of ``theta - 2 pi / q``,
:mod:`contcore_po.codim2.ns_curve`).  MATCONT's LPC, PD and NS continuers detect the same
points by other test functions.  A zero of the pair test is a pair on the unit circle or a
real neutral saddle (``mu_1 mu_2 = 1``); the located point is kept only if it is the former.
While the multipliers are unreliable (:func:`contcore_po.periodic_orbit.multiplier_error`
above ``trivial_tol``) the multiplier tests are NaN, which the kernel skips; so is the
coefficient where the critical multiplier is not simple (at a strong resonance).

The rest's tests use the scaled products of :func:`~contcore_model.cycle_stability.bifurcation_tests`;
the normal-form coefficient needs one sparse factorisation of the cycle's variational
problem per point (:class:`~contcore_po.codim2.poincare_map.PoincareMap`).
"""

from __future__ import annotations

import numpy as np

from contcore.errors import ProblemSpecError
from contcore_po.collocation.segment import CollocationSegment
from contcore_model.cycle_stability import bifurcation_tests, is_neimark_sacker
from contcore_po.codim2.cycle_normal_forms import (flip_coefficient, fold_coefficient,
                                                   neimark_sacker_coefficient)
from contcore_po.codim2.poincare_map import PoincareMap

#: the events of each curve, in the order of :func:`point_tests`' values
EVENTS = {
    "LPC": ("R1", "LPPD", "LPNS", "CPC"),
    "PD": ("LPPD", "R2", "PDNS", "GPD"),
    "NS": ("LPNS", "PDNS", "NSNS", "CH"),
}
#: the normal-form coefficient column of each curve
COEFFICIENT = {"LPC": "lpc.b", "PD": "pd.c", "NS": "ns.d"}
#: events that are zeros of the pair test (neutral saddles are discarded)
PAIR_EVENTS = ("LPNS", "PDNS", "NSNS")


def remaining_multipliers(mu: np.ndarray, curve: str, theta: float = 0.0) -> np.ndarray:
    """The multipliers ``mu`` less the curve's critical ones (one at ``+-1``, or the pair ``e^{+- i theta}``)."""
    mu = np.asarray(mu, complex)
    targets = {"LPC": [1.0], "PD": [-1.0], "NS": [np.exp(1j * theta), np.exp(-1j * theta)]}[curve]
    keep = np.ones(mu.size, bool)
    for target in targets:
        candidates = np.flatnonzero(keep)
        if candidates.size == 0:
            break
        keep[candidates[np.argmin(np.abs(mu[candidates] - target))]] = False
    return mu[keep]


def normal_form_coefficient(segment: CollocationSegment, v: np.ndarray, curve: str,
                            orientation: np.ndarray | None = None, theta: float | None = None) -> float:
    """``b`` (LPC), ``c`` (PD) or ``d`` (NS) at the cycle ``v`` (``orientation``: LPC only;
    ``theta``: NS only)."""
    jets = PoincareMap.at(segment, v)
    if curve == "LPC":
        return fold_coefficient(jets, orientation)
    if curve == "PD":
        return flip_coefficient(jets)
    return neimark_sacker_coefficient(jets, theta)


def point_tests(segment: CollocationSegment, v: np.ndarray, mu: np.ndarray, curve: str, *,
                reliable: bool, orientation: np.ndarray | None = None, theta: float = 0.0):
    """``(values, columns)``: the four test values of ``EVENTS[curve]`` and the coefficient column.

    ``orientation`` (LPC curves): a state-space vector against which the fold's eigenvector
    is oriented, so that ``b`` is continuous along the curve (the eigenfunction carried by
    the curve at ``tau = 0``).
    """
    tests = bifurcation_tests(remaining_multipliers(mu, curve, theta))
    values = [tests[k] for k in ("SN", "PD", "NS")] if reliable else [np.nan] * 3
    try:
        coefficient = normal_form_coefficient(segment, v, curve, orientation,
                                              theta if curve == "NS" else None)
    except ProblemSpecError:
        # the critical multiplier is not simple (at R1 / R2 the pair meets another one):
        # no normal form there, and no zero to locate
        coefficient = np.nan
    values.append(coefficient)
    return values, {COEFFICIENT[curve]: coefficient}


def classify_point(mu: np.ndarray, curve: str, event: str, theta: float = 0.0) -> str | None:
    """Keep a located pair event only where the pair is on the unit circle (not a neutral saddle)."""
    if event in PAIR_EVENTS and not is_neimark_sacker(remaining_multipliers(mu, curve, theta)):
        return None
    return event
