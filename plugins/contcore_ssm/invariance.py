r"""Invariance residual of the autonomous SSM (spec ssm.md §2.9).

.. math:: \mathcal E(p) = B\, DW(p) R(p) - A W(p) - F(W(p)), \qquad F(z) = (-f(x, x'), 0),

evaluated on points of the real SSM with ``|q_i| = rho`` and random phases.  For an order-``q``
expansion ``\mathcal E = O(\rho^{q+1})`` while ``A W = O(\rho)``, so the relative residual returned
here decays like ``rho^q``.
"""

from __future__ import annotations

import numpy as np

from contcore_ssm.spectrum import first_order_matrices


def invariance_residual(system, ssm, radius: float, n_samples: int = 16, seed: int = 0) -> float:
    """Largest ``||E(p)|| / ||A W(p)||`` over ``n_samples`` random phases at ``|q_i| = radius``.

    Parameters
    ----------
    system : MechanicalSystem
    ssm : AutonomousSSM
    radius : float
        Modulus of every master coordinate ``q_i`` (reduced-coordinate units).
    n_samples : int
        Number of random phase samples.
    seed : int
        Seed of the phase generator (deterministic result).
    """
    rng = np.random.default_rng(seed)
    n_modes = ssm.lam.size // 2
    q = radius * np.exp(2j * np.pi * rng.random((n_modes, n_samples)))
    p = np.empty((2 * n_modes, n_samples), dtype=complex)
    p[0::2], p[1::2] = q, np.conj(q)
    basis = ssm.basis
    z = ssm.evaluate(p)
    Rp = ssm.reduced_dynamics(p)
    dmon = basis.evaluate_derivatives(p)  # (l, size, s)
    DWR = (ssm.W @ np.einsum("ams,as->ms", dmon, Rp)).real
    A, B = first_order_matrices(system)
    n = system.n
    force = system.internal_force(z[:n], z[n:])
    residual = B @ DWR - A @ z
    residual[:n] += force
    scale = np.linalg.norm(A @ z, axis=0)
    return float(np.max(np.linalg.norm(residual, axis=0) / scale))
