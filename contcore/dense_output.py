r"""Dense output of a run: its solution between the stored points, and quantities evaluated on it.

A run stores the unknowns ``u_k`` of its points.  Between two neighbours the solution curve
is approximated by the cubic Hermite interpolant in the chord length
``h_k = ||u_{k+1} - u_k||`` through the points and the curve's unit tangents ``t_k``:

.. math::

    u(\tau) = (2\tau^3 - 3\tau^2 + 1)\, u_k + (\tau^3 - 2\tau^2 + \tau)\, h_k t_k
            + (-2\tau^3 + 3\tau^2)\, u_{k+1} + (\tau^3 - \tau^2)\, h_k t_{k+1},
    \qquad \tau \in [0, 1],

whose distance to the curve is ``O(h^4)`` (the chord length differs from the arclength by
``O(h^3)``; de Boor, *A Practical Guide to Splines*, ch. IV), against ``O(h^2)`` for the
straight chord.  The tangent at a point is the unit null vector of the Jacobian of the
run's defining system, the zero functions ``F(u) = 0`` and the monitors of its fixed
parameters ``g_i(u) = const``, oriented along the run (Keller's pseudo-arclength tangent).
The tangents the atlas saves belong to the labelled points only, so they are recomputed here
from the problem rebuilt for the run.

The plotted quantities are then evaluated on ``u(tau)`` with the problem's own functions:
continuation parameters by their monitors, outputs (``amp.<output>``, norms) by
:meth:`~contcore.problem.Problem.output_values`, at as many values of ``tau`` as make every
drawn piece short (:data:`VISIBLE`); intervals already that short keep their chord.  A run is not evaluated densely, and
:class:`DenseOutputUnavailable` says why, where that is not exact: a problem whose mesh
adapts along the run (the unknowns of two stored points need not share one mesh), a
matrix-free problem (no assembled Jacobian to give the tangent) or a column that is
neither a parameter nor an output (a test column such as ``multipliers``).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from attrs import frozen

from contcore.errors import ContcoreError


class DenseOutputUnavailable(ContcoreError):
    """A run's curve cannot be evaluated between its points; the message says why."""


#: Largest move of a drawn piece, as a fraction of each column's range over the run (20
#: pixels of a 1000-pixel axis): an interval over which some column moves by more is cut into
#: pieces evaluated on the solution; a chord that short is within a fraction of a pixel of the
#: curve (its sagitta ``L^2 / 8 R`` is 0.25 pixel at a radius of curvature of 200 pixels).
VISIBLE = 2e-2


@frozen(kw_only=True)
class DenseColumns:
    """Columns of a run on values of ``tau`` in each interval between its points.

    ``values[name][k]`` runs from point ``k`` (``tau = 0``) to point ``k + 1`` (``tau = 1``)
    in ``pieces[k]`` equal steps of ``tau`` (``pieces[k] = 1``: the two stored ends only).
    """

    values: dict
    pieces: np.ndarray

    @property
    def dense(self) -> np.ndarray:
        """Which intervals were evaluated between their points."""
        return self.pieces > 1


def check_dense(branch, problem, names) -> None:
    """Raise :class:`DenseOutputUnavailable` unless ``names`` of ``branch`` can be evaluated densely."""
    if problem is None:
        raise DenseOutputUnavailable(f"run {branch.name!r} saved no rebuild specification (its problem cannot be "
                                     "rebuilt)")
    if problem.adapters:
        raise DenseOutputUnavailable(f"run {branch.name!r} adapts its mesh along the run: its stored points need "
                                     "not share one mesh")
    if problem.matrix_free:
        raise DenseOutputUnavailable(f"run {branch.name!r} is matrix-free: no assembled Jacobian for its tangents")
    sizes = {u.size for u in branch.solutions}
    if sizes != {problem.dim}:
        raise DenseOutputUnavailable(f"run {branch.name!r} has solutions of {sorted(sizes)} unknowns, its rebuilt "
                                     f"problem {problem.dim}")
    known = set(problem.parameters) | set(problem.output_names)
    missing = [n for n in names if n not in known]
    if missing:
        raise DenseOutputUnavailable(
            f"column(s) {missing} of run {branch.name!r} are neither parameters nor outputs of its problem "
            "(test columns are computed at the stored points only)")


