r"""Invariance error of the time-periodic SSM ``W_eps = W + eps X`` (spec ssm.md §3.1).

Along a solution of the reduced dynamics ``p' = R(p) + eps S(p, phi)``, ``phi = Omega t``, the
parametrised state ``z = W(p) + eps X(p, phi)`` must solve the full first-order system
``B z' = A z + F(z) + eps F_ext(phi)``:

.. math:: \mathcal E(p, \phi) = B\,[(DW + \epsilon DX)(R + \epsilon S) + \epsilon\Omega\,\partial_\phi X]
          - A (W + \epsilon X) - F(W + \epsilon X) - \epsilon F_{ext}(\phi),

with the nonlinear force evaluated exactly (not expanded).  ``E`` is a polynomial in ``eps``:
``E = E_0 + eps E_1 + eps^2 E_2 + ...``, with ``E_0 = O(|p|^{q+1})`` (autonomous truncation),
``E_1 = O(|p|^{k+1})`` (forcing order ``k``, at ``Omega = Omega_ref``) and ``E_2 = O(1)``.
"""

from __future__ import annotations

import numpy as np

from contcore_ssm.spectrum import first_order_matrices


def _monomial_derivatives(indices: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``d p^m / d p_a`` for the multi-indices ``indices`` (size, l); shape ``(l, size, s)``."""
    l = indices.shape[1]
    out = []
    for a in range(l):
        term = indices[:, a][:, None].astype(complex)
        for b in range(l):
            e = indices[:, b] - (1 if b == a else 0)
            term = term * p[b][None] ** np.maximum(e, 0)[:, None]
        out.append(term)
    return np.stack(out)


def forced_invariance_error(system, ssm, forced, p: np.ndarray, phase: np.ndarray, eps: float,
                            Omega: float, x0: np.ndarray | None = None) -> np.ndarray:
    """``E(p, phi)`` of the module docstring, shape ``(2n, s)``, for ``p`` ``(l, s)`` on the real SSM.

    Parameters
    ----------
    system : MechanicalSystem
    ssm : AutonomousSSM
    forced : ForcedSSM
    p : (l, s) complex
        Points ``(q_1, conj q_1, ...)``.
    phase : (s,) float
        Forcing phases ``phi``.
    eps, Omega : float
        Forcing amplitude and frequency.
    x0 : (2n,) complex, optional
        ``X_0(Omega)`` replacing the stored ``m = 0`` coefficient (computed at ``Omega_ref``).
    """
    p = np.asarray(p, dtype=complex)
    phase = np.asarray(phase, dtype=float)
    A, B = first_order_matrices(system)
    n = system.n
    Xc = np.array(forced.X)
    if x0 is not None:
        Xc[:, 0] = x0
    e = np.exp(1j * phase)
    mono = forced.monomials(p)
    z = ssm.evaluate(p) + eps * forced.evaluate(p, phase, x0)
    pdot = ssm.reduced_dynamics(p) + eps * forced.reduced_dynamics(p, phase)
    DW_pdot = (ssm.W @ np.einsum("ams,as->ms", ssm.basis.evaluate_derivatives(p), pdot)).real
    dmono = np.einsum("ams,as->ms", _monomial_derivatives(forced.indices, p), pdot)
    # d/dt of X = 2 Re sum X_m p^m e^{i phi}: the p-motion and the explicit phase
    DX_dt = 2 * ((Xc @ (dmono + 1j * Omega * mono)) * e).real
    zdot = DW_pdot + eps * DX_dt
    load = np.zeros_like(z)
    load[:n] = system.forcing.at(phase)
    residual = B @ zdot - A @ z - eps * load
    residual[:n] += system.internal_force(z[:n], z[n:])
    return residual
