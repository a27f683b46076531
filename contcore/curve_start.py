"""Start data of a two-parameter (codimension-two) curve: the problem and how to run it."""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.atlas import Continuation
from contcore.problem import Problem


@frozen(kw_only=True, eq=False)
class CurveStart:
    """A codimension-two curve problem ready for :class:`~contcore.atlas.Continuation`.

    Parameters
    ----------
    problem : Problem
        The extended (augmented) problem; its ``u0`` lies on the curve.
    active : tuple of str
        The parameters a run must free: the two curve parameters first (the first one sets
        the positive direction), then any further ones the formulation needs (the period
        ``T`` of an autonomous cycle).
    curve_parameters : tuple of str
        The two parameters spanning the curve; ``EX`` events are requested for both.
    parent : tuple or None
        ``(run, label)`` of the point the curve starts from (branch-graph edge).
    tangent : array or None
        Start direction over ``(u, active)`` where the start is a branch point of the
        augmented system (the Hopf curve at a BT point, which also contains the fold curve);
        passed as the kernel's ``start_tangent``.
    """

    problem: Problem
    active: tuple = field(converter=tuple)
    curve_parameters: tuple = field(converter=tuple)
    parent: tuple | None = None
    tangent: np.ndarray | None = None

    def continuation(self, **kwargs) -> Continuation:
        """A :class:`Continuation` of the curve with ``active``, ``parent`` and ``extrema`` set.

        ``kwargs`` go to :class:`Continuation` (``bounds``, ``settings``, ``name``, ...);
        an explicit ``extrema`` or ``parent`` there overrides the defaults.
        """
        kwargs.setdefault("extrema", self.curve_parameters)
        kwargs.setdefault("parent", self.parent)
        if self.tangent is not None:
            kwargs.setdefault("start_tangent", self.tangent)
        return Continuation(self.problem, active=self.active, **kwargs)

    def study_arguments(self) -> dict:
        """Keyword arguments for ``Study.run(name, problem, **arguments)``."""
        arguments = {"active": self.active, "extrema": self.curve_parameters, "parent": self.parent}
        if self.tangent is not None:
            arguments["start_tangent"] = self.tangent
        return arguments
