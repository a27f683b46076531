r"""The continuation problem of a forced periodic orbit by harmonic balance.

Unknowns ``u = (X / L, Omega, eps)``: the Fourier coefficients of :mod:`contcore_hb.fourier`
divided by a length scale ``L`` (so that arclength steps weigh amplitude and frequency
comparably, spec harmonic_balance.md §1 "Continuation"), and the parameters ``Omega``,
``eps``.  The zero function ``hb.balance`` is the residual of
:class:`~contcore_hb.balance.HarmonicBalance` divided by ``L k_ref`` (``k_ref`` the largest
diagonal entry of ``K``: the equations become dimensionless, of the size of ``X / L``) with
its analytic sparse Jacobian; for large models (``solver="factorised"``) the bordered
Jacobian is solved by GMRES preconditioned with the one LU per orbit that Hill's method uses
(:mod:`contcore_hb.factorisation`), or (``solver="matrix-free"``) from products and a
mean-tangent preconditioner (:mod:`contcore_hb.linearisation`).  The forcing fixes the
phase, so there is no phase condition.

The test function ``hb.stability`` computes the Floquet exponents by Hill's method
(:mod:`contcore_hb.hill`) and records per point

* ``n_unstable``, ``multipliers`` (``2 n`` when complete, else ``n_eigs`` padded with NaN),
  ``hill.residual`` (largest eigenpair residual), ``hill.complete``;
* ``hb.top``: the relative size of the highest harmonic, ``|(c_H, s_H)| / |X|`` (the
  convergence indicator in ``H``);
* ``amp.<output>``: ``max_t |w . x(t)|`` for every output of the system.

Events: PD, SN, NS.  With all ``2 n`` multipliers the tests are those of collocation
(:func:`contcore_model.bifurcation_tests`); with the exponents near the shift only, the largest
real part of each kind (:func:`contcore_hb.hill.crossing_tests`), and a located event is kept
only if an exponent of its kind lies on the imaginary axis there.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from attrs import field, frozen
from attrs.validators import in_

from contcore.errors import ProblemSpecError
from contcore.problem import Problem, ProblemBuilder
from contcore_hb.balance import HarmonicBalance
from contcore_hb.factorisation import BalanceFactorisation
from contcore_hb.fourier import peak
from contcore_hb.hill import crossing_kinds, crossing_tests, hill_exponents, hill_exponents_matrix_free
from contcore_hb.linearisation import Linearisation
from contcore_model.cycle_stability import CycleStability, bifurcation_tests
from contcore_model.periodic_orbit_method import PeriodicOrbitMethod

#: Larger problems (``n (2 H + 1)`` unknowns) are solved with one factorisation per orbit by default.
FACTORISED_LIMIT = 5000
#: The linear algebra of a balance problem (:class:`BalanceSpec`).
SOLVERS = ("assembled", "factorised", "matrix-free")
#: A partial-spectrum event is kept if an exponent of its kind has ``|Re lambda| / Omega`` below this.
ON_AXIS_TOL = 1e-5


@frozen(kw_only=True, eq=False)
class BalanceSpec:
    """Everything but the solution that defines a harmonic-balance orbit problem.

    Parameters
    ----------
    balance : HarmonicBalance
        System and Fourier basis.
    length : float
        Scale ``L`` of the coefficients (units of ``x``).
    unstable_tol : float
        A multiplier counts as unstable if ``|mu| > 1 + unstable_tol``.
    n_eigs, shift : int, float
        Shift-invert Hill eigenvalues of large models: the ``n_eigs`` nearest ``shift Omega``
        (:func:`contcore_hb.hill.hill_exponents`).  The shift is off 0, where ``Q(0) = J_X`` is
        singular at every fold.
    solver : {"assembled", "factorised", "matrix-free"}
        ``"assembled"``: the sparse ``J_X`` factorised by the kernel at every Newton iteration
        and dense or shift-invert Hill (:func:`contcore_hb.hill.hill_exponents`);
        ``"factorised"``: one LU of ``Q(sigma)`` per orbit in a nested-dissection order, for
        Hill and as the preconditioner of the corrector (:mod:`contcore_hb.factorisation`);
        ``"matrix-free"``: products and the mean-tangent preconditioner, GMRES everywhere
        (:mod:`contcore_hb.linearisation`).
    name : str
        Problem name.
    """

    balance: HarmonicBalance
    length: float = 1.0
    unstable_tol: float = 1e-6
    n_eigs: int = 12
    shift: float = 1e-3
    solver: str = field(default="assembled", validator=in_(SOLVERS))
    name: str = "hb"

    @property
    def force_scale(self) -> float:
        """``L k_ref``: the residual's divisor."""
        K = self.balance.system.K
        diag = K.diagonal() if sp.issparse(K) else np.diag(K)
        return self.length * float(np.max(np.abs(diag)))

    def split(self, v: np.ndarray):
        """``(X, Omega, eps)`` of ``v = (X / L, Omega, eps)``."""
        return self.balance.coefficients(v[:-2]) * self.length, float(v[-2]), float(v[-1])


