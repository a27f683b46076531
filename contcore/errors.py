"""The one error hierarchy of contcore.

Every user-facing failure raises a subclass of :class:`ContcoreError`.  Messages name the
argument or quantity at fault, its value, and what to try.  Numerical failure *during* a
continuation run is not an exception: the run ends with an ``MX`` point and a recorded
status (see :class:`contcore.branch.Branch`).
"""

from __future__ import annotations

import difflib


def did_you_mean(names, known) -> str:
    """``"did you mean 'max_steps'? "`` for the ``known`` names closest to the misspelt
    ``names`` (empty where none is close), to start the rest of an error message."""
    close = []
    for name in [names] if isinstance(names, str) else names:
        close += [c for c in difflib.get_close_matches(name, sorted(known), n=3, cutoff=0.5) if c not in close]
    return f"did you mean {' or '.join(repr(c) for c in close)}? " if close else ""


class ContcoreError(Exception):
    """Base class of every error raised by contcore."""


class ProblemSpecError(ContcoreError, ValueError):
    """A problem, system or run was specified inconsistently (shapes, names, counts)."""


class StartPointError(ContcoreError):
    """The corrector did not converge at the start point of a run.

    Attributes
    ----------
    history : tuple of float
        Residual norms of the Newton iterations that were tried.
    """

    def __init__(self, message: str, history: tuple[float, ...] = ()):
        super().__init__(message)
        self.history = tuple(float(h) for h in history)


class ConvergenceError(ContcoreError):
    """A Newton solve outside a continuation run failed (e.g. locating a point)."""

    def __init__(self, message: str, history: tuple[float, ...] = ()):
        super().__init__(message)
        self.history = tuple(float(h) for h in history)


class PluginError(ContcoreError):
    """A plugin or problem package is missing, duplicated or returned something invalid."""


class StorageError(ContcoreError):
    """A study folder or one of its files is unreadable, corrupt or of a newer schema."""


class StudyLockedError(StorageError):
    """Another process is writing the study (its pid and host are in the message)."""
