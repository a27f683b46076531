"""The seam between the atlas and its corrector (Newton's method on the bordered system).

Every step of the atlas, every start point and every event location solves

.. math:: H(U) = 0, \\qquad r^T U = \\sigma

for ``U`` from a predicted point (``r`` the tangent of the step, ``sigma`` the arclength
target).  The default is :func:`contcore.newton.bordered_newton`; a run takes another one
through ``Continuation(..., corrector=...)`` (BifurcationKit's ``linsolver``/``Newton``
options, COCO's corrector toolboxes).

To implement a corrector you need a callable (a function, or an object with ``__call__``)
that:

1. accepts ``(system, x0, row, target, counters, tol=..., max_iter=...)``: ``system`` is an
   :class:`~contcore.extended_system.ExtendedSystem` (``residual(U)`` and
   ``bordered_solver(U, row, residual)``), ``x0`` the predicted ``U``, ``row`` and
   ``target`` the arclength condition, ``counters`` the run's
   :class:`~contcore.newton.WorkCounters` (count residuals, Jacobians and iterations there);
2. returns a :class:`~contcore.newton.NewtonResult`: ``converged``, the solution ``x``,
   ``iterations`` (the step control reads it: few iterations grow the step), the residual
   ``history``, a ``message`` saying why it stopped, and ``lu``, the solver of the last
   bordered matrix, with ``solve(rhs)`` (the atlas takes the new tangent from it), and
   ``lu_at``, the point whose matrix ``lu`` factorises: ``None`` says within ``tol`` of the
   solution; another point (a chord step's, :func:`~contcore.newton.bordered_newton`) makes
   the atlas make the tangent at the solution
   (:meth:`~contcore.extended_system.ExtendedSystem.step_tangent`);
3. never raises for a numerical failure (non-convergence, a singular matrix, NaN): it
   returns ``converged=False`` with the reason, and the atlas halves the step or ends the
   run with an ``MX`` point;
4. converges to ``|dx|_inf <= tol (1 + |x|_inf)``: events are located to the run's
   ``event_tol`` on top of it;
5. is deterministic (same inputs, bit-identical result) and keeps no state between calls;
6. optionally takes a keyword ``reuse``: then callers that use only the solution, not ``lu``
   (the trial points of event location), pass a relative distance within which it may solve
   with an earlier iterate's factorisation (chord steps, :func:`~contcore.newton.bordered_newton`;
   never a matrix-free solver, which has none); the solution must meet item 4 all the same.

:func:`check_corrector` refuses, with a :class:`~contcore.errors.ProblemSpecError`, an
object that cannot be such a callable; a result that is not a ``NewtonResult`` is refused
when it arrives (:func:`checked_result`).
"""

from __future__ import annotations

import inspect
from typing import Protocol

import numpy as np

from contcore.errors import ProblemSpecError
from contcore.newton import NewtonResult, WorkCounters

#: the arguments the atlas passes, in order (``tol`` and ``max_iter`` by keyword)
ARGUMENTS = ("system", "x0", "row", "target", "counters")


class Corrector(Protocol):
    """Solves ``H(U) = 0, row . U = target`` from ``x0`` (see the module checklist)."""

    def __call__(self, system, x0: np.ndarray, row: np.ndarray, target: float,
                 counters: WorkCounters, tol: float = 1e-10, max_iter: int = 10) -> NewtonResult:
        """The corrected point, as a :class:`~contcore.newton.NewtonResult`."""


def check_corrector(corrector) -> Corrector:
    """``corrector`` if it can be called as the checklist's item 1 says, else a
    :class:`~contcore.errors.ProblemSpecError` naming what is wrong."""
    if not callable(corrector):
        raise ProblemSpecError(
            f"`corrector` = {corrector!r} is not callable; give a function "
            "corrector(system, x0, row, target, counters, tol=, max_iter=) -> NewtonResult "
            "(see contcore.corrector)")
    try:
        inspect.signature(corrector).bind(*ARGUMENTS, tol=1e-10, max_iter=10)
    except TypeError as exc:
        raise ProblemSpecError(
            f"`corrector` {getattr(corrector, '__name__', corrector)!r} cannot be called as "
            f"corrector(system, x0, row, target, counters, tol=, max_iter=) ({exc}); see the "
            "checklist in contcore.corrector") from None
    except ValueError:  # a builtin without a signature: trust it, the result is checked
        pass
    return corrector


def takes_reuse(corrector) -> bool:
    """Whether ``corrector`` takes the optional keyword ``reuse`` (checklist item 6)."""
    try:
        return "reuse" in inspect.signature(corrector).parameters
    except (TypeError, ValueError):  # a builtin without a signature
        return False


def checked_result(result, corrector) -> NewtonResult:
    """``result`` if it is a :class:`NewtonResult`, else a :class:`ProblemSpecError`."""
    if not isinstance(result, NewtonResult):
        raise ProblemSpecError(
            f"corrector {getattr(corrector, '__name__', corrector)!r} returned "
            f"{type(result).__name__}, not a contcore.newton.NewtonResult; see contcore.corrector")
    return result
