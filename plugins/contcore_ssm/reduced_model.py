r"""The SSM-based reduced model of a forced mechanical system, and :func:`reduce`.

``rom = reduce(system, master=(0, 1), order=3, resonance=(1, 2))`` runs the whole pipeline of
spec ssm.md: linear spectral analysis (§1), autonomous SSM and normal-form reduced dynamics
(§2), leading-order non-autonomous part (§3), rotating-frame reduced model in polar and
Cartesian coordinates (§4; paper eq. (7)), and offers the maps back to physical space (§5).
"""

from __future__ import annotations

import logging

import numpy as np
from attrs import field, frozen

from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_model.vector_field import VectorField
from contcore_ssm.autonomous_ssm import AutonomousSSM, compute_autonomous_ssm, master_coordinates
from contcore_ssm.forced_ssm import ForcedSSM, compute_forced_ssm
from contcore_ssm.invariance import invariance_residual
from contcore_ssm.non_autonomous import forced_response_coefficient, modal_force
from contcore_ssm.physical_response import (
    PeriodicResponse,
    TorusResponse,
    full_state,
    parametrisation_coordinates,
    periodic_cycle_interpolant,
    to_complex,
)
from contcore_ssm.reduced_dynamics import ReducedDynamics
from contcore_ssm.resonance import ResonanceError, ResonantMonomial, check_resonance, resonant_coordinates
from contcore_ssm.spectrum import LinearSpectrum, linear_spectrum

logger = logging.getLogger(__name__)


