"""Results of a continuation run: points, labelled special points, the branch."""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly
from contcore.errors import ProblemSpecError
from contcore.special_points import point_type


@frozen(kw_only=True, eq=False)
class Point:
    """An accepted point of a run.

    ``u`` is the problem's unknown vector, ``tangent`` the unit tangent over ``u`` and the
    active parameters, ``params`` all parameter values, ``columns`` the test columns.
    """

    index: int
    u: np.ndarray = field(converter=readonly)
    tangent: np.ndarray = field(converter=readonly)
    params: Mapping[str, float]
    columns: Mapping[str, Any]
    direction: int
    arclength: float
    step: float
    tests: np.ndarray = field(converter=readonly)


@frozen(kw_only=True, eq=False)
class SpecialPoint:
    """A labelled point: event type, full solution, parameters and test columns.

    ``index`` is the point's position along the branch; ``metadata`` holds the arrays the
    problem's plugins need to rebuild a problem from this point (meshes, eigenvectors).
    ``uncertainty`` is the arclength width of the bracket a located event was left in
    (:attr:`contcore.event_location.Event.width`; NaN for labels that are no located event:
    the start, the ends): a zero found to the event tolerance has a width below ten
    tolerances, one whose test has no value near it (bound-guarded Floquet tests) about the
    width of that zone.  A parameter crossing an event is uncertain by about
    ``uncertainty |d param / ds|``; at a fold, where it is stationary, by far less.
    """

    label: int
    kind: str
    index: int
    u: np.ndarray = field(converter=readonly)
    tangent: np.ndarray = field(converter=readonly)
    params: Mapping[str, float]
    columns: Mapping[str, Any] = field(factory=dict)
    metadata: Mapping[str, np.ndarray] = field(factory=dict)
    direction: int = 1
    step: float = float("nan")
    uncertainty: float = float("nan")

    def summary(self) -> dict:
        """JSON-ready description: label, type, index and parameter values (and the event's
        ``uncertainty`` where it has one)."""
        out = {
            "label": self.label,
            "type": self.kind,
            "index": self.index,
            "direction": self.direction,
            "step": float(self.step),
            "params": {k: float(v) for k, v in self.params.items()},
            "columns": {k: _jsonable(v) for k, v in self.columns.items()},
        }
        if np.isfinite(self.uncertainty):
            out["uncertainty"] = float(self.uncertainty)
        return out

    def _repr_html_(self) -> str:
        from contcore.report import point_html

        return point_html(self)


def _jsonable(value):
    arr = np.asarray(value)
    if np.iscomplexobj(arr):
        return {"real": arr.real.tolist(), "imag": arr.imag.tolist()}
    return arr.tolist()


@frozen(kw_only=True, eq=False)
class Branch:
    """A continuation run's result.

    Attributes
    ----------
    name : str
        Run name.
    problem : str
        Problem name.
    active : tuple of str
        Active continuation parameters.
    columns : dict of str to ndarray
        One entry per point along the curve: every parameter, ``arclength``, ``direction``,
        ``step`` and the test columns.
    solutions : tuple of ndarray
        The unknown vector of every point (lengths may differ after remeshing).
    special_points : tuple of SpecialPoint
        Labelled points in label order.
    status : str
        ``"running"`` (not finished: still running, or its process died), ``"ok"`` (every
        direction ended at a bound, a terminal event or a closed loop), ``"stopped"`` (cut
        short: step limit or signal) or ``"failed"`` (a corrector or adapter failure, MX, or
        an exception).
    ends : tuple of str
        How it ended, one keyword per event: ``bound``, ``terminal-event``, ``closed-loop``,
        ``max-steps``, ``SIGINT``, ``SIGTERM``, ``corrector``, ``adaptation``, ``error``
        (:data:`contcore.atlas_state.END_STATUS` maps each to its status).
    message : str
        Why the run ended.
    parent : tuple or None
        ``(run name, label)`` this run was started from.
    recipe : str or None
        The analysis that wrote the run (``contcore run PROBLEM RECIPE``), if recorded.
    """

    name: str
    problem: str
    active: tuple
    columns: Mapping[str, np.ndarray]
    solutions: tuple
    special_points: tuple
    status: str
    message: str
    parent: tuple | None = None
    settings: Mapping[str, Any] = field(factory=dict)
    ends: tuple = field(default=(), converter=tuple)
    recipe: str | None = None

    @property
    def n_points(self) -> int:
        """Number of points along the branch."""
        return len(self.solutions)

    @property
    def labels(self) -> tuple:
        """All labels in order."""
        return tuple(sp.label for sp in self.special_points)

    def special(self, kind: str) -> list:
        """Special points of type ``kind`` (aliases accepted), in label order."""
        kind = point_type(kind)
        return [sp for sp in self.special_points if sp.kind == kind]

    def point(self, label: int) -> SpecialPoint:
        """The special point with ``label``; a clear error lists the labels."""
        for sp in self.special_points:
            if sp.label == label:
                return sp
        raise ProblemSpecError(
            f"run {self.name!r} has no label {label}; its labels are "
            + ", ".join(f"{sp.label} ({sp.kind})" for sp in self.special_points)
        )

    def column(self, name: str) -> np.ndarray:
        """Column ``name``; a clear error lists the available ones."""
        if name not in self.columns:
            named = sorted(c for c in self.columns if not c.startswith("ds:"))
            derivatives = " (and their ds: derivatives along the arclength)" if len(named) < len(self.columns) else ""
            raise ProblemSpecError(f"run {self.name!r} has no column {name!r}; columns: {named}{derivatives}")
        return self.columns[name]

    def table(self) -> list:
        """One JSON-ready row per special point."""
        return [sp.summary() for sp in self.special_points]

    def _repr_html_(self) -> str:
        from contcore.report import branch_html

        return branch_html(self)


def stack_columns(dicts: list) -> dict:
    """Stack per-point column dicts into arrays; ragged vectors are padded with NaN."""
    names = []
    for d in dicts:
        for k in d:
            if k not in names:
                names.append(k)
    out = {}
    for name in names:
        values = [np.asarray(d.get(name, np.nan)) for d in dicts]
        width = max((v.size for v in values), default=1)
        scalar = all(v.ndim == 0 for v in values)
        dtype = complex if any(np.iscomplexobj(v) for v in values) else float
        if scalar:
            out[name] = np.array([v.item() for v in values], dtype=dtype)
            continue
        arr = np.full((len(values), width), np.nan, dtype=dtype)
        for i, v in enumerate(values):
            flat = v.reshape(-1)
            arr[i, : flat.size] = flat
        out[name] = arr
    return out


def point_columns(points) -> dict:
    """Per-point columns of ``points`` (in that order): parameters, signed ``arclength``,
    ``direction``, ``step`` and the test columns (ragged vectors padded with NaN)."""
    columns = {}
    if points:
        for name in points[0].params:
            columns[name] = np.array([p.params[name] for p in points])
        columns["arclength"] = np.array([p.direction * p.arclength for p in points])
        columns["direction"] = np.array([p.direction for p in points])
        columns["step"] = np.array([p.step for p in points])
        columns.update(stack_columns([dict(p.columns) for p in points]))
    return columns
