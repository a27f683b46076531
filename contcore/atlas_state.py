"""The mutable state of a continuation run: its points, labels, work counters and how it ended.

The :class:`~contcore.atlas.Continuation` driver appends to an :class:`AtlasState` while its
:class:`~contcore.run_spec.RunSpec` stays fixed (BifurcationKit's ``ContState``).  Readers
(the study writing a run while it progresses, progress lines, a user stepping a run by
hand) see it through read-only views: :attr:`AtlasState.special_points` and
:meth:`AtlasState.sweep`.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

import numpy as np
from attrs import define, field

from contcore.branch import Branch, Point, SpecialPoint, point_columns
from contcore.newton import WorkCounters

log = logging.getLogger(__name__)

# an event within this relative distance of the last label of its type is that label again
# (events are located to ``event_tol`` in arclength; 1e-6 leaves room for two test functions
# locating one zero from different sides)
REPEAT_TOL = 1e-6

#: run status from the keywords of :attr:`AtlasState.ends`: any failure makes it "failed",
#: else a run cut short (step limit, signal) is "stopped"; bounds, terminal events and closed
#: loops end a run "ok"
END_STATUS = {"bound": "ok", "terminal-event": "ok", "closed-loop": "ok", "max-steps": "stopped",
              "SIGINT": "stopped", "SIGTERM": "stopped", "corrector": "failed",
              "adaptation": "failed", "error": "failed"}


def status_of(ends) -> str:
    """The run status (``ok``, ``stopped``, ``failed``) of the end keywords ``ends``."""
    found = {END_STATUS[e] for e in ends}
    return next((s for s in ("failed", "stopped") if s in found), "ok")


class ReadOnlyView(Sequence):
    """A live, read-only sequence over a list the state owns (no copy; slices are tuples)."""

    __slots__ = ("_items",)

    def __init__(self, items: list):
        self._items = items

    def __getitem__(self, index):
        if isinstance(index, slice):
            return tuple(self._items[index])
        return self._items[index]

    def __len__(self) -> int:
        return len(self._items)

    def __repr__(self) -> str:
        return f"ReadOnlyView({self._items!r})"


@define
class AtlasState:
    """Points, labels and counters of one run so far.

    Attributes
    ----------
    counters : WorkCounters
        Residuals, Jacobians, factorisations and iterations so far.
    status : str
        ``running``, then ``ok``, ``stopped`` or ``failed`` (:func:`status_of`).
    ends : list of str
        How the run ended, one keyword per event (:data:`END_STATUS`).
    message : str
        The same in words, one clause per event.
    ordering : str
        Column ordering of the sparse LU chosen at the start (by fill).
    current : tuple or None
        ``(direction, system)`` of the sweep in progress.
    """

    counters: WorkCounters = field(factory=WorkCounters)
    status: str = "running"
    ends: list = field(factory=list)
    message: str = ""
    ordering: str = "COLAMD"
    current: tuple | None = None
    _points: dict = field(factory=lambda: {1: [], -1: []})
    _specials: list = field(factory=list)
    _label: int = 0

    # -- read-only views ------------------------------------------------------------------
    @property
    def special_points(self) -> ReadOnlyView:
        """The labelled points found so far, in label order.

        Each point's ``index`` counts along its own sweep (``direction`` +1 or -1, the start
        is index 0 of the forward sweep); :meth:`branch` gives positions along the branch.
        """
        return ReadOnlyView(self._specials)

    def sweep(self, direction: int) -> ReadOnlyView:
        """The accepted points of the sweep in ``direction`` (+1 holds the start), in the order
        they were computed."""
        return ReadOnlyView(self._points[direction])

    def ordered(self, directions) -> list:
        """Accepted points ordered along the curve.

        A run in both directions: the backward sweep reversed, then the start and the
        forward sweep.  A run in direction ``-1`` only: the start, then the points in the
        order they were computed (AUTO's order; ``columns[-1]`` is where the run ended).
        """
        if 1 not in directions:
            return self._points[1] + self._points[-1]
        return self._points[-1][::-1] + self._points[1]

    # -- changes --------------------------------------------------------------------------
    def add_point(self, direction, u, tangent, params, columns, arclength, step, tests) -> Point:
        """Append an accepted point to the sweep in ``direction``."""
        point = Point(index=len(self._points[direction]), u=u, tangent=tangent, params=params,
                      columns=columns, direction=direction, arclength=arclength, step=step, tests=tests)
        self._points[direction].append(point)
        return point

    def label(self, kind, point: Point, metadata, run_name: str, uncertainty: float = float("nan")) -> SpecialPoint:
        """Label ``point`` as a special point of type ``kind`` (the next label number), a
        located event with its ``uncertainty`` (:class:`SpecialPoint`)."""
        self._label += 1
        sp_ = SpecialPoint(label=self._label, kind=str(kind), index=point.index, u=point.u,
                           tangent=point.tangent, params=point.params, columns=point.columns,
                           metadata=dict(metadata), direction=point.direction, step=point.step,
                           uncertainty=float(uncertainty))
        self._specials.append(sp_)
        log.info("run %s: %s%d at %s", run_name, kind, self._label, point.params)
        return sp_

    def located_before(self, kind, u) -> bool:
        """Whether the last label of type ``kind`` lies at ``u`` already (to ``REPEAT_TOL``).

        Two test functions with a common zero (the determinant test and a plugin's BP test)
        locate one point twice on a step, and a run crawling at ``hmin`` past a singular
        point sees a tangent component flip sign on every step: the point is labelled once.
        """
        for sp_ in reversed(self._specials):
            if sp_.kind != kind:
                continue
            if sp_.u.shape != u.shape:
                return False
            scale = 1.0 + float(np.linalg.norm(u))
            return float(np.linalg.norm(sp_.u - u)) <= REPEAT_TOL * scale
        return False

    def last_point(self, direction) -> Point:
        """The last accepted point of the sweep in ``direction`` (the start before its first)."""
        return self._points[direction][-1] if self._points[direction] else self._points[1][0]

    def last_is_labelled(self, point: Point) -> bool:
        """Whether the latest label is ``point``."""
        return bool(self._specials) and self._specials[-1].index == point.index \
            and self._specials[-1].direction == point.direction

    def say(self, text: str) -> None:
        """Add a clause to :attr:`message`."""
        self.message = text if not self.message else self.message + "; " + text

    # -- the branch -----------------------------------------------------------------------
    def branch(self, spec, settings_record: dict) -> Branch:
        """The :class:`Branch` of run ``spec`` (a :class:`~contcore.run_spec.RunSpec`) so far."""
        n_back, n_forward = len(self._points[-1]), len(self._points[1])
        ordered = self.ordered(spec.settings.directions)
        backward_only = 1 not in spec.settings.directions

        def position(sp_):
            if backward_only:
                return n_forward + sp_.index if sp_.direction == -1 else sp_.index
            return n_back - 1 - sp_.index if sp_.direction == -1 else n_back + sp_.index

        specials = tuple(
            SpecialPoint(label=sp_.label, kind=sp_.kind, index=position(sp_), u=sp_.u,
                         tangent=sp_.tangent, params=sp_.params, columns=sp_.columns,
                         metadata=sp_.metadata, direction=sp_.direction, step=sp_.step,
                         uncertainty=sp_.uncertainty)
            for sp_ in self._specials
        )
        return Branch(name=spec.name, problem=spec.problem.name, active=spec.active,
                      columns=point_columns(ordered), solutions=tuple(p.u for p in ordered),
                      special_points=specials, status=self.status,
                      message=self.message or "finished", parent=spec.parent,
                      settings=settings_record, ends=tuple(self.ends))
