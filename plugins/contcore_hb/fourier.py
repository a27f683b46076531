r"""The real truncated Fourier basis of harmonic balance and its fast transforms.

A ``2 pi``-periodic vector function of the phase ``tau = Omega t`` is represented by

.. math:: x(\tau) = c_0 + \sum_{k=1}^{H} (c_k \cos k\tau + s_k \sin k\tau),

(spec harmonic_balance.md §1) with the coefficients stacked harmonic-major,
``X = (c_0, c_1, s_1, ..., c_H, s_H)``, an ``(m, n)`` array, ``m = 2 H + 1``.  Samples at the
``N`` equidistant phases ``tau_j = 2 pi j / N`` are obtained by ``numpy.fft.irfft`` and the
coefficients of sampled values by ``numpy.fft.rfft`` (``c_0 = F_0 / N``,
``c_k = 2 Re F_k / N``, ``s_k = -2 Im F_k / N``).  The forward transform is exact for the
retained harmonics of any trigonometric polynomial of degree ``< N - H``: for a polynomial
force of degree ``d`` in ``x`` (degree ``d H``) this holds when ``N >= (d + 1) H + 1``
(no aliasing, :func:`alias_free_samples`).
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly
from contcore.errors import ProblemSpecError


def alias_free_samples(harmonics: int, degree: int) -> int:
    """Smallest ``N`` with exact AFT for a degree-``degree`` polynomial force: ``(d + 1) H + 1``."""
    return (max(int(degree), 1) + 1) * int(harmonics) + 1


def _positive(name):
    def check(instance, attribute, value):
        if int(value) != value or value < 0:
            raise ProblemSpecError(f"FourierBasis: `{name}` must be a non-negative integer, got {value!r}")
    return check


@frozen(kw_only=True, eq=False)
class FourierBasis:
    """``H`` harmonics sampled at ``N`` phases (module docstring).

    Parameters
    ----------
    harmonics : int
        Number ``H`` of harmonics (``H >= 1`` for a forced orbit).
    samples : int
        Number ``N`` of time samples per period; ``N > 2 H``.
    """

    harmonics: int = field(validator=_positive("harmonics"))
    samples: int = field(validator=_positive("samples"))
    synthesis: np.ndarray = field(init=False)
    derivative: np.ndarray = field(init=False)
    analysis: np.ndarray = field(init=False)

    def __attrs_post_init__(self):
        H, N = int(self.harmonics), int(self.samples)
        if H < 1 or N <= 2 * H:
            raise ProblemSpecError(
                f"FourierBasis: need H >= 1 and N > 2 H samples, got H = {H}, N = {N}; "
                "use alias_free_samples(H, degree)"
            )
        tau = 2 * np.pi * np.arange(N) / N
        k = np.arange(1, H + 1)
        E = np.ones((N, 2 * H + 1))
        E[:, 1::2] = np.cos(np.outer(tau, k))
        E[:, 2::2] = np.sin(np.outer(tau, k))
        D = np.zeros((2 * H + 1, 2 * H + 1))
        # d/dtau (c cos k tau + s sin k tau) = k s cos k tau - k c sin k tau
        D[2 * k - 1, 2 * k] = k
        D[2 * k, 2 * k - 1] = -k
        A = E.T * (2.0 / N)
        A[0] = 1.0 / N
        object.__setattr__(self, "synthesis", readonly(E))
        object.__setattr__(self, "derivative", readonly(D))
        object.__setattr__(self, "analysis", readonly(A))

    @property
    def size(self) -> int:
        """Number ``m = 2 H + 1`` of real coefficients per degree of freedom."""
        return 2 * int(self.harmonics) + 1

    @property
    def phases(self) -> np.ndarray:
        """The sample phases ``tau_j = 2 pi j / N``."""
        return 2 * np.pi * np.arange(self.samples) / self.samples

    @property
    def wavenumbers(self) -> np.ndarray:
        """Harmonic number of each coefficient row: ``(0, 1, 1, 2, 2, ..., H, H)``."""
        return np.concatenate([[0], np.repeat(np.arange(1, self.harmonics + 1), 2)])

    def to_samples(self, X: np.ndarray) -> np.ndarray:
        """Samples ``x(tau_j)``, shape ``(N, n)``, of coefficients ``X`` of shape ``(m, n)``."""
        X = np.asarray(X, float)
        N, H = int(self.samples), int(self.harmonics)
        spectrum = np.zeros((N // 2 + 1,) + X.shape[1:], dtype=complex)
        spectrum[0] = N * X[0]
        spectrum[1 : H + 1] = 0.5 * N * (X[1::2] - 1j * X[2::2])
        return np.fft.irfft(spectrum, n=N, axis=0)

    def to_coefficients(self, samples: np.ndarray) -> np.ndarray:
        """Coefficients ``(m, n)`` of the first ``H`` harmonics of samples ``(N, n)``."""
        samples = np.asarray(samples, float)
        N, H = int(self.samples), int(self.harmonics)
        if samples.shape[0] != N:
            raise ProblemSpecError(f"FourierBasis: expected {N} samples along axis 0, got {samples.shape[0]}")
        spectrum = np.fft.rfft(samples, axis=0)[: H + 1]
        X = np.empty((2 * H + 1,) + samples.shape[1:])
        X[0] = spectrum[0].real / N
        X[1::2] = 2.0 * spectrum[1:].real / N
        X[2::2] = -2.0 * spectrum[1:].imag / N
        return X

    def differentiate(self, X: np.ndarray) -> np.ndarray:
        """Coefficients of ``d x / d tau``."""
        return self.derivative @ np.asarray(X, float)


def peak(coefficients: np.ndarray, oversampling: int = 16) -> float:
    r"""``max_tau |g(tau)|`` of the scalar trigonometric polynomial with coefficients ``(m,)``.

    ``|g|`` is sampled on ``oversampling m`` phases and the largest sample refined by Newton
    steps on ``g'(tau) = 0`` with the exact derivatives ``D a`` and ``D^2 a``.
    """
    a = np.asarray(coefficients, float)
    m = a.size
    H = (m - 1) // 2
    k = np.arange(1, H + 1)

    def series(tau, c):
        return c[0] + np.cos(np.multiply.outer(tau, k)) @ c[1::2] + np.sin(np.multiply.outer(tau, k)) @ c[2::2]

    D = np.zeros((m, m))
    D[2 * k - 1, 2 * k] = k
    D[2 * k, 2 * k - 1] = -k
    da, dda = D @ a, D @ D @ a
    grid = 2 * np.pi * np.arange(oversampling * m) / (oversampling * m)
    tau = float(grid[np.argmax(np.abs(series(grid, a)))])
    best = abs(float(series(tau, a)))
    for _ in range(8):
        curvature = float(series(tau, dda))
        if curvature == 0.0:
            break
        tau -= float(series(tau, da)) / curvature
        best = max(best, abs(float(series(tau, a))))
    return best
