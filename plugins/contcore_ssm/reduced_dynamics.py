r"""Reduced dynamics on the forced SSM in rotating coordinates (spec ssm.md §4; paper eq. (7)).

In the frame ``q_i = z_i e^{i m_i Omega t}`` the normal-form reduced dynamics is autonomous:

.. math:: \dot z_i = (\lambda_i - i m_i \Omega) z_i + N_i(z, \bar z) + \epsilon\,(r_i + P_i(z, \bar z)),
          \qquad N_i = \sum_{k \in K_i} \beta_{i,k} \prod_j z_j^{l_j} \bar z_j^{j_j},
          \qquad P_i = \sum_{k \in L_i} \sigma_{i,k} \prod_j z_j^{l_j} \bar z_j^{j_j}.

``r`` is the leading-order modal force (paper eq. (7)); ``P_i`` are the state-dependent forced
terms ``eps q^k`` of the time-periodic SSM beyond leading order (:mod:`contcore_ssm.forced_ssm`;
empty at the paper's leading order, which this then reproduces exactly).

*Cartesian* state ``(Re z_1, Im z_1, Re z_2, Im z_2, ...)`` (smooth everywhere, used for limit
cycles); *polar* state ``(rho_1, theta_1, rho_2, theta_2, ...)`` with ``z_i = rho_i e^{i theta_i}``:

.. math:: \dot\rho_i = \mathrm{Re}\, G_i, \quad \dot\theta_i = \mathrm{Im}\, G_i / \rho_i,
          \quad G_i = e^{-i\theta_i} \dot z_i,

which is the paper's eq. (7) written compactly.  Jacobians with respect to the state and to the
parameters ``(Omega, eps)`` are analytic (Wirtinger calculus: ``d/dx = d/dz + d/dzbar``,
``d/dy = i (d/dz - d/dzbar)``).  Everything is vectorised over many states.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly
from contcore.errors import ProblemSpecError
from contcore_model.vector_field import VectorField

PARAMETERS = ("Omega", "eps")


@frozen(eq=False)
class ReducedDynamics:
    """Coefficients of the rotating-frame reduced dynamics.

    Attributes
    ----------
    lam : (M,) complex
        Master eigenvalues ``lambda_i`` (``Im > 0``).
    resonance : (M,) int
        ``m_i``.
    exponents : (T, 2M) int
        Exponents ``(l_1, j_1, l_2, j_2, ...)`` of the nonlinear terms.
    mode : (T,) int
        Equation (master mode) of each term.
    beta : (T,) complex
        Coefficients ``beta_{i,k}``.
    r : (M,) complex
        Modal forcing ``r_i`` (zero for unforced modes).
    forced_exponents : (T', 2M) int
        Exponents of the state-dependent forced terms (orders >= 1; none by default).
    forced_mode : (T',) int
        Equation of each forced term.
    sigma : (T',) complex
        Coefficients ``sigma_{i,k}`` per unit ``eps``.
    """

    lam: np.ndarray = field(converter=lambda a: readonly(a, complex))
    resonance: np.ndarray = field(converter=lambda a: readonly(a, np.int64))
    exponents: np.ndarray = field(converter=lambda a: readonly(a, np.int64))
    mode: np.ndarray = field(converter=lambda a: readonly(a, np.int64))
    beta: np.ndarray = field(converter=lambda a: readonly(a, complex))
    r: np.ndarray = field(converter=lambda a: readonly(a, complex))
    forced_exponents: np.ndarray = field(default=None)
    forced_mode: np.ndarray = field(default=None)
    sigma: np.ndarray = field(default=None)
    _groups: tuple = field(init=False, repr=False)
    _forced_groups: tuple = field(init=False, repr=False)

    def __attrs_post_init__(self):
        l = 2 * self.lam.size
        given = [a is not None for a in (self.forced_exponents, self.forced_mode, self.sigma)]
        if any(given) and not all(given):
            raise ProblemSpecError(
                "ReducedDynamics: give all of `forced_exponents`, `forced_mode` and `sigma`, or none"
            )
        if not any(given):
            object.__setattr__(self, "forced_exponents", np.zeros((0, l), dtype=np.int64))
            object.__setattr__(self, "forced_mode", np.zeros(0, dtype=np.int64))
            object.__setattr__(self, "sigma", np.zeros(0, dtype=complex))
        object.__setattr__(self, "forced_exponents", readonly(np.reshape(self.forced_exponents, (-1, l)), np.int64))
        object.__setattr__(self, "forced_mode", readonly(self.forced_mode, np.int64))
        object.__setattr__(self, "sigma", readonly(self.sigma, complex))
        if not (self.forced_exponents.shape[0] == self.forced_mode.size == self.sigma.size):
            raise ProblemSpecError(
                f"ReducedDynamics: {self.forced_exponents.shape[0]} forced exponents, "
                f"{self.forced_mode.size} modes and {self.sigma.size} coefficients: one of each per term"
            )
        # per equation: (term indices, coefficient column); plain reductions instead of an (M, T)
        # matrix product, whose BLAS threading overhead dominates at these sizes
        object.__setattr__(self, "_groups", _grouped(self.mode, self.beta, self.lam.size))
        object.__setattr__(self, "_forced_groups", _grouped(self.forced_mode, self.sigma, self.lam.size))

    def _sum_terms(self, values: np.ndarray, groups=None) -> np.ndarray:
        """``sum_k beta_{i,k} values_k`` per equation ``i``; ``values`` of shape ``(T, s)``."""
        groups = self._groups if groups is None else groups
        return np.stack([(b * values[idx]).sum(axis=0) for idx, b in groups])

    @property
    def forcing_order(self) -> int:
        """Highest order of the state-dependent forced terms (0: leading order only)."""
        return int(self.forced_exponents.sum(axis=1).max(initial=0))

    @property
    def n_modes(self) -> int:
        """Number of master modes ``M`` (state dimension ``2M``)."""
        return self.lam.size

    def complex_rhs(self, z: np.ndarray, Omega, eps, derivatives: bool = True):
        """``(zdot, d zdot/dz, d zdot/d zbar)`` for ``z`` of shape ``(M, s)``; Jacobians ``(M, M, s)``.

        With ``derivatives=False`` the Jacobians are returned as ``None``.
        """
        M = self.n_modes
        powers = self._powers(z)
        detune = self.lam[:, None] - 1j * self.resonance[:, None] * Omega  # (M, s)
        N, dN = self._polynomial(powers, self.exponents, self._groups, derivatives)
        zdot = N + detune * z + eps * self.r[:, None]
        if self.sigma.size:
            P, dP = self._polynomial(powers, self.forced_exponents, self._forced_groups, derivatives)
            zdot = zdot + eps * P
            dN = dN + eps * dP if derivatives else None
        if not derivatives:
            return zdot, None, None
        Dz = dN[:, 0::2].copy()
        Dzb = dN[:, 1::2].copy()
        idx = np.arange(M)
        Dz[idx, idx] += detune
        return zdot, Dz, Dzb

    def forcing(self, z: np.ndarray) -> np.ndarray:
        """``d zdot / d eps = r_i + P_i(z)`` for ``z`` of shape ``(M, s)``."""
        out = np.broadcast_to(self.r[:, None], z.shape).astype(complex)
        if self.sigma.size:
            out = out + self._polynomial(self._powers(z), self.forced_exponents, self._forced_groups, False)[0]
        return out

    def _powers(self, z: np.ndarray) -> np.ndarray:
        """``powers[e, a] = p_a^e`` with ``p = (z_1, conj z_1, ...)``, ``e = 0..`` highest exponent."""
        l, s = 2 * self.n_modes, z.shape[1]
        p = np.empty((l, s), dtype=complex)
        p[0::2], p[1::2] = z, np.conj(z)
        top = int(max(self.exponents.max(initial=1), self.forced_exponents.max(initial=1)))
        powers = np.empty((top + 1, l, s), dtype=complex)
        powers[0] = 1.0
        for e in range(1, top + 1):
            powers[e] = powers[e - 1] * p
        return powers

    def _polynomial(self, powers, exponents, groups, derivatives: bool):
        """Values ``sum_k c_{i,k} p^{exponents_k}`` per equation, ``(M, s)``, and their ``d/dp_a``, ``(M, l, s)``.

        The derivative is ``None`` without ``derivatives``.
        """
        l, s = powers.shape[1], powers.shape[2]
        cols = np.arange(l)[None, :]
        factors = powers[exponents, cols]  # (T, l, s)
        values = self._sum_terms(factors.prod(axis=1), groups)
        if not derivatives:
            return values, None
        dfac = exponents[:, :, None] * powers[np.maximum(exponents - 1, 0), cols]
        # product of all factors but the a-th, from prefix and suffix products (no division by 0)
        ones = np.ones_like(factors[:, :1])
        prefix = np.concatenate([ones, np.cumprod(factors[:, :-1], axis=1)], axis=1)
        suffix = np.concatenate([np.cumprod(factors[:, :0:-1], axis=1)[:, ::-1], ones], axis=1)
        T = factors.shape[0]
        deriv = self._sum_terms((dfac * prefix * suffix).reshape(T, l * s), groups).reshape(self.n_modes, l, s)
        return values, deriv

    # --- Cartesian -------------------------------------------------------------------------

    def cartesian_rhs(self, x, p):
        """``x' `` of the Cartesian ROM; ``x`` ``(2M,)``/``(2M, m)``, ``p`` ``(2,)``/``(2, m)``."""
        X, P, single = _as_columns(x, p)
        zdot, _, _ = self.complex_rhs(X[0::2] + 1j * X[1::2], P[0], P[1], derivatives=False)
        return _out(_interleave(zdot), single)

    def cartesian_jacobian_x(self, x, p):
        """``d x'/dx``, shape ``(2M, 2M)`` or ``(2M, 2M, m)``."""
        X, P, single = _as_columns(x, p)
        _, Dz, Dzb = self.complex_rhs(X[0::2] + 1j * X[1::2], P[0], P[1])
        M = self.n_modes
        J = np.empty((2 * M, 2 * M, X.shape[1]))
        dx, dy = Dz + Dzb, 1j * (Dz - Dzb)
        J[0::2, 0::2], J[1::2, 0::2] = dx.real, dx.imag
        J[0::2, 1::2], J[1::2, 1::2] = dy.real, dy.imag
        return _out(J, single)

    def cartesian_jacobian_p(self, x, p):
        """``d x'/d(Omega, eps)``, shape ``(2M, 2)`` or ``(2M, 2, m)``."""
        X, P, single = _as_columns(x, p)
        z = X[0::2] + 1j * X[1::2]
        dOmega = -1j * self.resonance[:, None] * z
        deps = self.forcing(z)
        return _out(np.stack([_interleave(dOmega), _interleave(deps)], axis=1), single)

    # --- polar -----------------------------------------------------------------------------

    def polar_rhs(self, x, p):
        """``(rho_i, theta_i)' ``; singular at ``rho_i = 0`` (use the Cartesian form there)."""
        X, P, single = _as_columns(x, p)
        rho, th = X[0::2], X[1::2]
        zdot, _, _ = self.complex_rhs(rho * np.exp(1j * th), P[0], P[1], derivatives=False)
        G = np.exp(-1j * th) * zdot
        out = np.empty_like(X)
        out[0::2], out[1::2] = G.real, G.imag / rho
        return _out(out, single)

    def polar_jacobian_x(self, x, p):
        """``d (rho, theta)'/d (rho, theta)``."""
        X, P, single = _as_columns(x, p)
        rho, th = X[0::2], X[1::2]
        e = np.exp(1j * th)
        zdot, Dz, Dzb = self.complex_rhs(rho * e, P[0], P[1])
        G = np.conj(e) * zdot
        dz_drho = Dz * e[None] + Dzb * np.conj(e)[None]  # (M, M, s): d zdot_i / d rho_j
        dz_dth = 1j * rho[None] * (Dz * e[None] - Dzb * np.conj(e)[None])
        dG_drho = np.conj(e)[:, None] * dz_drho
        dG_dth = np.conj(e)[:, None] * dz_dth
        M = self.n_modes
        idx = np.arange(M)
        dG_dth[idx, idx] -= 1j * G
        J = np.empty((2 * M, 2 * M, X.shape[1]))
        J[0::2, 0::2], J[0::2, 1::2] = dG_drho.real, dG_dth.real
        J[1::2, 0::2] = dG_drho.imag / rho[:, None]
        J[1::2, 1::2] = dG_dth.imag / rho[:, None]
        J[2 * idx + 1, 2 * idx] -= G.imag / rho**2
        return _out(J, single)

    def polar_jacobian_p(self, x, p):
        """``d (rho, theta)'/d (Omega, eps)``."""
        X, P, single = _as_columns(x, p)
        rho, th = X[0::2], X[1::2]
        s = X.shape[1]
        M = self.n_modes
        out = np.zeros((2 * M, 2, s))
        out[1::2, 0] = -self.resonance[:, None]
        deps = np.exp(-1j * th) * self.forcing(rho * np.exp(1j * th))
        out[0::2, 1], out[1::2, 1] = deps.real, deps.imag / rho
        return _out(out, single)

    def vector_fields(self, name: str):
        """``(polar, cartesian)`` :class:`VectorField` s with parameters ``("Omega", "eps")``."""
        M = self.n_modes
        polar = VectorField(
            dim=2 * M, parameters=PARAMETERS, f=self.polar_rhs, dfdx=self.polar_jacobian_x,
            dfdp=self.polar_jacobian_p, autonomous=True,
            state_names=tuple(n for i in range(1, M + 1) for n in (f"rho{i}", f"theta{i}")),
            name=f"{name} ROM (polar)",
        )
        cartesian = VectorField(
            dim=2 * M, parameters=PARAMETERS, f=self.cartesian_rhs, dfdx=self.cartesian_jacobian_x,
            dfdp=self.cartesian_jacobian_p, autonomous=True,
            state_names=tuple(n for i in range(1, M + 1) for n in (f"Rez{i}", f"Imz{i}")),
            name=f"{name} ROM (Cartesian)",
        )
        return polar, cartesian


def _grouped(mode: np.ndarray, coefficients: np.ndarray, n_modes: int) -> tuple:
    """Per equation ``i``: (indices of its terms, their coefficients as a column)."""
    return tuple((np.flatnonzero(mode == i), coefficients[mode == i][:, None]) for i in range(n_modes))


def _as_columns(x, p):
    """States as ``(dim, m)`` and parameters as ``(2, m)`` columns; remember a single state."""
    X = np.asarray(x, dtype=float)
    P = np.asarray(p, dtype=float)
    single = X.ndim == 1 and P.ndim == 1
    X = X.reshape(X.shape[0], -1)
    P = P.reshape(P.shape[0], -1)
    m = max(X.shape[1], P.shape[1])
    return np.broadcast_to(X, (X.shape[0], m)), np.broadcast_to(P, (P.shape[0], m)), single


def _interleave(z: np.ndarray) -> np.ndarray:
    """``(Re z_1, Im z_1, Re z_2, ...)`` rows from complex rows ``z``."""
    out = np.empty((2 * z.shape[0],) + z.shape[1:])
    out[0::2], out[1::2] = z.real, z.imag
    return out


def _out(a: np.ndarray, single: bool) -> np.ndarray:
    return a[..., 0] if single else a