def curve_tangent(problem, active, u: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """Unit tangent at ``u`` of the curve ``F(u) = 0``, fixed monitors constant, along ``direction``."""
    fixed = [i for i, name in enumerate(problem.parameters) if name not in active]
    rows = [sp.csr_array(problem.jacobian(u))]
    if fixed:
        rows.append(sp.csr_array(problem.monitor_jacobian(u))[fixed])
    d = direction / np.linalg.norm(direction)
    matrix = sp.vstack(rows + [sp.csr_array(d[None, :])], format="csc")
    if matrix.shape != (u.size, u.size):
        raise DenseOutputUnavailable(
            f"the defining system of the run has {matrix.shape[0] - 1} equations for {u.size} unknowns, not one "
            "fewer: the run's active parameters do not match its problem")
    rhs = np.zeros(u.size)
    rhs[-1] = 1.0
    t = spla.spsolve(matrix, rhs)
    norm = np.linalg.norm(t)
    if not np.isfinite(norm) or norm == 0.0:
        raise DenseOutputUnavailable("the tangent of the run is not defined at a stored point (singular system)")
    return t / norm


def hermite(u0, t0, u1, t1, tau: np.ndarray) -> np.ndarray:
    """Rows ``u(tau)`` of the cubic Hermite interpolant of the module docstring."""
    h = np.linalg.norm(u1 - u0)
    tau = np.asarray(tau, float)[:, None]
    return ((2 * tau**3 - 3 * tau**2 + 1) * u0 + (tau**3 - 2 * tau**2 + tau) * h * t0
            + (-2 * tau**3 + 3 * tau**2) * u1 + (tau**3 - tau**2) * h * t1)


def _pieces(branch, names, threshold: float, most: int) -> np.ndarray:
    """Pieces per interval: its largest move over ``threshold`` of a column's range, rounded up
    (at most ``most``; 1 where no column moves by more)."""
    moves = np.zeros(max(branch.n_points - 1, 0))
    for name in names:
        v = np.asarray(branch.column(name), float)
        span = np.nanmax(v) - np.nanmin(v) if np.isfinite(v).any() else 0.0
        if span > 0:
            moves = np.fmax(moves, np.abs(np.diff(v)) / span)
    if threshold <= 0:
        return np.full(moves.size, most)
    return np.clip(np.ceil(moves / threshold), 1, most).astype(int)


def dense_columns(branch, problem, names, per_interval: int = 8, threshold: float = VISIBLE) -> DenseColumns:
    """``names`` (parameters or outputs) of ``branch`` on its Hermite-interpolated solutions.

    ``problem`` is the run's problem rebuilt at one of its points (:func:`problem_of_run`).
    An interval is cut into pieces over which no column moves by more than ``threshold`` of
    its range over the run, at most ``per_interval`` (``threshold = 0``: ``per_interval``
    pieces everywhere).  Raises :class:`DenseOutputUnavailable` (see :func:`check_dense`).
    """
    check_dense(branch, problem, names)
    U = np.vstack(branch.solutions)
    n = U.shape[0]
    pieces = _pieces(branch, names, threshold, int(per_interval))
    values = {name: [] for name in names}
    stored = {name: np.asarray(branch.column(name), float) for name in names}
    if n < 2:
        return DenseColumns(values=values, pieces=pieces)
    needed = sorted({j for k in np.flatnonzero(pieces > 1) for j in (k, k + 1)})
    tangents, problems = {}, {}
    for k in needed:
        # the problem as the run had it at this point (a phase condition refers to the point's
        # own orbit); the chord through the neighbours orients the tangent along the run
        here = problem.updated(U[k])
        direction = U[min(k + 1, n - 1)] - U[max(k - 1, 0)]
        tangents[k] = curve_tangent(here, branch.active, U[k], direction)
        problems[k] = here
    for k in range(n - 1):
        ends = {name: stored[name][k:k + 2] for name in names}
        if pieces[k] == 1:
            for name in names:
                values[name].append(ends[name])
            continue
        tau = np.linspace(0.0, 1.0, pieces[k] + 1)
        rows = hermite(U[k], tangents[k], U[k + 1], tangents[k + 1], tau)
        inner = {name: np.empty(tau.size) for name in names}
        for j in range(1, tau.size - 1):
            params = problems[k].parameter_values(rows[j])
            outputs = problems[k].output_values(rows[j]) if problems[k].outputs else {}
            for name in names:
                inner[name][j] = params[name] if name in params else outputs[name]
        for name in names:
            inner[name][0], inner[name][-1] = ends[name]
            values[name].append(inner[name])
    return DenseColumns(values=values, pieces=pieces)


def problem_of_run(study, name: str, plugins=None):
    """The problem of run ``name`` of ``study`` rebuilt at its first labelled point, or ``None``
    if the run saved no rebuild specification (:mod:`contcore.rebuild`)."""
    from contcore.plugin_manager import get_plugin_manager
    from contcore.rebuild import RebuildSpec, rebuild_problem

    specs = study.manifest(name).get("rebuild")
    if not specs:
        return None
    branch = study.load(name)
    if not branch.special_points:
        return None
    where = f"{study.folder}/{name}/run.json"
    return rebuild_problem(plugins or get_plugin_manager(), [RebuildSpec.from_json(s, where) for s in specs],
                           branch.special_points[0])
