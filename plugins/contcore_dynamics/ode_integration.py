"""Explicit adaptive integration of small vector fields (scipy.integrate.solve_ivp)."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from contcore.errors import ProblemSpecError
from contcore_dynamics.trajectory import Trajectory

#: Methods of solve_ivp that need no Jacobian; implicit ones get ``field.jacobian_x``.
_EXPLICIT = ("RK45", "RK23", "DOP853")
_IMPLICIT = ("Radau", "BDF", "LSODA")


def forcing_period(field, p) -> float:
    r"""The forcing period ``T = 2 pi / Omega`` of a field with a ``period_parameter``.

    Parameters
    ----------
    field : VectorField
        Must name its ``period_parameter`` (e.g. ``"Omega"``).
    p : (npar,) array
        Parameter values.
    """
    if field.period_parameter is None:
        raise ProblemSpecError(
            f"{field.name} has no `period_parameter`; give times in time units instead of "
            "forcing periods"
        )
    omega = float(np.asarray(p, float)[field.parameter_index(field.period_parameter)])
    if not omega > 0:
        raise ProblemSpecError(
            f"{field.period_parameter} = {omega} must be > 0 to define a forcing period"
        )
    return 2 * np.pi / omega


def check_state(field, x0, p) -> tuple[np.ndarray, np.ndarray]:
    """``x0`` and ``p`` as float vectors of the field's sizes, or a named error."""
    x0 = np.asarray(x0, dtype=float)
    p = np.asarray(p, dtype=float)
    if x0.shape != (field.dim,):
        raise ProblemSpecError(
            f"`x0` has shape {x0.shape}; {field.name} needs a state of shape ({field.dim},)"
        )
    if p.shape != (field.npar,):
        raise ProblemSpecError(
            f"`p` has shape {p.shape}; {field.name} has parameters {field.parameters}"
        )
    if not (np.all(np.isfinite(x0)) and np.all(np.isfinite(p))):
        raise ProblemSpecError(f"`x0` = {x0} or `p` = {p} contains NaN or inf")
    return x0, p


def integrate(
    field,
    x0,
    p,
    t_span,
    t_eval=None,
    *,
    method: str = "DOP853",
    rtol: float = 1e-9,
    atol: float = 1e-11,
    max_step: float = np.inf,
) -> Trajectory:
    """Integrate ``x' = f(t, x, p)`` from ``x(t_span[0]) = x0``.

    Parameters
    ----------
    field : VectorField
        Autonomous or forced vector field.
    x0 : (dim,) array
        Initial state.
    p : (npar,) array
        Parameter values, held fixed.
    t_span : (float, float)
        Start and end time.
    t_eval : array or None
        Sample times (default: the integrator's own steps).
    method : str
        A solve_ivp method; the implicit ones use the field's ``jacobian_x``.
    rtol, atol : float
        Relative and absolute local error tolerances.
    max_step : float
        Largest step allowed.

    Returns
    -------
    Trajectory
        ``success`` False (with the integrator's message) if the end time was not reached.
    """
    x0, p = check_state(field, x0, p)
    if method not in _EXPLICIT + _IMPLICIT:
        raise ProblemSpecError(
            f"`method` = {method!r} is not a solve_ivp method; use one of {_EXPLICIT + _IMPLICIT}"
        )
    t0, t1 = (float(t) for t in t_span)
    if not t1 > t0:
        raise ProblemSpecError(f"`t_span` = {t_span} must be increasing")
    options = {}
    if method in _IMPLICIT:
        options["jac"] = lambda t, y: field.jacobian_x(y, p, t)
    sol = solve_ivp(
        lambda t, y: field.rhs(y, p, t),
        (t0, t1),
        x0,
        method=method,
        t_eval=None if t_eval is None else np.asarray(t_eval, float),
        rtol=rtol,
        atol=atol,
        max_step=max_step,
        **options,
    )
    return Trajectory(
        t=sol.t,
        state=sol.y,
        names=field.state_names,
        success=bool(sol.success),
        message=str(sol.message),
        stats={"nfev": int(sol.nfev), "njev": int(sol.njev), "nlu": int(sol.nlu)},
    )