@frozen(eq=False)
class ReducedModel:
    """SSM-reduced model of ``system`` over the master modes.

    Attributes
    ----------
    system : MechanicalSystem
        The full model.
    spectrum : LinearSpectrum
        Its linear modes (``spectrum.eigenvalues[master]`` are the master eigenvalues).
    master : tuple of int
        Master mode numbers (0-based, modes sorted by frequency).
    resonance : tuple of int
        Declared internal resonance ``(m_1, ..., m_M)``.
    ssm : AutonomousSSM
        Coefficients ``W_m``, ``R_m``.
    dynamics : ReducedDynamics
        Rotating-frame reduced dynamics coefficients ``beta``, ``r``.
    polar, cartesian : VectorField
        The reduced model as vector fields with parameters ``("Omega", "eps")``.
    eps : float
        Forcing amplitude of ``system`` (default ``eps`` of the maps).
    base_frequency : float
        ``Omega_0`` with ``omega_i ~ m_i Omega_0`` (the forcing resonance is at ``Omega ~ Omega_0``).
    forced : ForcedSSM or None
        Forced terms ``eps p^m`` (``1 <= |m| <= forcing_order``) of the time-periodic SSM and of the
        reduced dynamics, computed at ``Omega_ref = base_frequency``; ``None`` at leading order.
    arguments : dict
        The keyword arguments :func:`reduce` was called with besides ``system`` (``master``,
        ``order``, ``resonance``, ``gauge``, ...; ``spectrum`` is whether modes were passed in),
        so that the model can be made again from ``system`` (a saved run's rebuild specification).
    """

    system: object
    spectrum: LinearSpectrum
    master: tuple
    resonance: tuple
    ssm: AutonomousSSM
    dynamics: ReducedDynamics
    polar: VectorField
    cartesian: VectorField
    eps: float
    base_frequency: float
    forced: ForcedSSM | None = None
    arguments: dict = field(factory=dict)

    @property
    def order(self) -> int:
        """Expansion order."""
        return self.ssm.order

    @property
    def forcing_order(self) -> int:
        """Order ``k`` of the forced terms ``eps q^k`` (0: the paper's leading order)."""
        return 0 if self.forced is None else self.forced.order

    @property
    def master_eigenvalues(self) -> np.ndarray:
        """``lambda_i`` of the master modes."""
        return self.dynamics.lam.copy()

    @property
    def modal_force(self) -> np.ndarray:
        """``r_i`` (reduced forcing per unit ``eps``) of each master mode."""
        return self.dynamics.r.copy()

    @property
    def resonant_monomials(self) -> tuple:
        """All retained terms ``beta q^l conj(q)^j`` of the ``q_i`` equations, by mode then order."""
        return tuple(
            ResonantMonomial(int(i), tuple(int(e) for e in exps), complex(b))
            for i, exps, b in zip(self.dynamics.mode, self.dynamics.exponents, self.dynamics.beta)
        )

    def resonance_report(self) -> str:
        """Human-readable table of the resonant monomials and their coefficients."""
        lines = [f"resonance {self.resonance}, master modes {self.master}, order {self.order}, "
                 f"gauge {self.ssm.gauge}"]
        for term in self.resonant_monomials:
            lines.append(
                f"  q{term.mode + 1}' : order {term.order}  exponents {term.exponents}  "
                f"beta = {term.coefficient.real:+.8e} {term.coefficient.imag:+.8e}i"
            )
        if self.forced is None:
            return "\n".join(lines)
        lines.append(f"forcing order {self.forcing_order}: eps terms (per unit eps, rotating frame)")
        for i, r in enumerate(self.dynamics.r):
            if r != 0:
                lines.append(f"  q{i + 1}' : order 0  modal force r = {r.real:+.8e} {r.imag:+.8e}i")
        d = self.dynamics
        for i, exps, c in zip(d.forced_mode, d.forced_exponents, d.sigma):
            lines.append(
                f"  q{i + 1}' : order {int(exps.sum())}  exponents {tuple(int(e) for e in exps)}  "
                f"sigma = {c.real:+.8e} {c.imag:+.8e}i"
            )
        return "\n".join(lines)

    def _eps(self, eps) -> float:
        return self.eps if eps is None else float(eps)

    def forced_response_coefficient(self, Omega: float) -> np.ndarray:
        """``x_0(Omega)`` (length ``2n``), recomputed for every ``Omega`` (spec §3)."""
        phi, _, lam = master_coordinates(self.spectrum, self.master)
        return forced_response_coefficient(self.system, phi, lam, self.resonance, self.dynamics.r, Omega)

    def periodic_orbit(self, state, Omega: float, eps: float | None = None, n_samples: int = 128,
                       coordinates: str = "cartesian") -> PeriodicResponse:
        """Periodic orbit of the full system from a reduced fixed point (spec §5.1).

        Parameters
        ----------
        state : (2M,) array
            Fixed point of the reduced model in ``coordinates``.
        Omega, eps : float
            Parameters of the fixed point (``eps`` defaults to ``self.eps``).
        n_samples : int
            Number of time samples over ``[0, 2 pi / Omega]``, both ends included.
        coordinates : {"cartesian", "polar"}
        """
        eps = self._eps(eps)
        t, p, phase = self._orbit_grid(state, Omega, n_samples, coordinates)
        zt = full_state(self.ssm, self.forced_response_coefficient(Omega), eps, p, phase, self.forced)
        return PeriodicResponse(t, zt, float(Omega), eps)

    def _orbit_grid(self, state, Omega, n_samples, coordinates):
        """Times, coordinates ``p`` and forcing phases of a fixed point's orbit."""
        z = to_complex(state, coordinates)
        t = np.linspace(0.0, 2 * np.pi / Omega, n_samples)
        return t, parametrisation_coordinates(z[:, None], self.resonance, Omega * t[None, :]), Omega * t

    def torus(self, times, states, Omega: float, eps: float | None = None, period: float | None = None,
              n_phase: int = 128, coordinates: str = "cartesian") -> TorusResponse:
        """Invariant torus of the full system from a reduced limit cycle (spec §5.2).

        Parameters
        ----------
        times : (k,) array
            Sample times of the cycle, increasing.
        states : (2M, k) array
            Cycle states at ``times``.  Without ``period`` the last sample must repeat the first.
        Omega, eps : float
            Parameters of the cycle.
        period : float, optional
            ``T_s``; if given, the samples cover ``[times[0], times[0] + T_s)``.
        n_phase : int
            Samples of the forcing phase over ``[0, 2 pi / Omega]``.
        coordinates : {"cartesian", "polar"}
            Coordinates of ``states`` (Cartesian recommended; polar angles must be continuous).
        """
        eps = self._eps(eps)
        s, t, Ts, p, phase = self._torus_grid(times, states, Omega, period, n_phase, coordinates)
        zt = full_state(self.ssm, self.forced_response_coefficient(Omega), eps, p, phase, self.forced)
        return TorusResponse(s, t, zt.reshape(zt.shape[0], s.size, t.size), float(Omega), eps, Ts)

    def _torus_grid(self, times, states, Omega, period, n_phase, coordinates):
        """``(s, t, T_s, p, phase)`` on the torus grid, flattened with ``t`` fastest."""
        spline, s, Ts = periodic_cycle_interpolant(times, states, period)
        t = np.linspace(0.0, 2 * np.pi / Omega, n_phase)
        shifted = np.mod(s[:, None] + t[None, :], Ts)
        zeta = to_complex(spline(shifted.reshape(-1)), coordinates)  # (M, ns * nt)
        phase = np.tile(Omega * t, s.size)
        return s, t, Ts, parametrisation_coordinates(zeta, self.resonance, phase), phase

    def _output_series(self, outputs, p, phase, Omega, eps, x0=None) -> dict:
        """``w . x`` per named output on the samples, contracting ``W`` with ``w`` first (cheap for large n).

        ``x0`` (length ``2n``) replaces ``forced_response_coefficient(Omega)`` when given.
        """
        n = self.system.n
        x0 = (self.forced_response_coefficient(Omega) if x0 is None else np.asarray(x0))[:n]
        monomials = self.ssm.basis.evaluate(p)
        forced = None if self.forced is None else self.forced.monomials(p)[1:]
        result = {}
        for name in outputs:
            w = self.system.output_weights(name)
            harmonic = (w @ x0) if forced is None else (w @ x0) + (w @ self.forced.X[:n, 1:]) @ forced
            result[name] = ((w @ self.ssm.W[:n]) @ monomials).real + 2 * eps * (harmonic * np.exp(1j * phase)).real
        return result

    def _output_amplitudes(self, outputs, p, phase, Omega, eps) -> dict:
        """``max |w . x|`` per named output."""
        return {k: float(np.max(np.abs(v))) for k, v in self._output_series(outputs, p, phase, Omega, eps).items()}

    def fixed_point_amplitudes(self, outputs, state, Omega: float, eps: float | None = None,
                               n_samples: int = 128, coordinates: str = "cartesian") -> dict:
        """``{output: max_t |x_output(t)|}`` of the periodic orbit of a fixed point, without forming it.

        Same numbers as :meth:`amplitude` on :meth:`periodic_orbit`, at the cost of the named outputs only.
        """
        _, p, phase = self._orbit_grid(state, Omega, n_samples, coordinates)
        return self._output_amplitudes(outputs, p, phase, Omega, self._eps(eps))

    def torus_amplitudes(self, outputs, times, states, Omega: float, eps: float | None = None,
                         period: float | None = None, n_phase: int = 128, coordinates: str = "cartesian") -> dict:
        """``{output: max |x_output|}`` over the torus of a reduced cycle (see :meth:`torus`)."""
        _, _, _, p, phase = self._torus_grid(times, states, Omega, period, n_phase, coordinates)
        return self._output_amplitudes(outputs, p, phase, Omega, self._eps(eps))

    def fixed_point_output_series(self, outputs, state, Omega: float, eps: float | None = None,
                                  n_samples: int = 128, x0=None, coordinates: str = "cartesian") -> dict:
        """``{output: (n_samples,) values}`` over one forcing period (both ends included).

        ``x0`` may pass a precomputed :meth:`forced_response_coefficient` of ``Omega``.
        """
        _, p, phase = self._orbit_grid(state, Omega, n_samples, coordinates)
        return self._output_series(outputs, p, phase, Omega, self._eps(eps), x0)

    def torus_output_series(self, outputs, times, states, Omega: float, eps: float | None = None,
                            period: float | None = None, n_phase: int = 128, x0=None,
                            coordinates: str = "cartesian") -> dict:
        """``{output: (cycle samples, n_phase) values}`` on the torus grid of :meth:`torus`."""
        s, t, _, p, phase = self._torus_grid(times, states, Omega, period, n_phase, coordinates)
        series = self._output_series(outputs, p, phase, Omega, self._eps(eps), x0)
        return {k: v.reshape(s.size, t.size) for k, v in series.items()}

    def trajectory(self, times, states, Omega: float, eps: float | None = None,
                   coordinates: str = "cartesian") -> np.ndarray:
        """Full states ``(2n, k)`` along a reduced trajectory sampled at ``times`` (any times).

        ``z(t) = W(p(t)) + eps X_0(Omega t)`` with ``q_i(t) = zeta_i(t) e^{i m_i Omega t}``: the
        prediction of a full-system trajectory (chaotic, quasi-periodic or transient) by the ROM.
        """
        eps = self._eps(eps)
        times = np.asarray(times, dtype=float)
        z = to_complex(states, coordinates)
        p = parametrisation_coordinates(z, self.resonance, Omega * times)
        return full_state(self.ssm, self.forced_response_coefficient(Omega), eps, p, Omega * times)

    def poincare_points(self, states, Omega: float, eps: float | None = None,
                        coordinates: str = "cartesian") -> np.ndarray:
        """Full states on the section ``t = 0 mod 2 pi / Omega`` of reduced states sampled there (spec §5.3).

        ``states`` (2M, k) are reduced states at times ``t_k = k 2 pi / Omega`` (e.g. a stroboscopic
        sequence of a reduced trajectory, or a cycle at any times for its torus' curve).
        """
        eps = self._eps(eps)
        z = to_complex(np.asarray(states).reshape(np.shape(states)[0], -1), coordinates)
        phase = np.zeros(z.shape[1])
        p = parametrisation_coordinates(z, self.resonance, phase)
        return full_state(self.ssm, self.forced_response_coefficient(Omega), eps, p, phase, self.forced)

    def amplitude(self, output: str, response) -> float:
        """``max |w . x|`` over all samples of a :class:`PeriodicResponse` or :class:`TorusResponse`.

        ``output`` is a named output of the system (e.g. ``"x1"``).
        """
        w = self.system.output_weights(output)
        x = response.z[: self.system.n]
        return float(np.max(np.abs(np.tensordot(w, x, axes=(0, 0)))))

    def invariance_residual(self, radius: float, n_samples: int = 16, seed: int = 0) -> float:
        """Relative invariance residual at ``|q_i| = radius`` (see :mod:`contcore_ssm.invariance`)."""
        return invariance_residual(self.system, self.ssm, radius, n_samples, seed)

    #: Largest relative distance ``|Omega - Omega_0| / Omega_0`` of a forcing frequency from the
    #: base frequency at which the ROM is started (the paper sweeps about 30%).
    MAX_DETUNING = 0.5

    def _check_forcing_frequency(self, Omega) -> None:
        base = self.base_frequency
        if not np.isfinite(Omega) or abs(Omega - base) > self.MAX_DETUNING * base:
            raise ResonanceError(
                f"`Omega` = {Omega!r} is far from the master frequencies: the declared resonance "
                f"{self.resonance} puts the forcing near Omega_0 = {base:.6g}, and the ROM is only "
                f"started within {self.MAX_DETUNING:.0%} of it; choose Omega in "
                f"[{(1 - self.MAX_DETUNING) * base:.4g}, {(1 + self.MAX_DETUNING) * base:.4g}] or other master modes"
            )

    def initial_fixed_point(self, Omega: float, eps: float | None = None, guess=None, tol: float = 1e-12,
                            max_iter: int = 50) -> np.ndarray:
        """Cartesian fixed point of the reduced model at ``(Omega, eps)`` by damped Newton (spec §4.4).

        Starts from ``guess`` or from the linear response ``z_i = -eps r_i / (lambda_i - i m_i Omega)``.
        Raises :class:`~contcore.errors.ConvergenceError` (with the residual history) on failure.
        """
        eps = self._eps(eps)
        self._check_forcing_frequency(Omega)
        p = np.array([Omega, eps], dtype=float)
        if guess is None:
            detune = self.dynamics.lam - 1j * np.asarray(self.resonance) * Omega
            z = -eps * self.dynamics.r / detune
            x = np.empty(2 * z.size)
            x[0::2], x[1::2] = z.real, z.imag
        else:
            x = np.array(guess, dtype=float)
        field = self.cartesian
        res = field.rhs(x, p)
        history = [float(np.linalg.norm(res))]
        for _ in range(max_iter):
            if history[-1] <= tol * max(1.0, float(np.linalg.norm(x))):
                return x
            step = np.linalg.solve(field.jacobian_x(x, p), -res)
            x, res = _backtrack(field, p, x, step, history[-1])
            history.append(float(np.linalg.norm(res)))
        if history[-1] <= tol * max(1.0, float(np.linalg.norm(x))):
            return x
        raise ConvergenceError(
            f"initial_fixed_point: Newton did not converge at Omega = {Omega}, eps = {eps} "
            f"(residual {history[-1]:.3e}); give a `guess` or start nearer the linear regime",
            tuple(history),
        )


