r"""Power spectral density of a sampled signal (scipy.signal) and how peaked it is.

The paper tells quasi-periodic from chaotic attractors by the PSD of the stroboscopic
sequence (Sect. 2, Fig. ``PSD-qusia``): isolated peaks versus significant power over a broad
band. :meth:`PowerSpectrum.peak_power_fraction` turns that into a number: the fraction of
the total power carried by the few strongest peaks.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen
from scipy import signal as sps

from contcore.arrays import readonly_float
from contcore.errors import ProblemSpecError

_METHODS = ("welch", "periodogram")


@frozen(kw_only=True, eq=False)
class PowerSpectrum:
    """One-sided power spectral density.

    Parameters
    ----------
    frequency : (k,) array
        Frequencies in cycles per unit of the sampling (``sample_rate`` samples per unit).
    density : (k,) array
        PSD (signal units squared per frequency unit).
    """

    frequency: np.ndarray = field(converter=readonly_float)
    density: np.ndarray = field(converter=readonly_float)

    def peak_frequencies(self, count: int = 5) -> np.ndarray:
        """The ``count`` local maxima of the density with the highest power, strongest first."""
        peaks, _ = sps.find_peaks(self.density)
        order = np.argsort(-self.density[peaks])
        return self.frequency[peaks[order[:count]]]

    def peak_band_fraction(self, count: int = 10, halfwidth: int = 3) -> float:
        """Fraction of the frequency bins that the bands of :meth:`peak_power_fraction` cover.

        When it is not small the peak power fraction is close to 1 whatever the signal (too
        few bins to tell peaks from a broad band).
        """
        return min(1.0, count * (2 * halfwidth + 1) / self.density.size)

    def peak_power_fraction(self, count: int = 10, halfwidth: int = 3) -> float:
        """Fraction of the power within ``halfwidth`` bins of the ``count`` strongest peaks.

        Close to 1 for a (quasi-)periodic signal (a few harmonics and combination tones);
        clearly smaller for a broadband (chaotic) signal.
        """
        total = float(np.sum(self.density))
        if total == 0.0:
            return 1.0
        peaks, _ = sps.find_peaks(np.concatenate([[-np.inf], self.density, [-np.inf]]))
        peaks = peaks - 1
        strongest = peaks[np.argsort(-self.density[peaks])[:count]]
        mask = np.zeros(self.density.shape, bool)
        for k in strongest:
            mask[max(0, k - halfwidth) : k + halfwidth + 1] = True
        return float(np.sum(self.density[mask]) / total)


def power_spectral_density(
    values, sample_rate: float = 1.0, *, method: str = "welch", nperseg: int | None = None,
    window: str = "hann", detrend: str = "constant",
) -> PowerSpectrum:
    """PSD of an evenly sampled signal.

    Parameters
    ----------
    values : (m,) array
        Samples (e.g. one coordinate of the stroboscopic sequence, ``sample_rate = 1``
        per forcing period).
    sample_rate : float
        Samples per unit of time (or per forcing period).
    method : str
        ``"welch"`` (averaged, smoother) or ``"periodogram"`` (one window, finest resolution).
    nperseg : int or None
        Welch segment length (default ``min(m, 1024)``).
    window, detrend : str
        Passed to scipy.signal.
    """
    values = np.asarray(values, float)
    if values.ndim != 1 or values.size < 8:
        raise ProblemSpecError(
            f"`values` has shape {values.shape}; a PSD needs a 1-D signal of at least 8 samples"
        )
    if method not in _METHODS:
        raise ProblemSpecError(f"`method` = {method!r} must be one of {_METHODS}")
    if not sample_rate > 0:
        raise ProblemSpecError(f"`sample_rate` = {sample_rate} must be > 0")
    if method == "welch":
        freq, dens = sps.welch(values, fs=sample_rate, window=window, detrend=detrend,
                               nperseg=min(values.size, 1024) if nperseg is None else nperseg)
    else:
        freq, dens = sps.periodogram(values, fs=sample_rate, window=window, detrend=detrend)
    return PowerSpectrum(frequency=freq, density=dens)