def linear_coefficients(system, omega: float, eps: float) -> np.ndarray:
    """First-harmonic coefficients of the linear forced response, ``(3, n)`` (``c_0 = 0``).

    ``(K - Omega^2 M + i Omega C) Z = eps (a_c - i a_s)`` and
    ``x = Re(Z e^{i tau}) = Re Z cos tau - Im Z sin tau``.
    """
    M, C, K = (sp.csc_matrix(a) for a in (system.M, system.C, system.K))
    Z = spla.spsolve(sp.csc_matrix(K - omega**2 * M + 1j * omega * C), eps * system.forcing.complex_amplitude())
    return np.stack([np.zeros(system.n), Z.real, -Z.imag])


def harmonic_balance_orbit(system, omega: float, eps: float | None = None, *, harmonics: int = 7,
                           samples: int | None = None, coefficients: np.ndarray | None = None,
                           length: float = 1.0, unstable_tol: float = 1e-6, n_eigs: int = 12,
                           shift: float = 1e-3, solver: str | None = None, name: str = "hb") -> Problem:
    """The harmonic-balance problem of a forced orbit of ``system`` at ``Omega = omega``.

    Parameters
    ----------
    system : MechanicalSystem
        The forced system (second-order form).
    omega : float
        Start frequency ``Omega``.
    eps : float or None
        Forcing amplitude (default ``system.eps``).
    harmonics, samples : int
        ``H`` and ``N`` (default alias-free ``N = (d + 1) H + 1`` for degree ``d``).
    coefficients : (m', n) array or None
        Start coefficients in the layout of :mod:`contcore_hb.fourier` with any number of
        harmonics (truncated or zero-padded to ``H``); default the linear forced response.
    length : float
        Scale ``L`` of the coefficients in the unknowns.
    solver : str or None
        See :class:`BalanceSpec`; default ``"factorised"`` above :data:`FACTORISED_LIMIT`
        unknowns, else ``"assembled"``.
    unstable_tol, n_eigs, shift, name
        See :class:`BalanceSpec`.
    """
    eps = float(system.eps if eps is None else eps)
    if not omega > 0 or not np.isfinite(omega):
        raise ProblemSpecError(f"harmonic_balance_orbit: `omega` = {omega!r} must be positive")
    if not length > 0:
        raise ProblemSpecError(f"harmonic_balance_orbit: `length` = {length!r} must be positive")
    balance = HarmonicBalance.of(system, harmonics, samples)
    m = balance.basis.size
    start = linear_coefficients(system, omega, eps) if coefficients is None else np.asarray(coefficients, float)
    if start.ndim != 2 or start.shape[1] != system.n or start.shape[0] % 2 != 1:
        raise ProblemSpecError(
            f"harmonic_balance_orbit: `coefficients` must have shape (2 H' + 1, n = {system.n}), got {start.shape}")
    X = np.zeros((m, system.n))
    X[: min(m, start.shape[0])] = start[:m]
    if solver is None:
        solver = "factorised" if balance.size > FACTORISED_LIMIT else "assembled"
    if solver not in SOLVERS:
        raise ProblemSpecError(f"harmonic_balance_orbit: `solver` = {solver!r} must be one of {SOLVERS}")
    spec = BalanceSpec(balance=balance, length=float(length), unstable_tol=unstable_tol, n_eigs=int(n_eigs),
                       shift=float(shift), solver=solver, name=name)
    return balance_problem(spec, X, omega, eps)


