r"""Harmonic-balance residual and Jacobian of a forced :class:`~contcore_model.MechanicalSystem`.

In the phase ``tau = Omega t`` the system ``M x'' + C x' + K x + f(x, x') = eps f_ext(Omega t)``
reads ``Omega^2 M x_tautau + Omega C x_tau + K x + f(x, Omega x_tau) = eps f_ext(tau)``.  With
the coefficients ``X`` of :mod:`contcore_hb.fourier` (``(m, n)``, harmonic-major) and its
derivative operator ``D`` (``x_tau`` has coefficients ``D X``) the Galerkin residual is
(spec harmonic_balance.md §1)

.. math:: R(X, \Omega, \epsilon) = \Omega^2 D^2 X M^T + \Omega D X C^T + X K^T
          + \mathcal{F}[f(E X, \Omega E D X)] - \epsilon F_{ext},

where ``E`` maps coefficients to the ``N`` samples (inverse real FFT), ``\mathcal{F}`` is the
forward transform of sampled forces (alternating frequency-time, AFT) and ``F_ext`` has
``c_1 = a_c``, ``s_1 = a_s``.  Vectorised as ``vec(A X B^T) = (A \otimes B) vec X`` (row-major),
the Jacobian is

.. math:: J_X = \Omega^2 D^2 \otimes M + \Omega D \otimes C + I \otimes K + [K_t]_H
          + \Omega [D_t]_H (D \otimes I),

with ``[G]_H`` the block matrix whose block ``(k, l)`` is ``sum_j A_{kj} G(tau_j) E_{jl}``
(``A`` the analysis matrix, ``K_t = df/dx``, ``D_t = df/dx'`` at the samples).  Each block has
the union sparsity of the sample tangents; the values are one dense product of the
``(nnz, N)`` tangent values with the ``(N, m^2)`` weights.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore_hb.fourier import FourierBasis, alias_free_samples
from contcore_model.mechanical_system import MechanicalSystem


def _sparse(a) -> sp.csr_array:
    return sp.csr_array(a) if sp.issparse(a) else sp.csr_array(np.asarray(a, float))


def merged(tangents, n: int):
    """``(rows, cols, values (nnz, N))`` of sample tangents (COO) on the union of their patterns.

    Tangents assembled on one fixed pattern (a finite-element model's) share their index
    arrays: their values are stacked as they are.
    """
    first = tangents[0]
    if all(t.nnz == first.nnz and np.array_equal(t.row, first.row) and np.array_equal(t.col, first.col)
           for t in tangents[1:]):
        return first.row.astype(np.int64), first.col.astype(np.int64), np.stack([t.data for t in tangents], axis=1)
    lengths = [t.nnz for t in tangents]
    linear = np.concatenate([t.row.astype(np.int64) * n + t.col for t in tangents])
    pattern, where = np.unique(linear, return_inverse=True)
    values = np.zeros((pattern.size, len(tangents)))
    np.add.at(values, (where, np.repeat(np.arange(len(tangents)), lengths)),
              np.concatenate([t.data for t in tangents]))
    return pattern // n, pattern % n, values


def block_matrix(rows, cols, values, basis: FourierBasis, n: int, weights=None) -> sp.csr_array:
    """``[G]_H`` (harmonic-major, ``(m n, m n)``) of the sampled ``G(tau_j)``, values ``(nnz, N)``
    on the pattern ``(rows, cols)``: block ``(k, l)`` is ``sum_j A_kj G(tau_j) E_jl``."""
    m, N = basis.size, basis.samples
    if rows.size == 0:
        return sp.csr_array((n * m, n * m))
    if weights is None:
        weights = basis.analysis.T[:, :, None] * basis.synthesis[:, None, :]
    block_values = values @ weights.reshape(N, m * m)  # (nnz, m^2), column k m + l
    k, l = np.divmod(np.arange(m * m), m)
    out_rows = (k[None, :] * n + rows[:, None]).ravel()
    out_cols = (l[None, :] * n + cols[:, None]).ravel()
    return sp.csr_array((block_values.ravel(), (out_rows, out_cols)), shape=(n * m, n * m))


@frozen(kw_only=True, eq=False)
class TensorPattern:
    """The fixed sparsity of ``df/dz`` of polynomial tensors and the sum onto it.

    Term ``k`` of a degree-``d`` tensor contributes ``d`` entries ``(r_k, c_{k,a})``;
    ``summation`` (sparse, pattern x entries) adds the duplicates.
    """

    rows: np.ndarray
    cols: np.ndarray
    summation: sp.csr_array

    @classmethod
    def of(cls, tensors, n: int) -> "TensorPattern":
        """The pattern of ``tensors`` (columns index ``z = (x, x')``, ``0 <= c < 2 n``)."""
        rows = [t.rows for t in tensors for _ in range(t.degree)]
        cols = [t.cols[:, a] for t in tensors for a in range(t.degree)]
        if not rows:
            empty = np.zeros(0, dtype=np.int64)
            return cls(rows=empty, cols=empty, summation=sp.csr_array((0, 0)))
        linear = np.concatenate(rows) * (2 * n) + np.concatenate(cols)
        pattern, where = np.unique(linear, return_inverse=True)
        summation = sp.csr_array((np.ones(where.size), (where, np.arange(where.size))),
                                 shape=(pattern.size, where.size))
        return cls(rows=pattern // (2 * n), cols=pattern % (2 * n), summation=summation)


@frozen(kw_only=True, eq=False)
class HarmonicBalance:
    """The AFT harmonic balance of one mechanical system on one Fourier basis.

    Parameters
    ----------
    system : MechanicalSystem
        ``M, C, K``, the polynomial force (through ``internal_force`` and
        ``internal_force_jacobian``, which a finite-element system may override) and the
        forcing shape ``a_c, a_s``.
    basis : FourierBasis
        Harmonics ``H`` and samples ``N``.
    """

    system: object
    basis: FourierBasis
    _M: sp.csr_array = field(init=False)
    _C: sp.csr_array = field(init=False)
    _K: sp.csr_array = field(init=False)
    _velocity: bool = field(init=False)
    _pattern: "TensorPattern" = field(init=False)

    def __attrs_post_init__(self):
        object.__setattr__(self, "_M", _sparse(self.system.M))
        object.__setattr__(self, "_C", _sparse(self.system.C))
        object.__setattr__(self, "_K", _sparse(self.system.K))
        object.__setattr__(self, "_velocity", any(t.velocity_dependent for t in self.system.nonlinearity))
        object.__setattr__(self, "_pattern", TensorPattern.of(self.system.nonlinearity, self.n))

    @classmethod
    def of(cls, system, harmonics: int, samples: int | None = None) -> "HarmonicBalance":
        """Harmonic balance with ``harmonics`` harmonics and (default) alias-free sampling."""
        alias_free = alias_free_samples(harmonics, system.max_degree)
        samples = alias_free if samples is None else int(samples)
        return cls(system=system, basis=FourierBasis(harmonics=harmonics, samples=samples))

    @property
    def n(self) -> int:
        """Degrees of freedom of the system."""
        return self.system.n

    @property
    def size(self) -> int:
        """Number of real unknowns ``n (2 H + 1)``."""
        return self.n * self.basis.size

    def coefficients(self, vector: np.ndarray) -> np.ndarray:
        """The ``(m, n)`` coefficient array of a flat unknown vector."""
        vector = np.asarray(vector, float)
        if vector.size != self.size:
            raise ProblemSpecError(f"harmonic balance: expected {self.size} coefficients, got {vector.size}")
        return vector.reshape(self.basis.size, self.n)

    def external(self, eps: float) -> np.ndarray:
        """``eps F_ext`` as ``(m, n)`` coefficients."""
        F = np.zeros((self.basis.size, self.n))
        F[1] = eps * self.system.forcing.amplitude_cos
        F[2] = eps * self.system.forcing.amplitude_sin
        return F

    @property
    def M(self) -> sp.csr_array:
        """Mass matrix (sparse)."""
        return self._M

    @property
    def C(self) -> sp.csr_array:
        """Damping matrix (sparse)."""
        return self._C

    @property
    def K(self) -> sp.csr_array:
        """Stiffness matrix (sparse)."""
        return self._K

    @property
    def velocity_dependent(self) -> bool:
        """Whether the nonlinear force reads velocities."""
        return self._velocity

    def mass_product(self, X: np.ndarray) -> np.ndarray:
        """``X M^T`` (the mass applied to every harmonic)."""
        return (self._M @ X.T).T

    def damping_product(self, X: np.ndarray) -> np.ndarray:
        """``X C^T``."""
        return (self._C @ X.T).T

    def linear_part(self, X: np.ndarray, omega: float) -> np.ndarray:
        """``Omega^2 D^2 X M^T + Omega D X C^T + X K^T``."""
        D = self.basis.derivative
        return (omega**2 * (D @ D @ self.mass_product(X)) + omega * (D @ self.damping_product(X))
                + (self._K @ X.T).T)

    def samples(self, X: np.ndarray, omega: float):
        """Displacements and velocities ``x(tau_j)``, ``x'(tau_j)`` at the samples, each ``(N, n)``."""
        return self.basis.to_samples(X), omega * self.basis.to_samples(self.basis.differentiate(X))

    def residual(self, X: np.ndarray, omega: float, eps: float) -> np.ndarray:
        """``R(X, Omega, eps)`` as ``(m, n)`` coefficients (module docstring)."""
        x, v = self.samples(X, omega)
        force = np.asarray(self.system.internal_force(x.T, v.T), float).T
        return self.linear_part(X, omega) + self.basis.to_coefficients(force) - self.external(eps)

    def linear_jacobian(self, omega: float) -> sp.csr_array:
        """``Omega^2 D^2 (x) M + Omega D (x) C + I (x) K``, the Jacobian at zero amplitude."""
        D = sp.csr_array(self.basis.derivative)
        eye = sp.identity(self.basis.size, format="csr")
        return sp.csr_array(omega**2 * sp.kron(D @ D, self._M) + omega * sp.kron(D, self._C)
                            + sp.kron(eye, self._K))

    def tangent_blocks(self, X: np.ndarray, omega: float):
        """``([K_t]_H, [D_t]_H or None, velocity samples' derivative term)``.

        Returns the block matrices of the stiffness and damping tangents (module docstring;
        ``None`` when the force reads no velocity) and the coefficients of
        ``D_t(tau_j) x_tau(tau_j)`` (``d F_nl / d Omega``, zero without velocity terms).
        """
        x, v = self.samples(X, omega)
        stiffness, damping = self._sample_tangents(x, v)
        weights = (self.basis.analysis.T[:, :, None] * self.basis.synthesis[:, None, :])  # (N, m, m)
        kt_h = self._blocks(*stiffness, weights)
        if not self._velocity:
            return kt_h, None, np.zeros_like(X)
        dt_h = self._blocks(*damping, weights)
        rows, cols, values = damping
        x_tau = v / omega
        dt_xtau = np.zeros_like(x_tau)
        np.add.at(dt_xtau, (slice(None), rows), (values * x_tau[:, cols].T).T)
        return kt_h, dt_h, self.basis.to_coefficients(dt_xtau)

    def _sample_tangents(self, x, v):
        """``(rows, cols, values (nnz, N))`` of ``df/dx`` and of ``df/dx'`` at the samples.

        A system that overrides ``internal_force_jacobian`` (a finite-element model with
        element-level tangents) is asked sample by sample and the patterns are merged;
        otherwise the polynomial tensors are differentiated at all samples at once on their
        fixed pattern.
        """
        if type(self.system).internal_force_jacobian is not MechanicalSystem.internal_force_jacobian:
            pairs = [self.system.internal_force_jacobian(x[j], v[j]) for j in range(x.shape[0])]
            return (merged([sp.coo_array(p[0]) for p in pairs], self.n),
                    merged([sp.coo_array(p[1]) for p in pairs], self.n))
        z = np.concatenate([x.T, v.T])  # (2n, N)
        values = []
        for tensor in self.system.nonlinearity:
            cols = tensor.cols
            for a in range(tensor.degree):
                others = np.delete(cols, a, axis=1)
                values.append(tensor.values[:, None] * np.prod(z[others], axis=1))
        summed = self._pattern.summation @ np.concatenate(values) if values else np.zeros((0, x.shape[0]))
        rows, cols = self._pattern.rows, self._pattern.cols
        disp = cols < self.n
        return (rows[disp], cols[disp], summed[disp]), (rows[~disp], cols[~disp] - self.n, summed[~disp])

    def _blocks(self, rows, cols, values, weights) -> sp.csr_array:
        """``[G]_H`` from the values ``(nnz, N)`` of ``G(tau_j)`` on the pattern ``(rows, cols)``."""
        return block_matrix(rows, cols, values, self.basis, self.n, weights)

    def d_omega(self, X: np.ndarray, omega: float) -> np.ndarray:
        """``dR / dOmega`` ``(m, n)`` at the orbit ``X``: ``2 Omega D^2 X M^T + D X C^T + F[D_t x_tau]``."""
        D = self.basis.derivative
        out = 2 * omega * (D @ D @ self.mass_product(X)) + D @ self.damping_product(X)
        if self._velocity:
            x, v = self.samples(X, omega)
            rows, cols, values = self._sample_tangents(x, v)[1]
            x_tau = v / omega
            dt_xtau = np.zeros_like(x_tau)
            np.add.at(dt_xtau, (slice(None), rows), (values * x_tau[:, cols].T).T)
            out = out + self.basis.to_coefficients(dt_xtau)
        return out

    def jacobian(self, X: np.ndarray, omega: float, eps: float):
        """``(J_X, dR/dOmega, dR/deps)``: sparse ``(mn, mn)`` and two ``(mn,)`` vectors."""
        D = self.basis.derivative
        kt_h, dt_h, dt_xtau = self.tangent_blocks(X, omega)
        jac = self.linear_jacobian(omega) + kt_h
        if dt_h is not None:
            jac = jac + omega * (dt_h @ sp.kron(sp.csr_array(D), sp.identity(self.n, format="csr")))
        d_omega = 2 * omega * (D @ D @ self.mass_product(X)) + D @ self.damping_product(X) + dt_xtau
        d_eps = -self.external(1.0)
        return sp.csr_array(jac), d_omega.ravel(), d_eps.ravel()

    def hill_matrices(self, X: np.ndarray, omega: float):
        r"""``(Delta_2, Delta_1, Delta_0)`` of the quadratic Hill problem (spec §2).

        ``x = x_p(tau) + e^{lambda t} p(tau)`` linearises to
        ``(lambda^2 Delta_2 + lambda Delta_1 + Delta_0) P = 0`` with ``Delta_2 = I (x) M``,
        ``Delta_1 = 2 Omega D (x) M + I (x) C + [D_t]_H`` and ``Delta_0 = J_X``.
        """
        eye = sp.identity(self.basis.size, format="csr")
        D = sp.csr_array(self.basis.derivative)
        kt_h, dt_h, _ = self.tangent_blocks(X, omega)
        delta0 = self.linear_jacobian(omega) + kt_h
        delta1 = 2 * omega * sp.kron(D, self._M) + sp.kron(eye, self._C)
        if dt_h is not None:
            delta0 = delta0 + omega * (dt_h @ sp.kron(D, sp.identity(self.n, format="csr")))
            delta1 = delta1 + dt_h
        return sp.csr_array(sp.kron(eye, self._M)), sp.csr_array(delta1), sp.csr_array(delta0)
