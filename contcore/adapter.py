"""The seam between the atlas and a discretisation that adapts itself (mesh adaptation).

A problem whose unknowns discretise a function (a collocation mesh, a Fourier series) may
move its discretisation while it is continued: every ``every`` accepted steps the atlas calls
each of the problem's adapters (:meth:`contcore.problem.ProblemBuilder.add_adapter`) with the
current point, and continues with what it returns (COCO's ``remesh``, AUTO's mesh
adaptation).  The functions other plugins and users added to the problem are re-created on
the new one by their own ``remesh`` behaviour (:meth:`contcore.problem.Problem.carrying`).

To implement an adapter you need a callable ``adapter(problem, u, t)`` that:

1. receives the problem being continued, the current point's unknowns ``u`` and the ``u``
   part of the unit tangent ``t`` (the active parameters are the atlas's and are kept);
2. returns ``None`` when the discretisation stays (the common case: decide cheaply), or a
   triple ``(new_problem, new_u, new_t)``: the *base* problem rebuilt on the new
   discretisation (without the functions added to it by ``ProblemBuilder.extend``: the atlas
   re-creates those), the point and the tangent moved onto it (same parameter values;
   ``new_u`` a solution of the new problem to the discretisation's accuracy);
3. keeps the continuation parameters (the same names, in the same order) and their values;
4. raises :class:`~contcore.errors.ConvergenceError` when it cannot meet its own accuracy
   (the run then ends with an ``MX`` point, reason ``adaptation``), never silently keeps a
   discretisation it judged too coarse;
5. is deterministic and keeps no state between calls (what it needs goes into the new
   problem's data or metadata, so a resumed run adapts the same way).

:func:`check_adapter` refuses an object that cannot be called so, and
:func:`checked_adaptation` a return value that is neither ``None`` nor such a triple, each
with a :class:`~contcore.errors.ProblemSpecError`.
"""

from __future__ import annotations

import inspect
from typing import Protocol

import numpy as np

from contcore.errors import ProblemSpecError


class Adaptation(Protocol):
    """Moves a continued problem onto a new discretisation (see the module checklist)."""

    def __call__(self, problem, u: np.ndarray, t: np.ndarray):
        """``None`` or ``(new_problem, new_u, new_t)``."""


def _name(fn) -> str:
    return getattr(fn, "__name__", repr(fn))


def check_adapter(fn) -> Adaptation:
    """``fn`` if it can be called as ``fn(problem, u, t)``, else a :class:`ProblemSpecError`."""
    if not callable(fn):
        raise ProblemSpecError(
            f"adapter {fn!r} is not callable; give a function adapter(problem, u, t) -> None or "
            "(new_problem, new_u, new_t) (see contcore.adapter)")
    try:
        inspect.signature(fn).bind("problem", "u", "t")
    except TypeError as exc:
        raise ProblemSpecError(
            f"adapter {_name(fn)!r} cannot be called as adapter(problem, u, t) ({exc}); see the "
            "checklist in contcore.adapter") from None
    except ValueError:  # a builtin without a signature: its results are checked
        pass
    return fn


def checked_adaptation(out, fn, previous):
    """``out`` if it is ``None`` or ``(problem, u, t)`` with ``u`` and ``t`` of the new
    problem's size and the parameters of ``previous`` (the problem adapted), else a
    :class:`ProblemSpecError` naming the adapter."""
    if out is None:
        return None
    from contcore.problem import Problem

    if not (isinstance(out, tuple) and len(out) == 3 and isinstance(out[0], Problem)):
        raise ProblemSpecError(
            f"adapter {_name(fn)!r} returned {type(out).__name__}, not None or "
            "(new_problem, new_u, new_t); see contcore.adapter")
    problem, u, t = out
    if np.shape(u) != (problem.dim,) or np.shape(t) != (problem.dim,):
        raise ProblemSpecError(
            f"adapter {_name(fn)!r} returned u of shape {np.shape(u)} and t of shape {np.shape(t)} "
            f"for a problem of {problem.dim} unknowns")
    if problem.parameters != previous.parameters:
        raise ProblemSpecError(
            f"adapter {_name(fn)!r} changed the continuation parameters from {previous.parameters} "
            f"to {problem.parameters}; an adapter moves the discretisation only")
    return out