def _backtrack(field, p, x, step, norm0):
    """Halve the Newton step until the residual decreases; the full step if none does."""
    damping = 1.0
    while damping > 1e-3:
        trial = x + damping * step
        trial_res = field.rhs(trial, p)
        if np.linalg.norm(trial_res) < norm0:
            return trial, trial_res
        damping /= 2
    return x + step, field.rhs(x + step, p)


def reduce(system, master, order: int, resonance=None, *, formulation: str = "second", reltol: float = 0.5,
           frequency_tol: float = 0.05, spectrum: LinearSpectrum | None = None,
           spectral_method: str = "auto", use_symmetry: bool = True, forcing_order: int = 0,
           gauge: str = "normal-form") -> ReducedModel:
    """SSM reduction of a forced mechanical system over ``master`` modes.

    Parameters
    ----------
    system : MechanicalSystem
        The full model ``M x'' + C x' + K x + f(x, x') = eps f_ext(Omega t)``.
    master : sequence of int
        Master modes, 0-based positions in the frequency-sorted spectrum.
    order : int
        Expansion order ``q >= 1`` of the autonomous SSM.
    resonance : sequence of int, optional
        Internal resonance ``(m_1, ..., m_M)``: ``omega_i ~ m_i Omega``; default all ones (1:1:...).
    formulation : {"second", "first"}
        Homological solves in ``n x n`` second-order or ``2n x 2n`` first-order form.
    reltol : float
        Tolerance of the undeclared-inner-resonance check (spec §2.3).
    frequency_tol : float
        Allowed relative detuning of the declared resonance.
    spectrum : LinearSpectrum, optional
        Precomputed modes; computed by :func:`linear_spectrum` otherwise.
    spectral_method : str
        ``method`` of :func:`linear_spectrum`.
    use_symmetry : bool
        Exploit conjugate symmetry (half the solves).
    forcing_order : int
        Order ``k`` in ``p`` of the forced part ``eps X(p, Omega t)``, ``eps S(p, Omega t)``
        (:mod:`contcore_ssm.forced_ssm`); ``0`` is the paper's leading order (constant modal force),
        at most ``order - 1``.
    gauge : {"normal-form", "ssmtool"}
        Gauge of the resonant homological solves (spec §2.4, :mod:`contcore_ssm.homological`):
        ``"normal-form"`` (``u_i^* B W_m = 0``) or ``"ssmtool"`` (SSMTool's, hence the paper's:
        Euclidean minimum-norm ``W_m`` at exact resonance).  The gauge changes the coefficients
        from order 3 on, and the predictions by the truncation error.

    Returns
    -------
    ReducedModel
    """
    master = tuple(int(i) for i in np.atleast_1d(master))
    if len(master) == 0 or len(set(master)) != len(master) or min(master) < 0:
        raise ProblemSpecError(f"reduce: `master` = {master} must be distinct non-negative mode numbers")
    if int(order) != order or order < 1:
        raise ProblemSpecError(f"reduce: `order` = {order!r} must be an integer >= 1")
    if int(forcing_order) != forcing_order or not 0 <= forcing_order <= order - 1:
        raise ProblemSpecError(
            f"reduce: `forcing_order` = {forcing_order!r} must be an integer in [0, order - 1] = "
            f"[0, {order - 1}]: the forced terms of order k meet W of order k + 1"
        )
    if formulation not in ("second", "first"):
        raise ProblemSpecError(f"reduce: `formulation` = {formulation!r}; use 'second' or 'first'")
    resonance = tuple(int(m) for m in (resonance if resonance is not None else (1,) * len(master)))
    if len(resonance) != len(master) or 1 not in resonance:
        raise ProblemSpecError(
            f"reduce: `resonance` = {resonance} must give one m_i per master mode {master} with some "
            "m_i = 1: the forcing frequency Omega is near omega_i / m_i and drives the modes with m_i = 1"
        )
    given_spectrum = spectrum is not None
    if spectrum is None:
        # exactly the modes up to the highest master: clustered extra modes only slow ARPACK down
        spectrum = linear_spectrum(system, n_modes=max(master) + 1, method=spectral_method)
    if max(master) >= spectrum.n_modes:
        raise ProblemSpecError(
            f"reduce: `master` = {master} but only {spectrum.n_modes} underdamped modes were computed"
        )
    _check_stable_origin(spectrum.eigenvalues, master)
    base = check_resonance(spectrum.frequencies[list(master)], resonance, frequency_tol)
    ssm = compute_autonomous_ssm(system, spectrum, master, resonance, int(order), formulation=formulation,
                                 use_symmetry=use_symmetry, reltol=reltol, gauge=gauge)
    _, theta, _ = master_coordinates(spectrum, master)
    forced = None
    if forcing_order != 0:
        forced = compute_forced_ssm(system, spectrum, master, ssm, int(forcing_order), base, formulation=formulation)
    dynamics = _reduced_dynamics(ssm, spectrum.eigenvalues[list(master)], resonance,
                                 modal_force(system, theta, resonance), forced)
    polar, cartesian = dynamics.vector_fields(system.name)
    logger.info("reduced %s over modes %s to order %d (forcing order %d)", system.name, master, order,
                forcing_order)
    arguments = {"master": list(master), "order": int(order), "resonance": list(resonance), "gauge": gauge,
                 "forcing_order": int(forcing_order), "formulation": formulation, "reltol": reltol,
                 "frequency_tol": frequency_tol, "spectral_method": spectral_method, "use_symmetry": use_symmetry,
                 "spectrum": given_spectrum}
    return ReducedModel(system, spectrum, master, resonance, ssm, dynamics, polar, cartesian,
                        float(system.eps), base, forced, arguments)


