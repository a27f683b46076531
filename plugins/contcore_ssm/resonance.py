r"""Internal resonance of the master modes and the resonant (normal-form) monomials.

A declared resonance ``(m_1, ..., m_M)`` (positive integers) states ``omega_i \approx m_i \Omega_0``
for the master frequencies.  Each parametrisation coordinate gets the integer "frequency"
``nu = (m_1, -m_1, m_2, -m_2, ...)`` (``q_i`` rotates like ``e^{i m_i Omega t}``, ``\bar q_i`` like its
conjugate).  A monomial ``p^m`` is kept in the equation of coordinate ``a`` iff

.. math:: \sum_b m_b \nu_b = \nu_a                                   \qquad (\text{spec §2.3})

which is the exact resonance relation ``(l_1 - j_1) m_1 + (l_2 - j_2) m_2 = m_i`` of the paper's
1:2 case.  It guarantees that the polar/Cartesian reduced dynamics is autonomous.

Consistency with the spectrum is checked in two ways, raising :class:`ResonanceError`:

* the frequencies satisfy the declared ratio to ``frequency_tol`` relative;
* no monomial outside the declared set is near resonant in the sense of SSMTool,
  ``|lambda_a - Lambda_m| < reltol * min_b |lambda_b|`` (an undeclared inner resonance).
"""

from __future__ import annotations

import numpy as np
from attrs import frozen

from contcore.errors import ProblemSpecError


class ResonanceError(ProblemSpecError):
    """Master modes or forcing are not in the resonance the user declared (SSM reduction)."""


def coordinate_frequencies(resonance) -> np.ndarray:
    """Integer frequencies ``(m_1, -m_1, m_2, -m_2, ...)`` of the coordinates ``p``."""
    m = np.asarray(resonance, dtype=np.int64)
    return np.stack([m, -m], axis=1).reshape(-1)


def check_resonance(frequencies, resonance, frequency_tol: float) -> float:
    r"""Verify ``omega_i ~ m_i Omega_0``; return the base frequency ``Omega_0``.

    ``Omega_0 = (omega . m) / (m . m)`` (least squares); the relative detuning
    ``max_i |omega_i - m_i Omega_0| / (m_i Omega_0)`` must be below ``frequency_tol``.
    """
    omega = np.asarray(frequencies, dtype=float)
    m = np.asarray(resonance, dtype=float)
    if m.shape != omega.shape or np.any(m < 1) or np.any(m != np.round(m)):
        raise ProblemSpecError(
            f"`resonance` = {tuple(resonance)} must hold one positive integer per master mode "
            f"({omega.shape[0]} modes)"
        )
    base = float(omega @ m / (m @ m))
    detuning = np.abs(omega - m * base) / (m * base)
    if np.max(detuning) > frequency_tol:
        raise ResonanceError(
            f"master frequencies {np.round(omega, 8).tolist()} are not in the declared resonance "
            f"{tuple(int(v) for v in m)}: relative detuning {np.max(detuning):.3g} > "
            f"`frequency_tol` = {frequency_tol}; choose other master modes or resonance"
        )
    return base


def resonant_coordinates(m: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """Coordinates ``a`` whose equation keeps the monomial ``p^m`` (exact integer relation)."""
    return np.flatnonzero(nu == int(np.asarray(m) @ nu))


def check_inner_resonances(indices: np.ndarray, nu: np.ndarray, lam: np.ndarray, reltol: float) -> None:
    """Raise if any monomial outside the declared set is spectrally near resonant."""
    Lam = indices @ lam
    dist = np.abs(lam[None, :] - Lam[:, None])
    declared = (indices @ nu)[:, None] == nu[None, :]
    near = (dist < reltol * np.min(np.abs(lam))) & ~declared
    if np.any(near):
        k, a = np.argwhere(near)[0]
        raise ResonanceError(
            f"monomial {tuple(indices[k].tolist())} is near resonant with coordinate {a} "
            f"(|lambda_a - Lambda_m| = {dist[k, a]:.4g} < reltol * min|lambda| with master "
            f"frequencies {np.round(lam[::2].imag, 8).tolist()}) but not in the declared resonance; "
            "declare the resonance or lower `reltol`"
        )


@frozen
class ResonantMonomial:
    """One retained term of the reduced dynamics.

    Attributes
    ----------
    mode : int
        Master mode (0-based position in ``master``) whose ``q`` equation holds the term.
    exponents : tuple of int
        ``(l_1, j_1, l_2, j_2, ...)``: powers of ``q_1, conj q_1, q_2, conj q_2, ...``.
    coefficient : complex
        ``beta`` of ``q_i' = ... + beta q^l conj(q)^j``.
    """

    mode: int
    exponents: tuple
    coefficient: complex

    @property
    def order(self) -> int:
        """Polynomial order ``|m|``."""
        return int(sum(self.exponents))
