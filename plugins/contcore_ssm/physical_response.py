r"""Maps from reduced-model solutions back to the full system (spec ssm.md §5).

With the rotating-frame reduced state ``z_i`` and ``q_i = z_i e^{i m_i \Omega t}``,
``p = (q_1, \bar q_1, \dots)``, the full state on the forced SSM is (paper eq. (8), leading order)

.. math:: \mathbf z(t) = W(p(t)) + \epsilon\,[x_0(\Omega) e^{i\Omega t} + \overline{x_0(\Omega)} e^{-i\Omega t}].

* a fixed point ``z^*`` gives a ``2 pi / Omega``-periodic orbit (§5.1);
* a ``T_s``-periodic reduced solution ``zeta(s)`` gives the invariant torus
  ``(s, t) -> W(p(s, t)) + eps X_0(Omega t)`` with ``q_i = zeta_i(s + t) e^{i m_i Omega t}`` (§5.2); its
  intersection with the section ``t = 0 mod 2 pi / Omega`` is ``s -> W(zeta(s)) + eps X_0(0)`` (§5.3).
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen
from scipy.interpolate import CubicSpline

from contcore.arrays import readonly
from contcore.errors import ProblemSpecError


@frozen(eq=False)
class PeriodicResponse:
    """A periodic orbit of the full system sampled over one forcing period.

    Attributes
    ----------
    t : (nt,) float
        Sample times ``linspace(0, 2 pi / Omega, nt)`` (both ends included).
    z : (2n, nt) float
        Full first-order state ``(x, x')`` at the samples.
    Omega, eps : float
        Forcing frequency and amplitude.
    """

    t: np.ndarray = field(converter=readonly)
    z: np.ndarray = field(converter=readonly)
    Omega: float
    eps: float

    @property
    def initial_state(self) -> np.ndarray:
        """``z(0)``: initial condition for a full-system simulation."""
        return self.z[:, 0].copy()


@frozen(eq=False)
class TorusResponse:
    """An invariant torus of the full system on the grid ``(s_k, t_j)``.

    Attributes
    ----------
    s : (ns,) float
        Reduced-cycle times ``s_k`` in ``[0, T_s)``.
    t : (nt,) float
        Forcing-phase times ``linspace(0, 2 pi / Omega, nt)``.
    z : (2n, ns, nt) float
        Full state ``z(s_k, t_j)``; ``t -> z(s_k, t)`` are segments of quasi-periodic trajectories.
    Omega, eps, period : float
        Forcing frequency, amplitude and the reduced cycle period ``T_s``.
    """

    s: np.ndarray = field(converter=readonly)
    t: np.ndarray = field(converter=readonly)
    z: np.ndarray = field(converter=readonly)
    Omega: float
    eps: float
    period: float

    @property
    def poincare_curve(self) -> np.ndarray:
        """``(2n, ns)``: intersection with the section ``t = 0 mod 2 pi / Omega``."""
        return self.z[:, :, 0].copy()

    @property
    def initial_state(self) -> np.ndarray:
        """``z(0, 0)``: a point on the torus to start a full-system simulation from."""
        return self.z[:, 0, 0].copy()


def cartesian_to_complex(states: np.ndarray) -> np.ndarray:
    """``z_i = x_i + i y_i`` from Cartesian states ``(2M, ...)``."""
    states = np.asarray(states, dtype=float)
    return states[0::2] + 1j * states[1::2]


def polar_to_complex(states: np.ndarray) -> np.ndarray:
    """``z_i = rho_i e^{i theta_i}`` from polar states ``(2M, ...)``."""
    states = np.asarray(states, dtype=float)
    return states[0::2] * np.exp(1j * states[1::2])


def to_complex(states, coordinates: str) -> np.ndarray:
    """Complex rotating-frame amplitudes from ``"cartesian"`` or ``"polar"`` states."""
    if coordinates == "cartesian":
        return cartesian_to_complex(states)
    if coordinates == "polar":
        return polar_to_complex(states)
    raise ProblemSpecError(f"`coordinates` = {coordinates!r}; use 'cartesian' or 'polar'")


def parametrisation_coordinates(z: np.ndarray, resonance, phase: np.ndarray) -> np.ndarray:
    """``p = (q_1, conj q_1, ...)`` with ``q_i = z_i e^{i m_i phase}`` (broadcast over trailing axes)."""
    m = np.asarray(resonance).reshape((-1,) + (1,) * (np.ndim(z) - 1))
    q = z * np.exp(1j * m * phase)
    p = np.empty((2 * q.shape[0],) + q.shape[1:], dtype=complex)
    p[0::2], p[1::2] = q, np.conj(q)
    return p


def full_state(ssm, x0: np.ndarray, eps: float, p: np.ndarray, phase: np.ndarray, forced=None) -> np.ndarray:
    """``W(p) + eps (x0 e^{i phase} + c.c.)`` for ``p`` of shape ``(l, s)`` and ``phase`` ``(s,)``.

    With a :class:`~contcore_ssm.forced_ssm.ForcedSSM` the forced part is ``eps X(p, phase)`` of
    all its orders, ``x0`` replacing its ``m = 0`` coefficient.
    """
    if forced is not None:
        return ssm.evaluate(p) + eps * forced.evaluate(p, phase, x0)
    return ssm.evaluate(p) + 2 * eps * (np.multiply.outer(x0, np.exp(1j * phase))).real


def periodic_cycle_interpolant(times: np.ndarray, states: np.ndarray, period: float | None):
    """Periodic cubic spline through reduced-cycle samples; returns ``(spline, s, T_s)``."""
    times = np.asarray(times, dtype=float)
    states = np.asarray(states, dtype=float)
    if times.ndim != 1 or states.ndim != 2 or states.shape[1] != times.size or times.size < 4:
        raise ProblemSpecError(
            f"`times` {times.shape} and `states` {states.shape} must be (k,) and (dim, k) with k >= 4"
        )
    if np.any(np.diff(times) <= 0):
        raise ProblemSpecError("`times` must be strictly increasing")
    if period is None:
        period = times[-1] - times[0]
        closed = np.allclose(states[:, 0], states[:, -1], rtol=1e-6, atol=1e-9 * np.abs(states).max())
        if not closed:
            raise ProblemSpecError(
                "`states` do not close (first and last sample differ): pass `period` explicitly"
            )
        times, states = times[:-1], states[:, :-1]
    if times[-1] - times[0] >= period:
        raise ProblemSpecError(f"`times` span {times[-1] - times[0]} >= `period` = {period}")
    s = times - times[0]
    knots = np.append(s, period)
    values = np.concatenate([states, states[:, :1]], axis=1)
    return CubicSpline(knots, values, axis=1, bc_type="periodic"), s, float(period)
