r"""Harmonic balance of a forced first-order :class:`~contcore_model.VectorField`.

For ``z' = f(t, z, p)`` with the forcing period ``2 pi / Omega`` (``Omega`` the field's
``period_parameter``), in the phase ``tau = Omega t`` the orbit ``z(tau)`` with the
coefficients ``Z`` (``(m, dim)``, :mod:`contcore_hb.fourier`) satisfies the Galerkin residual
(spec harmonic_balance.md §1, first-order form)

.. math:: R(Z, p) = \Omega D Z - \mathcal{F}[f(\tau_j / \Omega, z(\tau_j), p)] = 0,

by alternating frequency-time (AFT): the field is evaluated at the ``N`` phase samples in one
vectorised call.  The Jacobian is ``J_Z = Omega D (x) I - [J_f]_H`` with
``[J_f]_H`` the block matrix of the sampled ``df/dz`` (:mod:`contcore_hb.balance`); the
parameter columns ``dR/dp`` are central differences of ``R`` (the field gives ``df/dp`` but
not ``df/dt``, and ``Omega`` enters through both ``p`` and ``t = tau / Omega``).

Hill's method for a first-order system is the linear eigenproblem
``(lambda I + J_Z) P = 0``: the exponents are eigenvalues of ``-J_Z``, the ``dim`` of them
whose eigenvectors are centred on the zeroth harmonic (:mod:`contcore_hb.hill`), dense up to
:data:`contcore_hb.hill.DENSE_LIMIT` unknowns, else the ``n_eigs`` nearest ``sigma`` by
shift-invert.  For the first-order form of a mechanical system this balance is the one of
:mod:`contcore_hb.balance` (``v = Omega D X`` holds exactly in the truncated basis), so both
give the same orbits and exponents.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contcore.errors import ConvergenceError, ProblemSpecError
from contcore.problem import Problem, ProblemBuilder
from contcore_hb.balance import block_matrix, merged
from contcore_hb.fourier import FourierBasis, peak
from contcore_hb.hill import DENSE_LIMIT, crossing_tests, exponents_from
from contcore_model.cycle_stability import CycleStability, bifurcation_tests
from contcore_model.periodic_orbit_method import PeriodicOrbitMethod


class FieldBalance:
    """The AFT balance of one forced vector field on one Fourier basis (module docstring).

    Parameters
    ----------
    field : VectorField
        Non-autonomous, with a ``period_parameter``.
    basis : FourierBasis
        Harmonics and samples.
    """

    def __init__(self, field, basis: FourierBasis):
        if field.autonomous or field.period_parameter is None:
            raise ProblemSpecError(
                f"first-order harmonic balance: {field.name!r} must be a forced field (autonomous=False) with a "
                "`period_parameter` (the forcing frequency Omega)")
        self.field, self.basis = field, basis
        self.dim = field.dim
        self.omega_index = field.parameter_index(field.period_parameter)

    @property
    def size(self) -> int:
        """Number of real unknowns ``dim (2 H + 1)``."""
        return self.dim * self.basis.size

    def _times(self, omega: float) -> np.ndarray:
        return self.basis.phases / omega

    def residual(self, Z: np.ndarray, p: np.ndarray) -> np.ndarray:
        """``R(Z, p)`` as ``(m, dim)`` coefficients."""
        omega = float(p[self.omega_index])
        z = self.basis.to_samples(Z)  # (N, dim)
        f = np.asarray(self.field.rhs(z.T, np.asarray(p, float), self._times(omega)), float).T
        return omega * self.basis.differentiate(Z) - self.basis.to_coefficients(f)

    def jacobian(self, Z: np.ndarray, p: np.ndarray) -> sp.csr_array:
        """``J_Z = Omega D (x) I - [J_f]_H``, sparse ``(m dim, m dim)``, harmonic-major."""
        omega = float(p[self.omega_index])
        z = self.basis.to_samples(Z)
        jac = self.field.jacobian_x(z.T, np.asarray(p, float), self._times(omega))
        N, dim = self.basis.samples, self.dim
        if isinstance(jac, tuple):
            rows, cols, values = merged([sp.coo_array(j) for j in jac], dim)
        else:
            jac = np.asarray(jac, float).reshape(dim, dim, N)
            rows, cols = (a.ravel() for a in np.indices((dim, dim)))
            values = jac.reshape(dim * dim, N)
        nonlinear = block_matrix(rows, cols, values, self.basis, dim)
        D = sp.csr_array(self.basis.derivative)
        return sp.csr_array(omega * sp.kron(D, sp.identity(dim, format="csr")) - nonlinear)


def first_order_orbit(field, p, *, harmonics: int = 7, samples: int | None = None,
                      coefficients: np.ndarray | None = None, length: float = 1.0, n_eigs: int = 12,
                      shift: float = 1e-3, unstable_tol: float = 1e-6, outputs=None,
                      name: str = "hb-field") -> Problem:
    """The harmonic-balance problem of a forced periodic orbit of ``field`` at parameters ``p``.

    Parameters
    ----------
    field : VectorField
        Forced (``autonomous=False``) with a ``period_parameter`` ``Omega``.
    p : array-like
        Parameter values (``field.parameters`` order); ``Omega`` is the forcing frequency.
    harmonics, samples : int
        ``H`` and ``N`` (default ``N = 4 H + 1``, exact for fields of degree up to 3).
    coefficients : (m', dim) array or None
        Start coefficients (any number of harmonics; default zero, Newton's start at small
        forcing).
    length : float
        Scale ``L`` of the coefficients in the unknowns ``(Z / L, p)``.
    n_eigs, shift, unstable_tol
        Hill's shift-invert for large problems (:class:`~contcore_hb.orbit.BalanceSpec`).
    outputs : sequence of str or None
        State names whose ``amp.<name> = max_t |z_i(t)|`` is recorded (default all states
        when ``dim <= 10``).
    """
    p = np.asarray(p, float)
    if p.shape != (field.npar,):
        raise ProblemSpecError(f"first_order_orbit: `p` has shape {p.shape}, expected ({field.npar},)")
    if not length > 0:
        raise ProblemSpecError(f"first_order_orbit: `length` = {length!r} must be positive")
    samples = 4 * int(harmonics) + 1 if samples is None else int(samples)
    balance = FieldBalance(field, FourierBasis(harmonics=harmonics, samples=samples))
    if not p[balance.omega_index] > 0:
        raise ProblemSpecError(f"first_order_orbit: Omega = {p[balance.omega_index]!r} must be positive")
    m, dim = balance.basis.size, balance.dim
    Z = np.zeros((m, dim))
    if coefficients is not None:
        start = np.asarray(coefficients, float)
        if start.ndim != 2 or start.shape[1] != dim or start.shape[0] % 2 != 1:
            raise ProblemSpecError(
                f"first_order_orbit: `coefficients` must have shape (2 H' + 1, dim = {dim}), got {start.shape}")
        Z[: min(m, start.shape[0])] = start[:m]
    outputs = (field.state_names if dim <= 10 else ()) if outputs is None else tuple(outputs)
    positions = [field.state_names.index(o) for o in outputs]
    b = ProblemBuilder(name=name)
    iz = b.add_unknowns("hb.Z", Z.ravel() / length)
    ip = b.add_unknowns("hb.p", p)
    iall = np.concatenate([iz, ip])

    def split(v):
        return v[: balance.size].reshape(m, dim) * length, v[balance.size:]

    def residual(v, d):
        Zv, pv = split(v)
        return balance.residual(Zv, pv).ravel() / length

    def jacobian(v, d):
        Zv, pv = split(v)
        columns = []
        for k in range(pv.size):
            h = 1e-6 * (1.0 + abs(pv[k]))
            up, down = pv.copy(), pv.copy()
            up[k] += h
            down[k] -= h
            columns.append((balance.residual(Zv, up) - balance.residual(Zv, down)).ravel() / (2 * h * length))
        return sp.hstack([balance.jacobian(Zv, pv), sp.csr_array(np.column_stack(columns))], format="csr")

    b.add_zero("hb.balance", residual, iall, dim=balance.size, jac=jacobian)
    b.add_parameters(field.parameters, ip)
    orbit = FieldBalanceOrbit(balance=balance, length=length, n_eigs=n_eigs, shift=shift, unstable_tol=unstable_tol,
                              outputs=tuple(zip(outputs, positions)))
    orbit.add_floquet_test(b, "hb.stability", iall, data=orbit)
    b.set_metadata("hb.harmonics", harmonics)
    b.set_metadata("hb.samples", samples)
    b.set_metadata("hb.length", length)
    return b.build()


class FieldBalanceOrbit(PeriodicOrbitMethod):
    """First-order harmonic balance's side of the periodic-orbit interface
    (:mod:`contcore_model.periodic_orbit_method`): the multipliers of Hill's exponents
    (:func:`field_exponents`, memoised for the orbit asked for last); with a partial spectrum
    the tests are the crossings of the exponents nearest the shift.

    Parameters
    ----------
    balance : FieldBalance
    length : float
        Scale ``L`` of the coefficients in the unknowns ``v = (Z / L, p)``.
    n_eigs, shift, unstable_tol
        As :func:`first_order_orbit`.
    outputs : tuple of (name, state index)
        The states whose ``amp.<name>`` is recorded.
    """

    method = "harmonic-balance"

    def __init__(self, *, balance: FieldBalance, length: float, n_eigs: int, shift: float, unstable_tol: float,
                 outputs: tuple):
        self.balance, self.length, self.n_eigs, self.shift = balance, float(length), int(n_eigs), float(shift)
        self.unstable_tol, self.outputs = float(unstable_tol), outputs
        self._key, self._hill = None, None

    def _split(self, v):
        size = self.balance.size
        return v[:size].reshape(self.balance.basis.size, self.balance.dim) * self.length, v[size:]

    def exponents(self, v):
        """Hill's exponents of the orbit ``v`` (:func:`field_exponents`)."""
        key = np.asarray(v, float).tobytes()
        if key != self._key:
            Z, p = self._split(v)
            self._key, self._hill = key, field_exponents(self.balance, Z, p, n_eigs=self.n_eigs, shift=self.shift)
        return self._hill

    def multipliers(self, v):
        """``exp(lambda T)`` of Hill's exponents."""
        return self.exponents(v).multipliers

    def period(self, v):
        """``2 pi / Omega``."""
        return 2.0 * np.pi / float(self._split(v)[1][self.balance.omega_index])

    def initial_state(self, v):
        """``z(0) = c_0 + sum_k c_k`` at forcing phase 0."""
        Z = self._split(v)[0]
        return Z[0] + Z[1::2].sum(axis=0)

    def stability(self, v) -> CycleStability:
        """The multipliers (NaN-padded to ``dim``, or ``n_eigs`` for a partial spectrum) and the
        columns ``hill.residual``, ``hill.complete``, ``hb.top`` and ``amp.<output>``."""
        Z, p = self._split(v)
        hill = self.exponents(v)
        omega = float(p[self.balance.omega_index])
        size = self.balance.dim if hill.complete else self.n_eigs
        mu = np.full(size, np.nan + 0j)
        mu[: min(size, hill.multipliers.size)] = hill.multipliers[:size]
        total = np.linalg.norm(Z)
        columns = {"hill.residual": float(np.max(hill.residuals)), "hill.complete": hill.complete,
                   "hb.top": float(np.linalg.norm(Z[-2:]) / total) if total > 0 else 0.0}
        for name, i in self.outputs:
            columns[f"amp.{name}"] = peak(Z[:, i])
        tests = bifurcation_tests(hill.multipliers) if hill.complete else crossing_tests(hill.exponents, omega)
        return CycleStability(multipliers=mu, n_unstable=hill.count_unstable(self.unstable_tol), tests=tests,
                              columns=columns)

    def classify(self, v, event):
        """The shared classification with the whole spectrum (an NS zero must not be a
        neutral saddle); a partial spectrum's crossing is kept as it is."""
        hill = self.exponents(v)
        if not hill.complete:
            return event
        return CycleStability.of(hill.multipliers, self.unstable_tol).classify(event)


def field_exponents(balance: FieldBalance, Z: np.ndarray, p: np.ndarray, *, n_eigs: int = 12,
                    shift: float = 1e-3):
    """Floquet exponents of the first-order Hill problem ``(lambda I + J_Z) P = 0`` at ``(Z, p)``."""
    omega = float(p[balance.omega_index])
    J = balance.jacobian(Z, p)
    m, dim, size = balance.basis.size, balance.dim, balance.size

    def products(q):
        return J @ q, q, np.zeros_like(q)

    if size <= DENSE_LIMIT:
        lam, vectors = sla.eig(-J.toarray())
        return exponents_from(lam, vectors, products, omega, m, dim, complete=True, count=dim)
    sigma = shift * omega
    lu = spla.splu(sp.csc_matrix(J + sigma * sp.identity(size)), permc_spec="COLAMD")
    # A = -J_Z, B = I in the quadratic form with Delta_2 = 0: (A - sigma B)^{-1} = -(J + sigma I)^{-1}
    lam, vectors = _linear_shift_invert(lu, size, n_eigs, sigma)
    return exponents_from(lam, vectors, products, omega, m, dim, complete=False)


def _linear_shift_invert(lu, size, n_eigs, sigma):
    op = spla.LinearOperator((size, size), matvec=lambda y: -lu.solve(y), dtype=float)
    try:
        theta, vectors = spla.eigs(op, k=min(n_eigs, size - 2), which="LM", v0=np.ones(size) / np.sqrt(size))
    except spla.ArpackNoConvergence as exc:
        raise ConvergenceError(f"Hill's method (first order): shift-invert Arnoldi did not converge ({exc})") from None
    return sigma + 1.0 / theta, vectors
