r"""Poincare sections: the stroboscopic (period ``2 pi / Omega``) map and event sections.

* :func:`stroboscopic_section` samples a forced field at ``t_k = t_0 + k T``,
  ``T = 2 pi / Omega`` (paper Sect. 2: the section ``{mod(t, 2 pi / Omega) = 0}``);
  :func:`stroboscopic_section_mechanical` does the same for a finite-element model with
  an implicit scheme at a whole number of steps per period.
* :func:`event_section` records the extrema of an observable ``g`` along a trajectory:
  the events ``dg/dt = grad g . f = 0`` crossed downwards (maxima) or upwards (minima),
  spec ssm.md 5.4 (the paper writes ``d^2 q / dt^2 > 0`` but plots maxima).

Section points are returned in ROM (or state) coordinates; :meth:`SectionPoints.mapped`
applies a user map (e.g. the SSM parametrisation) to obtain physical coordinates.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen
from scipy.integrate import solve_ivp

from contcore.arrays import readonly_float
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_dynamics.implicit_schemes import ImplicitScheme
from contcore_dynamics.ode_integration import check_state, forcing_period
from contcore_dynamics.structural_integration import NewtonSettings, integrate_mechanical

_EXTREMA = {"maximum": -1, "minimum": 1}


@frozen(kw_only=True, eq=False)
class SectionPoints:
    """Ordered intersections of a trajectory with a section.

    Parameters
    ----------
    t : (m,) array
        Crossing times.
    states : (dim, m) array
        States at the crossings.
    values : (m,) array
        The observable at the crossings (for a stroboscopic section: ``states[0]`` unless an
        observable was given).
    kind : str
        ``"stroboscopic"``, ``"maximum"`` or ``"minimum"``.
    final_state : (dim,) array
        The state where the integration ended (to continue an attractor from).
    """

    t: np.ndarray = field(converter=readonly_float)
    states: np.ndarray = field(converter=readonly_float)
    values: np.ndarray = field(converter=readonly_float)
    kind: str
    final_state: np.ndarray = field(converter=readonly_float)

    @property
    def count(self) -> int:
        """Number of section points."""
        return self.t.shape[0]

    def mapped(self, to_physical) -> np.ndarray:
        """``to_physical(states)`` stacked as ``(k, m)``: the points in physical coordinates.

        Parameters
        ----------
        to_physical : callable
            Maps a ``(dim, m)`` array of section states to ``(k, m)`` physical coordinates
            (e.g. displacements of chosen outputs).
        """
        out = np.asarray(to_physical(self.states), float)
        if out.ndim != 2 or out.shape[1] != self.count:
            raise ProblemSpecError(
                f"`to_physical` returned shape {out.shape}; expected (k, {self.count}), one column "
                "per section point"
            )
        return out


def _check_counts(n_periods, n_transient):
    if int(n_periods) < 1 or int(n_transient) < 0:
        raise ProblemSpecError(
            f"`n_periods` = {n_periods} must be >= 1 and `n_transient` = {n_transient} >= 0"
        )


def stroboscopic_section(
    field_, x0, p, *, n_periods: int, n_transient: int = 0, t0: float = 0.0, observable=None,
    method: str = "DOP853", rtol: float = 1e-10, atol: float = 1e-12,
) -> SectionPoints:
    """Points of the period-``2 pi / Omega`` map of a forced field.

    Parameters
    ----------
    field_ : VectorField
        With a ``period_parameter``.
    x0 : (dim,) array
        State at ``t0``.
    p : (npar,) array
        Parameters.
    n_periods : int
        Section points kept (after the transient).
    n_transient : int
        Periods integrated and discarded first.
    t0 : float
        Initial time; the section is ``t = t0 + k T``.
    observable : Observable or None
        Recorded as ``values`` (default: the first state component).
    method, rtol, atol :
        solve_ivp settings (the dense output is evaluated at the section times).
    """
    x0, p = check_state(field_, x0, p)
    _check_counts(n_periods, n_transient)
    period = forcing_period(field_, p)
    times = t0 + period * np.arange(n_transient, n_transient + n_periods + 1)
    sol = solve_ivp(lambda t, y: field_.rhs(y, p, t), (t0, times[-1]), x0, method=method,
                    t_eval=times, rtol=rtol, atol=atol)
    if not sol.success:
        raise ConvergenceError(f"integrating {field_.name} failed: {sol.message}")
    states = sol.y[:, :-1]
    values = states[0] if observable is None else observable.value(states)
    return SectionPoints(t=sol.t[:-1], states=states, values=values, kind="stroboscopic",
                         final_state=sol.y[:, -1])


def stroboscopic_section_mechanical(
    system, x0, v0, *, Omega: float, n_periods: int, n_transient: int = 0,
    steps_per_period: int = 500, eps: float | None = None, scheme: ImplicitScheme | None = None,
    observable=None, newton: NewtonSettings = NewtonSettings(),
) -> SectionPoints:
    """Points ``(x, x')(k T)`` of the period map of a finite-element model.

    Integrates with :func:`integrate_mechanical` (generalized-alpha by default) keeping one
    step per period; ``states`` stacks ``(x, x')``.

    Raises
    ------
    ConvergenceError
        If a step's Newton iteration failed.
    """
    _check_counts(n_periods, n_transient)
    traj = integrate_mechanical(system, x0, v0, Omega=Omega, n_periods=n_transient + n_periods,
                                steps_per_period=steps_per_period, eps=eps, scheme=scheme,
                                save_every=steps_per_period, newton=newton)
    if not traj.success:
        raise ConvergenceError(f"stroboscopic run of {system.name}: {traj.message}")
    states = traj.state[:, n_transient : n_transient + n_periods]
    values = states[0] if observable is None else observable.value(states)
    return SectionPoints(t=traj.t[n_transient : n_transient + n_periods], states=states,
                         values=values, kind="stroboscopic", final_state=traj.final_state)


def event_section(
    field_, x0, p, observable, *, t_record: float, t_transient: float = 0.0, t0: float = 0.0,
    kind: str = "maximum", method: str = "DOP853", rtol: float = 1e-9, atol: float = 1e-11,
    max_step: float = np.inf,
) -> SectionPoints:
    r"""Extrema of ``g = observable`` along the trajectory from ``x0``.

    The event function is ``dg/dt = grad g(x) . f(t, x, p)``; a maximum is a crossing from
    positive to negative, a minimum the reverse. Crossings are located by solve_ivp's root
    finder on the dense output.

    Parameters
    ----------
    field_ : VectorField
        Autonomous (e.g. a ROM in polar or Cartesian form) or forced.
    x0 : (dim,) array
        Initial state.
    p : (npar,) array
        Parameters.
    observable : Observable
        Anything with ``value(x)`` and ``gradient(x)``.
    t_record : float
        Time over which crossings are kept (after the transient).
    t_transient : float
        Time integrated and discarded first.
    t0 : float
        Initial time.
    kind : str
        ``"maximum"`` or ``"minimum"``.
    method, rtol, atol, max_step :
        solve_ivp settings; bound ``max_step`` below half the shortest oscillation period
        if steps could straddle two extrema.
    """
    x0, p = check_state(field_, x0, p)
    if kind not in _EXTREMA:
        raise ProblemSpecError(f"`kind` = {kind!r} must be one of {tuple(_EXTREMA)}")
    if not (t_record > 0 and t_transient >= 0):
        raise ProblemSpecError(f"`t_record` = {t_record} must be > 0 and `t_transient` = {t_transient} >= 0")

    def rhs(t, y):
        return field_.rhs(y, p, t)

    start, x = float(t0), x0
    if t_transient > 0:
        sol = solve_ivp(rhs, (start, start + t_transient), x, method=method, rtol=rtol, atol=atol,
                        max_step=max_step)
        if not sol.success:
            raise ConvergenceError(f"integrating {field_.name} failed: {sol.message}")
        start, x = start + t_transient, sol.y[:, -1]

    def derivative(t, y):
        return float(observable.gradient(y) @ field_.rhs(y, p, t))

    derivative.direction = _EXTREMA[kind]
    sol = solve_ivp(rhs, (start, start + t_record), x, method=method, rtol=rtol, atol=atol,
                    events=derivative, max_step=max_step)
    if not sol.success:
        raise ConvergenceError(f"integrating {field_.name} failed: {sol.message}")
    t_events = sol.t_events[0]
    states = sol.y_events[0].T if t_events.size else np.zeros((field_.dim, 0))
    values = observable.value(states) if t_events.size else np.zeros(0)
    return SectionPoints(t=t_events, states=states, values=values, kind=kind,
                         final_state=sol.y[:, -1])
