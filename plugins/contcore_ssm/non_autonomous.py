r"""Leading-order non-autonomous part of the SSM (spec ssm.md §3; paper eqs. (8)-(9)).

With ``f_ext(Omega t) = Re(F e^{i Omega t})``, ``F = a_c - i a_s``, the harmonic ``e^{+i Omega t}``
carries ``F_+ = (F/2, 0)`` in first-order form.  Its order-0 homological equation is

.. math:: (i\Omega B - A) X_+ = F_+ - B \sum_{a \in E} v_a r_a,
          \qquad r_a = u_a^* F_+ = \theta_a^* F / 2,

where ``E`` are the coordinates ``q_i`` with ``m_i = 1`` (externally resonant with ``Omega``
near ``omega_i``).  Second-order form (one sparse LU of ``K + i Omega C - Omega^2 M``):

.. math:: (K + i\Omega C - \Omega^2 M) w_0 = F/2 - \sum_{a \in E} [C\phi_a + (i\Omega + \lambda_a) M \phi_a] r_a,
          \qquad \dot w_0 = i\Omega w_0 + \sum_{a\in E} \phi_a r_a .

The leading-order truncation ``X = X_0 = x_0 e^{i Omega t} + c.c.`` is used: the reduced forcing
``r`` is independent of ``Omega`` and ``x_0`` is recomputed at every ``Omega`` when mapping back.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def forced_coordinates(resonance) -> np.ndarray:
    """Coordinates ``q_i`` (positions ``2 i`` in ``p``) with ``m_i = 1``."""
    return 2 * np.flatnonzero(np.asarray(resonance) == 1)


def modal_force(system, theta: np.ndarray, resonance) -> np.ndarray:
    r"""``r_i = \theta_i^* F / 2`` per master mode (0 for modes with ``m_i != 1``)."""
    F_half = system.forcing.complex_amplitude() / 2
    r = np.zeros(len(resonance), dtype=complex)
    for a in forced_coordinates(resonance):
        r[a // 2] = np.vdot(theta[:, a], F_half)
    return r


def forced_response_coefficient(system, phi: np.ndarray, lam: np.ndarray, resonance, r: np.ndarray,
                                Omega: float) -> np.ndarray:
    """``x_0(Omega)`` (first-order, length ``2n``) of the module docstring."""
    F_half = system.forcing.complex_amplitude() / 2
    rhs = F_half.astype(complex)
    comb = np.zeros(system.n, dtype=complex)
    for a in forced_coordinates(resonance):
        ri = r[a // 2]
        rhs = rhs - (system.C @ phi[:, a] + (1j * Omega + lam[a]) * (system.M @ phi[:, a])) * ri
        comb = comb + phi[:, a] * ri
    L = system.K + 1j * Omega * system.C - Omega**2 * system.M
    w0 = spla.splu(sp.csc_array(L)).solve(rhs) if sp.issparse(L) else np.linalg.solve(L, rhs)
    return np.concatenate([w0, 1j * Omega * w0 + comb])
