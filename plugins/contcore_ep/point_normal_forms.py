r"""Normal-form coefficients recorded at the codimension-two points of equilibrium curves.

A test function of :func:`~contcore_ep.fold_curve.fold_curve` or
:func:`~contcore_ep.hopf_curve.hopf_curve` is evaluated at every point, and again at the
points the kernel locates its events at.  There one of its values vanishes; so wherever a
value has dropped below :data:`GATE` times its value at the last accepted point (which the
test's data carries, ``reference``), the coefficients of that event's point are computed and
added to the point's columns (``nf.<kind>.<name>``, NaN at the other points):

========  ==================================================================================
``CP``    ``nf.cp.c`` (:func:`~contcore_ep.normal_forms.cusp_coefficient`)
``BT``    ``nf.bt.a``, ``nf.bt.b`` (:func:`~contcore_ep.normal_forms.bogdanov_takens_coefficients`)
``GH``    ``nf.gh.l2``, ``nf.gh.l1``, ``nf.gh.omega``
``ZH``    ``nf.zh.b``, ``nf.zh.c``, ``nf.zh.s``, ``nf.zh.theta``, ``nf.zh.E``, ``nf.zh.torus``,
          ``nf.zh.omega``
``HH``    ``nf.hh.p11``, ``p12``, ``p21``, ``p22``, ``theta``, ``delta``, ``Theta``, ``Delta``,
          ``invariant``, ``simple``, ``omega1``, ``omega2``
========  ==================================================================================

(:mod:`contcore_ep.normal_forms_codim2`), each with ``nf.<kind>.nondegenerate`` (1 or 0).
A point whose coefficients do not exist (a neutral saddle that the classification then
discards, a strong resonance) gets none, and the reason is logged.

The event location evaluates the test at several trial points inside the gate (regula falsi
shrinking its bracket to ``event_tol``); a :class:`StepMemo`, new at every accepted point,
keeps the coefficients of the last of them and reuses them within :data:`REUSE` (relative
distance in ``u``: the coefficients change by as little there, below the accuracy of the
differences), and it keeps the test values of the last evaluation, which at an accepted
point are the next ``reference`` (no second evaluation).
"""

from __future__ import annotations

import logging

import numpy as np

from contcore.errors import ProblemSpecError
from contcore_ep.normal_forms import bogdanov_takens_coefficients, cusp_coefficient
from contcore_ep.normal_forms_codim2 import (bautin_coefficients, hopf_hopf_coefficients,
                                            zero_hopf_coefficients)
from contcore_model.vector_field import VectorField

log = logging.getLogger(__name__)

#: a test value below this fraction of its value at the last accepted point is at its zero
GATE = 1e-4
#: coefficients computed at a point this close (relative) are reused
REUSE = 1e-7


class StepMemo:
    """What one step's test evaluations share (see the module docstring): the last
    evaluation's ``(v, values)`` and the last coefficients ``(kind, v, columns)``."""

    def __init__(self):
        self.last: tuple | None = None
        self.coefficients: dict = {}

    def remember(self, v: np.ndarray, values) -> None:
        self.last = (np.array(v, dtype=float), tuple(values))

    def values_at(self, v: np.ndarray):
        """The remembered test values if they were evaluated at ``v``, else None."""
        if self.last is not None and np.array_equal(self.last[0], v):
            return self.last[1]
        return None


def point_coefficients(field: VectorField, x, p, kind: str) -> dict:
    """The ``nf.<kind>.*`` columns of a ``CP``, ``BT``, ``GH``, ``ZH`` or ``HH`` point."""
    if kind == "CP":
        c = cusp_coefficient(field, x, p)
        return {"nf.cp.c": c, "nf.cp.nondegenerate": float(c != 0.0)}
    if kind == "BT":
        bt = bogdanov_takens_coefficients(field, x, p)
        return {"nf.bt.a": bt.a, "nf.bt.b": bt.b, "nf.bt.nondegenerate": float(bt.a * bt.b != 0.0)}
    compute = {"GH": bautin_coefficients, "ZH": zero_hopf_coefficients, "HH": hopf_hopf_coefficients}
    if kind not in compute:
        raise ProblemSpecError(f"no normal form for points of type {kind!r}; known: CP, BT, {', '.join(compute)}")
    return compute[kind](field, x, p).columns()


def columns_near_events(field: VectorField, v, x, p, events, values, reference,
                        memo: StepMemo) -> dict:
    """The coefficients of every event whose value is at its zero (module docstring); ``v``
    is the test's argument (the memo's key)."""
    out = {}
    if reference is None:
        return out
    for kind, value, ref in zip(events, values, reference):
        # a reference of exactly 0 is a test that vanishes identically (or the start point)
        if not (np.isfinite(value) and np.isfinite(ref)) or not abs(value) < GATE * abs(ref):
            continue
        known = memo.coefficients.get(kind)
        if known is not None and np.linalg.norm(known[0] - v) <= REUSE * (1.0 + np.linalg.norm(v)):
            out.update(known[1])
            continue
        try:
            columns = point_coefficients(field, x, p, kind)
        except (ProblemSpecError, np.linalg.LinAlgError) as exc:
            log.info("no %s normal form at p = %s: %s", kind, np.asarray(p).tolist(), exc)
            columns = {}
        memo.coefficients[kind] = (np.array(v, dtype=float), columns)
        out.update(columns)
    return out
