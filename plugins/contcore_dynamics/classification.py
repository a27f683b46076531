r"""What kind of steady state a simulation settled on, with the evidence and a confidence.

Tests, each recorded as an :class:`Evidence`:

* ``state spread`` (if a trajectory is given): the attractor is an equilibrium when the
  states after the transient vary by less than ``rtol`` of their size;
* ``return distance``: the smallest ``k <= max_period`` with ``|P_{j+k} - P_j| <= rtol * scale``
  for all section points ``P_j`` gives a periodic attractor of period multiple ``k``
  (``k`` forcing periods for the stroboscopic map; ``k`` maxima per cycle for an extremum
  section, the paper's period-``k`` limit cycles);
* ``maximum Lyapunov exponent`` (if given): chaotic when ``lambda - 3 s > exponent_tol``
  with ``s`` the spread of its running estimate over the last half of the run, otherwise
  regular;
* ``peak power fraction`` of the PSD of the section sequence: isolated peaks (``>=
  peak_fraction``) for regular attractors, broadband below; it abstains (``inconclusive``)
  when the sequence is too short for its peak bands to cover less than 20% of the bins.

An aperiodic section is called quasi-periodic or chaotic by the majority of the last two
tests (a tie goes to the exponent); ``confidence`` is the fraction of the available tests that agree with the verdict.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore_dynamics.spectrum import power_spectral_density

KINDS = ("equilibrium", "periodic", "quasi-periodic", "chaotic")

#: The spectral test abstains when its peak bands cover more of the bins than this.
MAX_BAND_FRACTION = 0.2


@frozen(kw_only=True)
class Evidence:
    """One test of the classifier.

    Parameters
    ----------
    test : str
        What was measured.
    value : float
        The measurement.
    threshold : float
        The value it was compared with.
    supports : str
        The kind this measurement points to.
    """

    test: str
    value: float
    threshold: float
    supports: str


@frozen(kw_only=True)
class SteadyStateClass:
    """The verdict of :func:`classify_steady_state`.

    Parameters
    ----------
    kind : str
        One of ``equilibrium``, ``periodic``, ``quasi-periodic``, ``chaotic``.
    period_multiple : int or None
        For ``periodic``: the number of section points per period.
    confidence : float
        Fraction of the available tests that support ``kind`` (in ``[0, 1]``).
    evidence : tuple of Evidence
        Every test made.
    """

    kind: str
    period_multiple: int | None
    confidence: float
    evidence: tuple = field(converter=tuple)


def _as_points(section, coordinates) -> np.ndarray:
    if coordinates not in ("states", "values"):
        raise ProblemSpecError(f"`coordinates` = {coordinates!r} must be 'states' or 'values'")
    if hasattr(section, "states"):
        section = section.states.T if coordinates == "states" else section.values
    points = np.asarray(section, float)
    return points[:, None] if points.ndim == 1 else points


def _return_multiple(points, tol, max_period):
    """Smallest ``k`` with every ``|P_{j+k} - P_j| <= tol``, and the distances tried."""
    distances = []
    for k in range(1, min(max_period, len(points) - 1) + 1):
        d = float(np.max(np.abs(points[k:] - points[:-k])))
        distances.append(d)
        if d <= tol:
            return k, distances
    return None, distances


def classify_steady_state(
    section, *, trajectory=None, exponent=None, spectrum=None, rtol: float = 1e-5,
    max_period: int = 32, exponent_tol: float = 0.0, peak_fraction: float = 0.99,
    coordinates: str = "states",
) -> SteadyStateClass:
    """Classify the attractor behind a sequence of section points.

    Parameters
    ----------
    section : SectionPoints or (m,) / (m, d) array
        Section points in time order (at least ``2 max_period`` are advisable).
    trajectory : Trajectory or (dim, m) array or None
        States after the transient, for the equilibrium test.
    exponent : LyapunovEstimate or float or None
        The maximum Lyapunov exponent (an estimate brings its own spread).
    spectrum : PowerSpectrum or None
        PSD of the section sequence (default: computed from its first coordinate).
    rtol : float
        Relative tolerance of the equilibrium and return tests (to the points' size).
    max_period : int
        Largest period multiple looked for.
    exponent_tol : float
        Exponents up to this (plus three spreads) count as zero.
    peak_fraction : float
        Peak power fraction separating isolated peaks from broadband spectra. Measured on
        4096-point stroboscopic sequences: tori 0.9999+; the weakly chaotic two-DOF ROM
        attractor at Omega = 1.0027 (exponent 0.001) 0.956; Henon 0.37; Lorenz 0.23.
    coordinates : str
        For :class:`SectionPoints`: compare the full ``states`` or only the observable
        ``values`` (use ``values`` for polar states whose angles wind).
    """
    evidence = []
    if trajectory is not None:
        states = np.asarray(getattr(trajectory, "state", trajectory), float)
        size = max(float(np.max(np.abs(states))), np.finfo(float).tiny)
        spread = float(np.max(np.ptp(states, axis=1))) / size
        verdict = "equilibrium" if spread <= rtol else "not an equilibrium"
        evidence.append(Evidence(test="state spread", value=spread, threshold=rtol, supports=verdict))
        if spread <= rtol:
            return SteadyStateClass(kind="equilibrium", period_multiple=None, confidence=1.0,
                                    evidence=evidence)
    points = _as_points(section, coordinates)
    if len(points) < 3:
        raise ProblemSpecError(
            f"`section` has {len(points)} points; classification needs at least 3 (integrate "
            "longer, or pass `trajectory` to recognise an equilibrium)"
        )
    scale = max(float(np.max(np.abs(points))), np.finfo(float).tiny)
    multiple, distances = _return_multiple(points, rtol * scale, max_period)
    evidence.append(Evidence(test="return distance", value=min(distances) / scale, threshold=rtol,
                             supports="periodic" if multiple else "aperiodic"))
    regular = []
    if exponent is not None:
        value = float(getattr(exponent, "maximum", exponent))
        margin = 3 * exponent.spread() if hasattr(exponent, "spread") else 0.0
        chaotic = value - margin > exponent_tol
        evidence.append(Evidence(test="maximum Lyapunov exponent", value=value,
                                 threshold=exponent_tol + margin,
                                 supports="chaotic" if chaotic else "regular"))
        regular.append(not chaotic)
    if spectrum is None and len(points) >= 8:
        spectrum = power_spectral_density(points[:, 0])
    if spectrum is not None:
        fraction = spectrum.peak_power_fraction()
        if spectrum.peak_band_fraction() > MAX_BAND_FRACTION:
            evidence.append(Evidence(test="peak power fraction", value=fraction,
                                     threshold=peak_fraction, supports="inconclusive"))
        else:
            peaked = fraction >= peak_fraction
            evidence.append(Evidence(test="peak power fraction", value=fraction,
                                     threshold=peak_fraction,
                                     supports="regular" if peaked else "chaotic"))
            regular.append(peaked)
    if multiple:
        agree = 1 + sum(regular)
        return SteadyStateClass(kind="periodic", period_multiple=multiple,
                                confidence=agree / (1 + len(regular)), evidence=evidence)
    if not regular:
        return SteadyStateClass(kind="quasi-periodic", period_multiple=None, confidence=0.0,
                                evidence=evidence)
    votes = sum(regular)
    if 2 * votes == len(regular):
        # a tie: the Lyapunov exponent (first vote, when given) decides
        kind = "quasi-periodic" if regular[0] else "chaotic"
    else:
        kind = "quasi-periodic" if 2 * votes > len(regular) else "chaotic"
    agree = votes if kind == "quasi-periodic" else len(regular) - votes
    # the aperiodic return test supports both quasi-periodic and chaotic verdicts
    return SteadyStateClass(kind=kind, period_multiple=None,
                            confidence=(agree + 1) / (len(regular) + 1), evidence=evidence)
