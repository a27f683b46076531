r"""The chord check: interior points of a step corrected back onto the curve.

The other acceptance tests of a step ``U_0 -> U_1`` (the angle between the end tangents,
the fold-pair guard :func:`~contcore.step_control.turns_twice`, the sign changes of the
test functions) read only the two ends and their tangents.  A step longer than a whole
feature of the curve (a narrow resonance peak, with its folds and Hopf points) can land on
the far side of it with both ends on the flat background and parallel tangents: every one
of those tests sees a straight step, and the feature is lost.  No end-point check can see
it; a look inside the step can.

The check (``Settings.chord_probes = k``) takes the chord ``c = U_1 - U_0``, of length
``L = ||c||`` and unit ``e = c / L`` in the run's step norm (:mod:`contcore.step_norm`), and
reads the step as a graph over the chord coordinate ``x = (W e) . (U - U_0)``, from 0 at
``U_0`` to ``L`` at ``U_1``, with the slopes ``dU/dx = t_k / ((W e) . t_k)`` at the ends.  Its
model is the cubic Hermite interpolant ``M(x)`` of these values and slopes
(:func:`contcore.dense_output.hermite`), ``O(L^4)`` from a smooth curve and on the hyperplane
``x = const`` exactly (as the step predictor of event location is on the step's hyperplanes,
:func:`contcore.event_location.step_predictor`).  The points at ``x_i = tau_i L``,
``tau_i = i / (k + 1)``, are corrected onto the curve on those hyperplanes,

.. math:: H(U) = 0, \qquad (W e) \cdot (U - U_0) = \tau_i L,

from ``M(x_i)`` with the run's own corrector: one corrector solve per probe, typically two
iterations on a smooth step.  The step is refused (halved, like one that fails the angle
test) when

* the chord lies more than ``max_angle`` from an end tangent: the step is no graph over its
  chord to within the angle test, and its tangent turns somewhere inside by more than that
  (a circular arc's chord lies ``theta / 2`` from its end tangents);
* a probe does not converge: the hyperplane holds no curve point near the step's model;
* a probe lands farther from the model than the model is allowed to bend,
  ``||U_tau - M(tau L)||_W > L max_angle tau (1 - tau) / 2``.  That bound is the sagitta
  profile of a circular arc whose tangent turns by ``max_angle`` (height
  ``R (cos(theta (tau - 1/2)) - cos(theta / 2))`` over its chord ``L = 2 R sin(theta / 2)``, to
  leading order in ``theta``: ``L max_angle / 8`` at the midpoint), the most the angle test
  lets a step bend.  A smooth step departs from its model by ``O(L^4)``, for a circular arc
  ``L theta^3 / 128``, far less; a curve farther from the model than the whole admissible
  bend has done something inside the step that its ends do not show;
* a probe's tangent lies more than ``max_angle`` from the model's direction ``M'(tau L)``
  there: the angle test inside the step.

The distance bound gets the corrector's accuracy ``10 newton_tol (1 + |U|_inf)`` added, so that
a step at the rounding level of its unknowns is not refused for noise.  (Step-length controls
in the literature measure the distance of the predictor from the curve, before the step, den
Heijer & Rheinboldt, SIAM J. Numer. Anal. 18 (1981) 925-948, Allgower & Georg, *Introduction
to Numerical Continuation Methods*, SIAM 2003, ch. 6; this check measures a corrected interior
point of the converged step against the step's interpolant, after it.)

What it sees: a feature of the curve that one of the probe hyperplanes cuts away from the
chord's neighbourhood (a peak spanning a probe's place along the chord; with ``k`` probes any
feature longer along the chord than ``L / (k + 1)``).  What it cannot see: a feature narrower
than the probes' spacing that lies between them, or one whose hyperplane also meets the curve
near the model (inside a hysteresis loop, where the lower branch is the nearer solution).
"""

from __future__ import annotations

import numpy as np

from contcore.dense_output import hermite, hermite_slope


def probe_fractions(probes: int) -> np.ndarray:
    """The fractions ``tau_i = i / (probes + 1)`` of the chord where a step is probed."""
    return np.arange(1, probes + 1) / (probes + 1.0)


