"""Options of a continuation run: step sizes, tolerances, directions, detection switches.

A :class:`Settings` is plain data (it is saved in a run's manifest and restored by
``Study.resume``); what a run continues and where it stops is its
:class:`~contcore.run_spec.RunSpec`.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.errors import ProblemSpecError


def _positive(instance, attribute, value):
    """A finite real number > 0 (NaN, inf, strings and booleans are refused)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not np.isfinite(value) or value <= 0:
        raise ProblemSpecError(f"Settings: `{attribute.name}` = {value!r} must be a finite number > 0")


def _integer_at_least(low: int):
    def check(instance, attribute, value):
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < low:
            raise ProblemSpecError(f"Settings: `{attribute.name}` = {value!r} must be an integer >= {low}")
    return check


def _boolean(instance, attribute, value):
    if not isinstance(value, (bool, np.bool_)):
        raise ProblemSpecError(f"Settings: `{attribute.name}` = {value!r} must be True or False")


def _as_tuple(value):
    try:
        return tuple(value)
    except TypeError:
        raise ProblemSpecError(f"`directions` must be a tuple of +1/-1, got {value!r}") from None


@frozen(kw_only=True)
class Settings:
    """Options of a continuation run.

    Parameters
    ----------
    h0, hmin, hmax : float
        Initial, minimal and maximal arclength step ``ds``.
    max_steps : int
        Maximal number of steps in each direction.
    directions : tuple of int
        ``(1, -1)`` runs both ways from the start point, ``(1,)`` or ``(-1,)`` one way;
        ``+1`` increases the first active parameter (or follows ``start_tangent``).
    newton_tol : float
        Corrector tolerance on the Newton update.
    max_newton : int
        Corrector iterations per step.
    max_angle : float
        Largest accepted angle (radians) between consecutive tangents.
    event_tol : float
        Arclength tolerance of event location.
    detect_bp : bool
        Locate branch points (sign of ``det [H_U; t^T]``).
    detect_tests : bool
        Locate the events of the problem's test functions (``SN``, ``HB``, ``PD``, ``NS``, ...).
        ``False``: the tests are still evaluated at every point (their columns are recorded:
        eigenvalues, Floquet multipliers, stability counts), but none of their events is
        located or labelled, except a terminal ``EP``, which still ends the run (AUTO's
        ``ILP = 0`` with ``ISP = 1``: multipliers without located bifurcations of cycles).
    close_loops : bool
        End the run when the curve returns to its start point.
    krylov_rtol : float
        Relative residual of the GMRES solves of matrix-free problems (corrector and tangent).
    max_krylov : int
        Jacobian-vector products allowed per GMRES solve.
    guard_folds : bool
        Refuse (halve) a step across which the first active parameter probably turns twice:
        two folds inside one step leave no sign change of any fold test, and the pair would
        be lost.  The check (:func:`turns_twice`) is the cubic Hermite interpolant of that
        parameter through the step's ends and tangents, whose slope changes sign twice.
    chord_probes : int
        Interior points of each accepted step corrected back onto the curve on the chord's
        normal hyperplanes (:mod:`contcore.chord_check`); a step whose probes leave its cubic
        model by more than an arc within ``max_angle`` bends, or do not converge, is halved.
        It sees a feature that the end-point tests cannot (a resonance peak jumped whole);
        ``0``: off (one extra corrector solve per probe and step).
    """

    h0: float = field(default=1e-2, validator=_positive)
    hmin: float = field(default=1e-8, validator=_positive)
    hmax: float = field(default=1e-1, validator=_positive)
    max_steps: int = field(default=500, validator=_integer_at_least(0))
    directions: tuple = field(default=(1, -1), converter=_as_tuple)
    newton_tol: float = field(default=1e-10, validator=_positive)
    max_newton: int = field(default=10, validator=_integer_at_least(1))
    max_angle: float = field(default=0.3, validator=_positive)
    event_tol: float = field(default=1e-9, validator=_positive)
    detect_bp: bool = field(default=False, validator=_boolean)
    detect_tests: bool = field(default=True, validator=_boolean)
    close_loops: bool = field(default=True, validator=_boolean)
    krylov_rtol: float = field(default=1e-8, validator=_positive)
    max_krylov: int = field(default=60, validator=_integer_at_least(1))
    guard_folds: bool = field(default=True, validator=_boolean)
    chord_probes: int = field(default=0, validator=_integer_at_least(0))

    def __attrs_post_init__(self):
        if not self.hmin <= self.h0 <= self.hmax:
            raise ProblemSpecError(
                f"step sizes must satisfy hmin <= h0 <= hmax; got hmin={self.hmin}, "
                f"h0={self.h0}, hmax={self.hmax}"
            )
        if not self.directions or any(d not in (1, -1) for d in self.directions):
            raise ProblemSpecError(f"`directions` must be a tuple of +1/-1, got {self.directions}")
