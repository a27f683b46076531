r"""The chord check: interior points of a step corrected back onto the curve.

The other acceptance tests of a step ``U_0 -> U_1`` (the angle between the end tangents,
the fold-pair guard :func:`~contcore.step_control.turns_twice`, the sign changes of the
test functions) read only the two ends and their tangents.  A step longer than a whole
feature of the curve (a narrow resonance peak, with its folds and Hopf points) can land on
the far side of it with both ends on the flat background and parallel tangents: every one
of those tests sees a straight step, and the feature is lost.  No end-point check can see
it; a look inside the step can.

The check (``Settings.chord_probes = k``) takes the points at the fractions
``tau_i = i / (k + 1)`` of the chord ``c = U_1 - U_0``, of length ``L = ||c||`` and unit
``e = c / L`` in the run's step norm (:mod:`contcore.step_norm`), and corrects each onto the
curve on the hyperplane through it normal to the chord,

.. math:: H(U) = 0, \qquad (W e) \cdot (U - U_0) = \tau L,

with the run's own corrector (one corrector solve per probe), starting from the step's cubic
Hermite interpolant (the model that event location already interpolates the step with,
:mod:`contcore.event_location`) moved onto the hyperplane.  Its offset from the chord is,
with ``t_perp = t - (t \cdot_W e) e``,

.. math:: P(\tau) = L \left[\tau (1-\tau)^2\, t_{0,\perp} - \tau^2 (1-\tau)\, t_{1,\perp}\right].

The step is refused (halved, like one that fails the angle test) when a probe

* does not converge: the hyperplane holds no curve point near the step's model;
* lands farther from the model than the model's own largest bend: ``||U_tau - U_0 - tau c -
  P(tau)||_W > L max_angle tau (1 - tau) / 2``.  That bound is the sagitta profile of a circular
  arc whose tangent turns by ``max_angle`` (``R (cos(theta (tau - 1/2)) - cos(theta / 2))`` with
  ``L = 2 R sin(theta / 2)``, to leading order in ``theta``; ``L max_angle / 8`` at the
  midpoint), the most the angle test lets a step bend.  A smooth curve departs from its cubic
  Hermite interpolant by ``O(L^4)``, far less; a curve that is farther from the model than the
  model could ever bend has done inside the step something its ends do not show;
* has a tangent more than ``max_angle`` from the model's direction there, ``P'`` plus the
  chord (the tangent of the step's cubic at ``tau``): the angle test applied inside the step.

Both bounds get the corrector's accuracy ``10 newton_tol (1 + |U|_inf)`` added, so that a
step at the rounding level of its unknowns is not refused for noise.

Cost: ``k`` corrector solves per accepted step (from a start ``O(L^4)`` off the curve on a
smooth step, typically 1-2 iterations) and one tangent solve each with the solver of the
probe's last iteration.  What it sees: a feature that one of the probe hyperplanes cuts away
from the chord's neighbourhood (a peak spanning a probe's place along the chord).  What it
cannot see: a feature narrower than the probes' spacing that lies between them, or one whose
hyperplane also meets the curve near the chord (inside a hysteresis loop, where the lower
branch is the nearer solution); a step refused for another reason is halved and its probes
look again, closer together.
"""

from __future__ import annotations

import numpy as np


def probe_fractions(probes: int) -> np.ndarray:
    """The fractions ``tau_i = i / (probes + 1)`` of the chord where a step is probed."""
    return np.arange(1, probes + 1) / (probes + 1.0)


def hermite_offset(t0, t1, e, length: float, tau: float, norm) -> tuple:
    r"""``(P(tau), P'(tau))``: the offset from the chord of the step's cubic Hermite
    interpolant at ``tau`` (module docstring) and its derivative in ``s = tau L`` plus the
    chord's unit ``e``, the interpolant's direction there (to first order in the bend)."""
    p0 = t0 - norm.inner(t0, e) * e
    p1 = t1 - norm.inner(t1, e) * e
    a, b = tau * (1 - tau) ** 2, tau * tau * (1 - tau)
    da, db = (1 - tau) * (1 - 3 * tau), tau * (2 - 3 * tau)
    return length * (a * p0 - b * p1), e + da * p0 - db * p1


def allowed_offset(length: float, tau: float, max_angle: float) -> float:
    """The largest distance of the curve from the step's model at ``tau`` that the check
    accepts: the sagitta profile ``L max_angle tau (1 - tau) / 2`` (module docstring)."""
    return 0.5 * length * max_angle * tau * (1.0 - tau)


def chord_check(correct, system, norm, U0, t0, U1, t1, settings, counters) -> str | None:
    """``None`` if every probe of the step ``U0 -> U1`` (unit tangents ``t0``, ``t1`` of the
    step norm ``norm``) lies on the curve near the step's model, else why the step is refused.

    ``correct(system, x0, row, target)`` is the run's corrector (a
    :class:`~contcore.newton.NewtonResult`); ``settings`` the run's
    :class:`~contcore.settings.Settings` (``chord_probes``, ``max_angle``, ``newton_tol``);
    ``counters`` the run's :class:`~contcore.newton.WorkCounters` (``chord_probes``,
    ``chord_refusals``).
    """
    chord = U1 - U0
    length = norm.norm(chord)
    if length == 0.0:  # a chord along parameters of weight 0: nothing to probe across
        return None
    e = chord / length
    row = norm.row(e)
    noise = 10.0 * settings.newton_tol * (1.0 + max(float(np.max(np.abs(U0))), float(np.max(np.abs(U1)))))
    for tau in probe_fractions(settings.chord_probes):
        offset, direction = hermite_offset(t0, t1, e, length, tau, norm)
        base = U0 + tau * chord
        counters.chord_probes += 1
        res = correct(system, base + offset, row, float(row @ base))
        reason = None
        if not res.converged:
            reason = f"the chord check at tau = {tau:.3g} found no curve point near the step ({res.message})"
        else:
            miss = norm.norm(res.x - base - offset)
            if miss > allowed_offset(length, tau, settings.max_angle) + noise:
                reason = (f"the curve at tau = {tau:.3g} of the step lies {miss:.3g} from the step's cubic, more "
                          f"than its bend allows ({allowed_offset(length, tau, settings.max_angle):.3g})")
            else:
                # a tangent all but along parameters of weight 0 (``unit`` None) leaves the
                # offset test alone to judge
                t_probe = norm.unit(system.step_tangent(res, row, settings.newton_tol)[0])
                model = direction / norm.norm(direction)
                angle = 0.0 if t_probe is None else float(np.arccos(min(abs(norm.inner(t_probe, model)), 1.0)))
                if angle > settings.max_angle:
                    reason = (f"the curve's tangent at tau = {tau:.3g} of the step is {angle:.3f} from the "
                              "step's cubic > max_angle")
        if reason is not None:
            counters.chord_refusals += 1
            return reason
    return None
