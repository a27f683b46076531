r"""How far a Newmark shooting orbit is from the harmonic-balance orbit at the same ``Omega``.

Two full-system methods trace the FRC-PO of a finite-element model (paper Appendix, Fig.
verify PO_z1z2): Newmark shooting (:func:`contcore_dynamics.krylov_shooting.shoot_krylov`, ``N``
steps per period ``T = 2 pi / Omega``) and harmonic balance (:mod:`contcore_hb`, ``H``
harmonics).  Their orbits differ by the two truncation errors.  Harmonic balance converges
spectrally in ``H`` for an analytic orbit; Newmark's average-acceleration rule is of second
order, ``z_N - z = c h^2 + O(h^4)`` with ``h = T / N`` (for a linear mode of frequency
``omega`` the discrete frequency is ``omega (1 - (omega h)^2 / 12 + ...)``, the period
elongation of the trapezoidal rule).  With ``H`` large enough that its error is far below
``c h^2``, the differences at ``N`` and ``2 N`` steps fall by 4, and the order estimate

.. math:: p = \log_2 \frac{|q_N - q_{HB}|}{|q_{2N} - q_{HB}|}

is 2 (``q`` the state at forcing phase 0 or an output's amplitude).  Richardson's
extrapolation ``(4 q_{2N} - q_N) / 3`` then removes the ``h^2`` term.  This is what "the two
agree to the Newmark discretisation error" means, measured.

The orbit's amplitude ``max_t |y(t)|`` is taken from the trigonometric interpolant of the
``N`` Newmark samples (:func:`contcore_hb.peak`), so that the sampling of the period adds
no error of its own to Newmark's.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.atlas import continuation
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore.settings import Settings
from contcore_dynamics.krylov_shooting import shoot_krylov
from contcore_hb import FourierBasis, harmonic_balance_orbit, peak

#: The fixed-``Omega`` correction of a harmonic-balance orbit: the atlas's start point only.
_START_ONLY = Settings(max_steps=0, newton_tol=1e-11, krylov_rtol=1e-10, max_krylov=200)


@frozen(kw_only=True)
class HarmonicBalancePoint:
    """A harmonic-balance orbit corrected at a fixed ``Omega``.

    Parameters
    ----------
    harmonics : int
        ``H``.
    coefficients : (2 H + 1, n) array
        Fourier coefficients ``(c_0, c_1, s_1, ..., c_H, s_H)`` of ``x(tau)``, ``tau = Omega t``.
    state : (2 n,) array
        ``(x(0), x'(0))`` at forcing phase 0.
    amplitude : float
        ``max_t |y(t)|`` of the output.
    top : float
        ``hb.top``: the relative size of the highest harmonic (the truncation indicator).
    n_unstable : int
        Unstable Floquet multipliers by Hill's method.
    """

    harmonics: int
    coefficients: np.ndarray = field(eq=False)
    state: np.ndarray = field(eq=False)
    amplitude: float
    top: float
    n_unstable: int


@frozen(kw_only=True)
class NewmarkCheck:
    """Shooting orbits at ``N`` steps per period against harmonic balance at one ``Omega``.

    Parameters
    ----------
    omega : float
        ``Omega`` [rad / time unit].
    output : str
        The output whose amplitude is compared.
    balance : tuple of HarmonicBalancePoint
        In the order of the harmonics asked for; the last is the reference.
    steps : tuple of int
        Newmark steps per period, increasing.
    amplitudes : tuple of float
        The shooting orbits' amplitudes of ``output``.
    states : tuple of (2 n,) arrays
        Their states at forcing phase 0.
    newton_residuals : tuple of float
        The final scaled residual of each shooting orbit (its convergence, far below the
        differences measured).
    """

    omega: float
    output: str
    balance: tuple
    steps: tuple
    amplitudes: tuple
    states: tuple = field(eq=False)
    newton_residuals: tuple

    @property
    def reference(self) -> HarmonicBalancePoint:
        """The harmonic-balance orbit of the most harmonics asked for (the last)."""
        return self.balance[-1]

    def _scale(self) -> np.ndarray:
        n = self.reference.state.size // 2
        return np.concatenate([np.ones(n), np.full(n, 1.0 / self.omega)])

    @property
    def state_differences(self) -> np.ndarray:
        """``|D (z_N - z_HB)| / |D z_HB|`` per ``N``, ``D = diag(1, 1 / Omega)`` (both parts in the
        displacement's unit)."""
        D = self._scale()
        ref = D * self.reference.state
        return np.array([np.linalg.norm(D * z - ref) / np.linalg.norm(ref) for z in self.states])

    @property
    def amplitude_differences(self) -> np.ndarray:
        """``(A_N - A_HB) / A_HB`` per ``N`` (signed)."""
        ref = self.reference.amplitude
        return (np.asarray(self.amplitudes) - ref) / ref

    @property
    def orders(self) -> np.ndarray:
        """Order estimates ``log(d_i / d_{i+1}) / log(N_{i+1} / N_i)`` of consecutive step counts,
        from the state differences."""
        d, n = self.state_differences, np.asarray(self.steps, float)
        return np.log(d[:-1] / d[1:]) / np.log(n[1:] / n[:-1])

    @property
    def extrapolated_amplitude(self) -> float:
        """Richardson's ``A_N2 + (A_N2 - A_N1) / ((N2 / N1)^2 - 1)`` of the two finest orbits."""
        (n1, n2), (a1, a2) = self.steps[-2:], self.amplitudes[-2:]
        return float(a2 + (a2 - a1) / ((n2 / n1) ** 2 - 1.0))

    def balance_differences(self) -> np.ndarray:
        """``|D (z_HB(H) - z_HB(H_max))| / |D z_HB(H_max)|`` per harmonic count (the last is 0)."""
        D = self._scale()
        ref = D * self.reference.state
        return np.array([np.linalg.norm(D * b.state - ref) / np.linalg.norm(ref) for b in self.balance])


def balance_at(system, omega: float, harmonics: int, *, coefficients=None, eps: float | None = None,
               output: str, length: float = 1.0, n_eigs: int = 8, solver: str | None = None) -> HarmonicBalancePoint:
    """The harmonic-balance orbit at ``Omega = omega`` (``Omega`` fixed), by the atlas's corrector.

    Raises :class:`~contcore.errors.ConvergenceError` where the corrector does not converge at
    that ``Omega`` (the atlas then corrects the start elsewhere on the curve).

    ``coefficients`` (any number of harmonics) start Newton: near a large orbit give a
    converged neighbour (e.g. a point of a stored :func:`contcore_hb.frc_po_hb` run);
    default the linear forced response.  ``length``, ``n_eigs`` and ``solver`` as in
    :func:`contcore_hb.harmonic_balance_orbit`.
    """
    problem = harmonic_balance_orbit(system, omega, eps, harmonics=harmonics, coefficients=coefficients,
                                     length=length, n_eigs=n_eigs, solver=solver)
    point = continuation(problem, ("Omega",), settings=_START_ONLY)
    corrected = float(point.column("Omega")[0])
    if abs(corrected - omega) > 1e-12 * abs(omega):
        # the atlas corrects a start it cannot reach at fixed Omega on a generic hyperplane
        raise ConvergenceError(f"harmonic balance (H = {harmonics}) did not converge at the fixed Omega = {omega} "
                               f"(the start point was corrected to Omega = {corrected}); start from a closer orbit "
                               "(`coefficients` of a converged neighbour)")
    v = np.asarray(point.solutions[0], float)
    X = v[:-2].reshape(-1, system.n) * length
    k = np.arange(1, harmonics + 1)
    state = np.concatenate([X[0] + X[1::2].sum(axis=0), omega * (k[:, None] * X[2::2]).sum(axis=0)])
    return HarmonicBalancePoint(harmonics=int(harmonics), coefficients=X, state=state,
                                amplitude=float(point.column(f"amp.{output}")[0]),
                                top=float(point.column("hb.top")[0]), n_unstable=int(point.column("n_unstable")[0]))


def newmark_check(system, omega: float, *, steps=(100, 200), harmonics=(15,), output: str,
                  coefficients=None, eps: float | None = None, length: float = 1.0, n_eigs: int = 8,
                  solver: str | None = None, tol: float = 1e-12, krylov_rtol: float = 1e-8,
                  max_krylov: int = 100) -> NewmarkCheck:
    """Harmonic balance with each of ``harmonics`` and Newmark shooting with each of ``steps``
    at one ``Omega`` (module docstring).

    Parameters
    ----------
    system : MechanicalSystem
        The full model.
    omega : float
        Forcing frequency (fixed).
    steps : tuple of int
        Newmark steps per period, increasing (e.g. ``(N, 2 N)``).
    harmonics : tuple of int
        Harmonic counts, increasing; the last is the reference of the differences and its orbit
        starts the shooting Newton iterations; each count starts from the previous one's
        coefficients.
    output : str
        Output whose amplitude is compared.
    coefficients : array or None
        Start of the first harmonic balance (:func:`balance_at`).
    tol, krylov_rtol, max_krylov
        Of :func:`~contcore_dynamics.krylov_shooting.shoot_krylov` (``tol`` far below the
        differences: the default ``1e-12`` relative).

    Raises
    ------
    ProblemSpecError
        For steps or harmonics that are not increasing positive integers, or an unknown output.
    """
    steps, harmonics = tuple(int(s) for s in steps), tuple(int(h) for h in harmonics)
    for name, values in (("steps", steps), ("harmonics", harmonics)):
        if not values or min(values) < 1 or any(b <= a for a, b in zip(values[:-1], values[1:])):
            raise ProblemSpecError(f"newmark_check: `{name}` = {values} must be increasing positive integers")
    if len(steps) < 2:
        raise ProblemSpecError(f"newmark_check: `steps` = {steps} needs two step counts (e.g. N and 2 N) for an order")
    if output not in system.outputs:
        raise ProblemSpecError(f"newmark_check: unknown output {output!r}; {system.name} has {sorted(system.outputs)}")
    balance, start = [], coefficients
    for H in harmonics:
        balance.append(balance_at(system, omega, H, coefficients=start, eps=eps, output=output, length=length,
                                  n_eigs=n_eigs, solver=solver))
        start = balance[-1].coefficients
    amplitudes, states, residuals = [], [], []
    for N in steps:
        orbit = shoot_krylov(system, balance[-1].state, omega, eps, steps_per_period=N, tol=tol,
                             krylov_rtol=krylov_rtol, max_krylov=max_krylov)
        samples = orbit.outputs[output][:-1]  # N samples of one period (the last repeats the first)
        amplitudes.append(peak(FourierBasis(harmonics=(N - 1) // 2, samples=N).to_coefficients(samples)))
        states.append(np.array(orbit.initial_state))
        residuals.append(float(orbit.residual_history[-1]))
    return NewmarkCheck(omega=float(omega), output=output, balance=tuple(balance), steps=steps,
                        amplitudes=tuple(float(a) for a in amplitudes), states=tuple(states),
                        newton_residuals=tuple(residuals))