def _check_stable_origin(eigenvalues, master) -> None:
    """Raise if a computed mode up to the highest master grows (``Re lambda > 0``).

    The SSM is the invariant manifold tangent to a spectral subspace of a stable origin
    (paper, Section 2); ``Re lambda = 0`` (conservative backbones, Lyapunov subcentre
    manifolds) is admitted, growth beyond round-off ``1e-12 |lambda|`` is not.
    """
    lam = np.asarray(eigenvalues)
    growing = np.flatnonzero(lam.real > 1e-12 * np.abs(lam))
    if growing.size:
        k = int(growing[0])
        raise ProblemSpecError(
            f"reduce: the origin is not asymptotically stable: mode {k} has eigenvalue "
            f"{complex(lam[k]):.6g} with Re > 0 (`master` = {tuple(master)}); "
            "check the signs of C and K (the damping must be positive)"
        )


def _reduced_dynamics(ssm: AutonomousSSM, lam, resonance, r, forced=None) -> ReducedDynamics:
    """Collect the resonant terms of the ``q_i`` rows of ``R`` (orders >= 2) and the forced terms."""
    basis = ssm.basis
    mode, exps, beta = [], [], []
    for i in range(len(resonance)):
        for col in np.flatnonzero(basis.orders >= 2):
            if 2 * i in resonant_coordinates(basis.indices[col], ssm.nu):
                mode.append(i)
                exps.append(basis.indices[col])
                beta.append(ssm.R[2 * i, col])
    exps = np.asarray(exps, dtype=np.int64).reshape(-1, basis.l)
    if forced is None:
        return ReducedDynamics(lam, resonance, exps, mode, beta, r)
    forced_mode, forced_exps, sigma = forced.rotating_terms()
    return ReducedDynamics(lam, resonance, exps, mode, beta, r, forced_exps, forced_mode, sigma)