def balance_problem(spec: BalanceSpec, X: np.ndarray, omega: float, eps: float) -> Problem:
    """Build the problem of the module docstring from coefficients ``X`` ``(m, n)``."""
    balance = spec.balance
    scale = spec.force_scale
    b = ProblemBuilder(name=spec.name)
    ix = b.add_unknowns("hb.X", np.asarray(X, float).ravel() / spec.length)
    ip = b.add_unknowns("hb.p", [omega, eps])
    iall = np.concatenate([ix, ip])

    def residual(v, d):
        Xv, w, e = spec.split(v)
        return balance.residual(Xv, w, e).ravel() / scale

    def jacobian(v, d):
        Xv, w, e = spec.split(v)
        jx, d_omega, d_eps = balance.jacobian(Xv, w, e)
        return sp.hstack([jx * (spec.length / scale), sp.csr_array(np.column_stack([d_omega, d_eps]) / scale)],
                         format="csr")

    if spec.solver == "matrix-free":
        linearised = _LastLinearisation(spec)

        def jvp(v, w, d):
            lin, X = linearised.at(v)
            out = (lin.apply(balance.coefficients(w[:-2]) * spec.length) + lin.d_omega(X) * w[-2]
                   - balance.external(1.0) * w[-1])
            return out.ravel() / scale

        def preconditioner(v, d):
            lin, _ = linearised.at(v)
            return np.arange(balance.size), lambda r: (lin.precondition(balance.coefficients(r) * scale)
                                                       / spec.length).ravel()

        b.add_zero("hb.balance", residual, iall, dim=balance.size, jvp=jvp, preconditioner=preconditioner)
        exponents = _LastExponents(lambda v: exponents_at(spec, v))
    else:
        b.add_zero("hb.balance", residual, iall, dim=balance.size, jac=jacobian)
        if spec.solver == "factorised":
            factorisation = BalanceFactorisation(spec, "hb.balance")
            b.set_linear_solver(factorisation)
            exponents = factorisation.exponents
        else:
            exponents = _LastExponents(lambda v: exponents_at(spec, v))
    b.add_parameters(("Omega", "eps"), ip)
    orbit = HarmonicBalanceOrbit(spec=spec, exponents=exponents)
    orbit.add_floquet_test(b, "hb.stability", iall, data=orbit)
    b.set_metadata("hb.harmonics", balance.basis.harmonics)
    b.set_metadata("hb.samples", balance.basis.samples)
    b.set_metadata("hb.length", spec.length)
    b.set_metadata("hb.n", balance.n)
    return b.build()


class _LastLinearisation:
    """The :class:`Linearisation` at the last ``v`` asked for (the corrector asks many times per point)."""

    def __init__(self, spec: BalanceSpec):
        self.spec, self.key, self.value = spec, None, None

    def at(self, v: np.ndarray):
        key = np.asarray(v, float).tobytes()
        if key != self.key:
            X, omega, _ = self.spec.split(v)
            self.key, self.value = key, (Linearisation(self.spec.balance, X, omega), X)
        return self.value


class _LastExponents:
    """The Hill exponents at the last ``v`` asked for (the test and its classification ask twice)."""

    def __init__(self, compute):
        self.compute, self.key, self.value = compute, None, None

    def __call__(self, v: np.ndarray):
        key = np.asarray(v, float).tobytes()
        if key != self.key:
            self.key, self.value = key, self.compute(v)
        return self.value


def exponents_at(spec: BalanceSpec, v: np.ndarray):
    """:class:`~contcore_hb.hill.HillExponents` of the orbit ``v = (X / L, Omega, eps)``."""
    X, omega, _ = spec.split(v)
    if spec.solver == "factorised":
        return BalanceFactorisation(spec, "hb.balance").exponents(v)
    if spec.solver == "matrix-free":
        return hill_exponents_matrix_free(Linearisation(spec.balance, X, omega), omega, spec.balance.basis.size,
                                          spec.balance.n, n_eigs=spec.n_eigs, shift=spec.shift * omega)
    d2, d1, d0 = spec.balance.hill_matrices(X, omega)
    return hill_exponents(d2, d1, d0, omega, spec.balance.basis.size, spec.balance.n, n_eigs=spec.n_eigs,
                          shift=spec.shift * omega)