def allowed_offset(length: float, tau: float, max_angle: float) -> float:
    """The largest distance of the curve from the step's model at ``tau`` that the check
    accepts: the sagitta profile ``L max_angle tau (1 - tau) / 2`` (module docstring)."""
    return 0.5 * length * max_angle * tau * (1.0 - tau)


def chord_model(U0, t0, U1, t1, norm):
    """``(L, e, model)`` of the step ``U0 -> U1``: the chord's length and unit in the step
    norm, and ``tau -> (M(tau L), M'(tau L))``, the step's cubic Hermite graph over its chord
    and its slope (module docstring); ``None`` for the model where the chord lies more than 90
    degrees from an end tangent (no graph over it)."""
    chord = U1 - U0
    length = norm.norm(chord)
    e = chord / length
    along0, along1 = norm.inner(e, t0), norm.inner(e, t1)
    if along0 <= 0.0 or along1 <= 0.0:
        return length, e, None
    m0, m1 = t0 / along0, t1 / along1

    def model(tau):
        return hermite(U0, m0, U1, m1, length, tau), hermite_slope(U0, m0, U1, m1, length, tau)

    return length, e, model


def chord_check(correct, system, norm, U0, t0, U1, t1, settings, counters) -> str | None:
    """``None`` if the step ``U0 -> U1`` (unit tangents ``t0``, ``t1`` of the step norm
    ``norm``) passes the chord check (module docstring), else why the step is refused.

    ``correct(system, x0, row, target)`` is the run's corrector (a
    :class:`~contcore.newton.NewtonResult`); ``settings`` the run's
    :class:`~contcore.settings.Settings` (``chord_probes``, ``max_angle``, ``newton_tol``);
    ``counters`` the run's :class:`~contcore.newton.WorkCounters` (``chord_probes``: probes
    corrected, ``chord_refusals``: steps refused).
    """
    if norm.norm(U1 - U0) == 0.0:  # a chord along parameters of weight 0: nothing to probe across
        return None
    reason = _refusal(correct, system, norm, U0, t0, U1, t1, settings, counters)
    if reason is not None:
        counters.chord_refusals += 1
    return reason


def _refusal(correct, system, norm, U0, t0, U1, t1, settings, counters) -> str | None:
    length, e, model = chord_model(U0, t0, U1, t1, norm)
    turn = max(_angle(norm, e, t0), _angle(norm, e, t1))
    if model is None or turn > settings.max_angle:
        return f"the chord lies {turn:.3f} from the step's tangents > max_angle"
    row = norm.row(e)
    noise = 10.0 * settings.newton_tol * (1.0 + max(float(np.max(np.abs(U0))), float(np.max(np.abs(U1)))))
    for tau in probe_fractions(settings.chord_probes):
        start, slope = model(tau)
        counters.chord_probes += 1
        res = correct(system, start, row, float(row @ U0) + tau * length)
        if not res.converged:
            return f"the chord check at tau = {tau:.3g} found no curve point near the step ({res.message})"
        miss, bound = norm.norm(res.x - start), allowed_offset(length, tau, settings.max_angle) + noise
        if miss > bound:
            return (f"the curve at tau = {tau:.3g} of the step lies {miss:.3g} from the step's cubic, more than "
                    f"its bend allows ({bound:.3g})")
        # a tangent all but along parameters of weight 0 (``unit`` None) leaves the distance alone to judge
        t_probe = norm.unit(system.step_tangent(res, row, settings.newton_tol)[0])
        angle = 0.0 if t_probe is None else _angle(norm, t_probe, slope / norm.norm(slope))
        if angle > settings.max_angle:
            return f"the curve's tangent at tau = {tau:.3g} of the step is {angle:.3f} from the step's cubic > max_angle"
    return None


def _angle(norm, a, b) -> float:
    """The angle between the unit vectors ``a`` and ``b`` of the step norm."""
    return float(np.arccos(np.clip(norm.inner(a, b), -1.0, 1.0)))
