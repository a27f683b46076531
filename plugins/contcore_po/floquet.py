"""Floquet multipliers of a collocated periodic orbit by condensation of the collocation Jacobian.

On interval ``i`` the linearised collocation equations read ``C_i [y_{i0}; y_{i,1..ncol}] = 0``
with ``C_i = d r_i / d x`` the ``(ncol dim) x ((ncol + 1) dim)`` state block of the
collocation Jacobian.  Splitting off the first base point, ``C_i = [A_i  B_i]`` with square
``B_i``, the interior and end values follow from ``y_{i0}`` alone:

.. math:: [y_{i,1}; \\dots; y_{i,ncol}] = -B_i^{-1} A_i \\, y_{i0},

so the last ``dim`` rows give the interval transfer matrix ``Phi_i`` and the discrete
monodromy matrix is ``M = Phi_{ntst-1} \\cdots Phi_0`` (condensation of parameters, as in
AUTO; no eigenproblem of the whole collocation system is ever formed).

For an autonomous orbit ``M f(x(0)) = f(x(0))`` up to the discretisation error: the trivial
multiplier is removed exactly by restricting ``M`` to the orthogonal complement of
``q = f(x(0)) / |f(x(0))|``, i.e. the multipliers are the eigenvalues of ``Q_2^T M Q_2``
with ``[q, Q_2]`` orthogonal.  This stays well conditioned at a fold of cycles, where the
multiplier 1 becomes double with a Jordan block, and ``|M q - q|`` is reported as the
accuracy indicator of the trivial multiplier.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen
from contcore.arrays import readonly


def interval_propagators(blocks: np.ndarray, dim: int) -> np.ndarray:
    """``-B_i^{-1} A_i`` for every interval: ``(ntst, ncol dim, dim)``.

    Row block ``j - 1`` maps ``y_{i0}`` to the linearised state at base point ``j`` of the
    interval (the last block is the transfer matrix ``Phi_i``).
    """
    return np.linalg.solve(blocks[:, :, dim:], -blocks[:, :, :dim])


def monodromy(blocks: np.ndarray, dim: int) -> np.ndarray:
    """The discrete monodromy matrix ``M = Phi_{ntst-1} ... Phi_0`` (``dim x dim``)."""
    phi = interval_propagators(blocks, dim)[:, -dim:, :]
    m = np.eye(dim)
    for p in phi:
        m = p @ m
    return m


def variational_solution(blocks: np.ndarray, dim: int, y0: np.ndarray) -> np.ndarray:
    """The discrete solution of the first variational equation from ``y(0) = y0``.

    Returns the values at the ``N = ntst ncol + 1`` base points, shape ``(N, dim)``
    (complex if ``y0`` is).
    """
    prop = interval_propagators(blocks, dim)
    ntst, ncol = blocks.shape[0], blocks.shape[1] // dim
    y = np.empty((ntst * ncol + 1, dim), dtype=np.result_type(y0, float))
    y[0] = y0
    for i in range(ntst):
        local = (prop[i] @ y[i * ncol]).reshape(ncol, dim)
        y[i * ncol + 1 : (i + 1) * ncol + 1] = local
    return y


@frozen(kw_only=True, eq=False)
class FloquetMultipliers:
    """Nontrivial Floquet multipliers of a periodic orbit.

    Attributes
    ----------
    multipliers : (k,) complex array
        Eigenvalues of the monodromy matrix (the trivial one excluded for autonomous
        orbits), sorted by decreasing modulus.
    trivial_error : float
        ``|M q - q|`` for the unit flow direction ``q`` (autonomous), ``nan`` for forced orbits.
    monodromy : (dim, dim) array
        The discrete monodromy matrix.
    basis : (dim, k) array
        Orthonormal basis in which ``multipliers`` are the eigenvalues of ``basis^T M basis``.
    """

    multipliers: np.ndarray = field(converter=lambda a: readonly(a, complex))
    trivial_error: float
    monodromy: np.ndarray = field(converter=readonly)
    basis: np.ndarray = field(converter=readonly)

    def count_unstable(self, tol: float = 1e-6) -> int:
        """Number of multipliers with ``|mu| > 1 + tol``."""
        return int(np.sum(np.abs(self.multipliers) > 1.0 + tol))


def floquet_multipliers(m: np.ndarray, flow_direction: np.ndarray | None = None) -> FloquetMultipliers:
    """Multipliers of the monodromy ``m``, deflating the trivial one along ``flow_direction``.

    Parameters
    ----------
    m : (dim, dim) array
        Monodromy matrix.
    flow_direction : (dim,) array or None
        ``f(x(0))`` for an autonomous orbit; ``None`` for a forced orbit (no trivial multiplier).
    """
    dim = m.shape[0]
    if flow_direction is None:
        basis = np.eye(dim)
        trivial = float("nan")
    else:
        q = np.asarray(flow_direction, float) / np.linalg.norm(flow_direction)
        full, _ = np.linalg.qr(np.column_stack([q, np.eye(dim)]), mode="complete")
        basis = full[:, 1:dim]
        trivial = float(np.linalg.norm(m @ q - q))
    mu = np.linalg.eigvals(basis.T @ m @ basis)
    mu = mu[np.argsort(-np.abs(mu), kind="stable")]
    return FloquetMultipliers(multipliers=mu, trivial_error=trivial, monodromy=m, basis=basis)


def bifurcation_tests(mu: np.ndarray) -> dict:
    """Smooth test functions whose zeros are the codimension-one bifurcations of cycles.

    With the scaling ``s(z) = 1 + |z|`` (positive, so it changes neither the sign nor the
    zeros, but keeps the products bounded for strongly stable or unstable spectra):

    * ``PD = Re prod_i (mu_i + 1) / s(mu_i)``: a multiplier through -1;
    * ``SN = Re prod_i (mu_i - 1) / s(mu_i)``: a multiplier through +1 (fold or branch point);
    * ``NS = Re prod_{i<j} (mu_i mu_j - 1) / s(mu_i mu_j)``: a pair with product 1, i.e. a
      complex pair on the unit circle (Neimark-Sacker) or a real neutral saddle.

    These are COCO's ``po`` tests (Dankowicz & Schilder 2013, Sect. 18) with the scaling added.
    """
    mu = np.asarray(mu, complex)
    pd = np.real(np.prod((mu + 1.0) / (1.0 + np.abs(mu))))
    sn = np.real(np.prod((mu - 1.0) / (1.0 + np.abs(mu))))
    i, j = np.triu_indices(mu.size, k=1)
    pairs = mu[i] * mu[j]
    ns = np.real(np.prod((pairs - 1.0) / (1.0 + np.abs(pairs))))
    return {"PD": float(pd), "SN": float(sn), "NS": float(ns)}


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