def top_harmonic(X: np.ndarray) -> float:
    """``|(c_H, s_H)| / |X|``: the convergence indicator in the number of harmonics."""
    total = np.linalg.norm(X)
    return float(np.linalg.norm(X[-2:]) / total) if total > 0 else 0.0


@frozen(kw_only=True, eq=False)
class HarmonicBalanceOrbit(PeriodicOrbitMethod):
    """Harmonic balance's side of the periodic-orbit interface (:mod:`contcore_model.periodic_orbit_method`).

    The multipliers are ``exp(lambda T)`` of Hill's exponents (:mod:`contcore_hb.hill`).  With
    the whole spectrum the shared test functions of the multipliers decide PD/SN/NS; with the
    ``n_eigs`` exponents nearest the shift only (large models) the tests are the crossings
    of those exponents (:func:`~contcore_hb.hill.crossing_tests`), and a located event is
    kept only if an exponent of its kind lies on the imaginary axis there
    (``|Re lambda| / Omega <`` :data:`ON_AXIS_TOL`).

    Parameters
    ----------
    spec : BalanceSpec
    exponents : callable
        ``v -> HillExponents`` of the orbit ``v = (X / L, Omega, eps)`` (memoised by the problem).
    """

    spec: BalanceSpec
    exponents: object
    method = "harmonic-balance"

    @property
    def unstable_tol(self) -> float:
        """``spec.unstable_tol``."""
        return self.spec.unstable_tol

    def multipliers(self, v: np.ndarray) -> np.ndarray:
        """The multipliers of Hill's exponents (those nearest the shift for a partial spectrum)."""
        return self.exponents(v).multipliers

    def period(self, v: np.ndarray) -> float:
        """``2 pi / Omega`` [time units of the model]."""
        return 2.0 * np.pi / self.spec.split(v)[1]

    def initial_state(self, v: np.ndarray) -> np.ndarray:
        """``(x(0), x'(0))`` at forcing phase 0: ``x(0) = c_0 + sum_k c_k``,
        ``x'(0) = Omega sum_k k s_k``."""
        X, omega, _ = self.spec.split(v)
        k = self.spec.balance.basis.wavenumbers
        return np.concatenate([X[0] + X[1::2].sum(axis=0), omega * (k[2::2, None] * X[2::2]).sum(axis=0)])

    def stability(self, v: np.ndarray) -> CycleStability:
        """The multipliers (NaN-padded to ``2 n``, or to ``n_eigs`` for a partial spectrum),
        the count of unstable ones, and the columns ``hill.residual``, ``hill.complete``,
        ``hb.top`` (:func:`top_harmonic`) and ``amp.<output>``."""
        spec, hill = self.spec, self.exponents(v)
        X, omega, _ = spec.split(v)
        size = 2 * spec.balance.n if hill.complete else spec.n_eigs
        mu = np.full(size, np.nan + 0j)
        mu[: min(size, hill.multipliers.size)] = hill.multipliers[:size]
        columns = {"hill.residual": float(np.max(hill.residuals)), "hill.complete": hill.complete,
                   "hb.top": top_harmonic(X)}
        system = spec.balance.system
        for out in system.outputs:
            columns[f"amp.{out}"] = peak(X @ system.output_weights(out))
        return CycleStability(multipliers=mu, n_unstable=hill.count_unstable(spec.unstable_tol),
                              tests=(bifurcation_tests(hill.multipliers) if hill.complete
                                     else crossing_tests(hill.exponents, omega)),
                              columns=columns)

    def classify(self, v: np.ndarray, event: str) -> str | None:
        """The shared classification with the whole spectrum; with a partial one, an event
        whose kind has an exponent on the imaginary axis here."""
        hill = self.exponents(v)
        if hill.complete:
            return CycleStability.of(hill.multipliers, self.spec.unstable_tol).classify(event)
        omega = self.spec.split(v)[1]
        kinds = crossing_kinds(hill.exponents, omega)
        on_axis = np.abs(hill.exponents.real) / omega < ON_AXIS_TOL
        return event if np.any(on_axis & (kinds == event)) else None
