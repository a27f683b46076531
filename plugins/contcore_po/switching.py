"""Branch switching onto curves of periodic orbits.

Each constructor returns a :class:`BranchStart`: the new problem and the direction in which
the new branch leaves the old one.  The direction is passed to the kernel as
``start_tangent``; the start-point corrector then keeps the projection of ``u`` on it fixed,
so Newton lands on the *new* branch at the prescribed amplitude instead of falling back onto
the old one (at a Hopf point the old branch is the degenerate zero-amplitude cycle; at a
period doubling it is the old orbit traversed twice).

* Hopf point of equilibria (parameters ``p_H``, frequency ``omega``, eigenvector ``q`` with
  ``J q = i omega q``): ``x(tau) = x_H + a Re(q e^{2 pi i tau})``, ``T = 2 pi / omega``.
* Period doubling (multiplier -1 with eigenvector ``v``): the orbit traversed twice on the
  doubled mesh, ``T -> 2 T`` (forced: ``periods -> 2 periods``), perturbed along the
  variational solution ``psi(tau)`` from ``psi(0) = v`` (``psi`` changes sign after one period).
* Branch point of cycles: the null vector of the extended Jacobian orthogonal to the tangent.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
import scipy.sparse.linalg as spla
from attrs import field, frozen

from contcore.arrays import readonly_float
from contcore.atlas import Continuation
from contcore.errors import ProblemSpecError
from contcore.extended_system import ExtendedSystem
from contcore.newton import WorkCounters, bordered
from contcore.problem import Problem
from contcore_po.collocation.mesh import Mesh
from contcore_po.collocation.mesh_adaptation import equidistributed_mesh, transfer
from contcore_model.hopf import hopf_data
from contcore_model.vector_field import VectorField
from contcore_po.floquet import variational_solution
from contcore_po.periodic_orbit import (
    OrbitSpec,
    multipliers_at,
    orbit_problem,
    parameter_vector,
    rotations_of,
    segment_of,
)


@frozen(kw_only=True, eq=False)
class BranchStart:
    """A problem together with the direction of the branch that starts at its ``u0``.

    Parameters
    ----------
    problem : Problem
        The new periodic-orbit problem (``u0`` on or next to the new branch).
    direction : (problem.dim,) array
        Direction of the new branch in ``u`` (unit norm).
    parameter_direction : dict
        Components of the direction along continuation parameters (default 0).
    parent : tuple or None
        ``(run, label)`` of the point switched from, for ``Continuation(parent=...)``.
    """

    problem: Problem
    direction: np.ndarray = field(converter=readonly_float)
    parameter_direction: Mapping[str, float] = field(factory=dict)
    parent: tuple | None = None

    def start_tangent(self, active) -> np.ndarray:
        """The kernel's ``start_tangent`` over ``(u, active parameters)``."""
        active = _names(active)
        tail = [float(self.parameter_direction.get(a, 0.0)) for a in active]
        t = np.concatenate([self.direction, tail])
        return t / np.linalg.norm(t)

    def continuation(self, active, **kwargs) -> Continuation:
        """A :class:`~contcore.atlas.Continuation` along the new branch.

        ``start_tangent`` and ``parent`` are set (an explicit ``parent`` in ``kwargs`` wins);
        the other ``kwargs`` (``bounds``, ``settings``, ``name``, ...) are passed on.  Use
        ``settings.directions = (1,)`` to leave the old branch only in the new direction.
        """
        kwargs.setdefault("parent", self.parent)
        return Continuation(self.problem, active=_names(active),
                            start_tangent=self.start_tangent(active), **kwargs)

    def study_arguments(self, active) -> dict:
        """Keyword arguments for ``Study.run(name, start.problem, **arguments, ...)``."""
        return {"active": _names(active), "parent": self.parent,
                "start_tangent": self.start_tangent(active)}


def _names(active) -> tuple:
    return (active,) if isinstance(active, str) else tuple(active)


def _spec(field: VectorField, ncol: int, options: dict, periods: int = 1) -> OrbitSpec:
    return OrbitSpec(field=field, ncol=ncol, periods=periods, **options)


def cycles_from_hopf(field: VectorField, point=None, *, x=None, p=None, omega=None, eigenvector=None,
                     amplitude: float = 1e-2, ntst: int = 20, ncol: int = 4, parent=None,
                     **options) -> BranchStart:
    """Start the family of cycles born at a Hopf point of equilibria.

    Parameters
    ----------
    field : VectorField
        Autonomous vector field.
    point : SpecialPoint, optional
        An ``HB`` point of a ``contcore_ep`` run: ``x`` is read from ``point.u[:dim]``, ``p``
        from ``point.params``, ``omega`` from the column or metadata ``"omega"`` and the
        eigenvector from the metadata ``"ep.hopf_vector"`` (complex, or real and imaginary
        parts stacked as ``(2, dim)``) where the point carries them; otherwise both come from
        the eigenproblem of ``f_x(x, p)`` (:func:`contcore_model.hopf.hopf_data`).
    x, p, omega, eigenvector : optional
        The same data given directly (they override the point's); ``omega`` and
        ``eigenvector`` default to those of :func:`contcore_model.hopf.hopf_data`.
    amplitude : float
        ``max_tau |x(tau) - x_H|`` of the first cycle.
    ntst, ncol : int
        Mesh of the new problem.
    parent : tuple, optional
        ``(run, label)``; defaults to nothing (pass it to record the branch-graph edge).
    **options
        Further :class:`~contcore_po.periodic_orbit.OrbitSpec` fields (``period_threshold``,
        ``adaptation``, ``unstable_tol``, ``name``).
    """
    if not field.autonomous:
        raise ProblemSpecError(f"cycles_from_hopf: {field.name!r} is forced; Hopf points need an autonomous field")
    if point is not None:
        meta = dict(point.metadata)
        cols = dict(point.columns)
        x = np.asarray(point.u[: field.dim]) if x is None else x
        p = dict(point.params) if p is None else p
        omega = (cols.get("omega", meta.get("omega")) if omega is None else omega)
        eigenvector = meta.get("ep.hopf_vector") if eigenvector is None else eigenvector
    if x is None or p is None:
        raise ProblemSpecError(
            "cycles_from_hopf: need the Hopf state `x` and parameters `p` (directly or from an HB point)"
        )
    if omega is None or eigenvector is None:
        hopf = hopf_data(field, x, parameter_vector(field, p))
        omega = hopf.omega if omega is None else omega
        eigenvector = hopf.vector if eigenvector is None else eigenvector
    q = np.asarray(eigenvector)
    if q.ndim == 2 and q.shape == (2, field.dim):
        q = q[0] + 1j * q[1]
    q = np.asarray(q, complex).reshape(-1)
    omega = float(np.real(np.asarray(omega).reshape(-1)[0]))
    if q.size != field.dim or omega <= 0 or np.linalg.norm(q) == 0:
        raise ProblemSpecError(
            f"cycles_from_hopf: `eigenvector` must have {field.dim} nonzero entries and `omega` "
            f"= {omega} must be > 0"
        )
    spec = _spec(field, ncol, options)
    mesh = Mesh.uniform(ntst, ncol)
    wave = np.exp(2j * np.pi * mesh.base_times)[:, None] * q[None, :]
    shape = np.real(wave)
    shape = shape / np.max(np.abs(shape))
    xb = np.asarray(x, float)[None, :] + amplitude * shape
    problem = orbit_problem(spec, mesh, xb, 2.0 * np.pi / omega, parameter_vector(field, p))
    direction = np.zeros(problem.dim)
    direction[: xb.size] = shape.ravel() / np.linalg.norm(shape)
    return BranchStart(problem=problem, direction=direction, parent=parent)


def doubled_cycles(field: VectorField, point, *, amplitude: float = 1e-2, ntst: int | None = None,
                   parent=None, **options) -> BranchStart:
    """Start the period-doubled family at a ``PD`` point of a ``contcore_po`` run.

    Parameters
    ----------
    field : VectorField
        The vector field of the run the point belongs to.
    point : SpecialPoint
        A PD point (its ``u``, ``params`` and ``coll.*``/``po.*`` metadata are used).
    amplitude : float
        ``max_tau |psi(tau)|`` of the perturbation along the Floquet eigenfunction.
    ntst : int, optional
        Mesh intervals of the doubled orbit (AUTO's NTST of the new run).  By default the
        point's mesh traversed twice, ``2 ntst`` intervals; otherwise the doubled orbit is
        moved onto ``ntst`` intervals equidistributing its collocation error.
    parent : tuple, optional
        ``(run, label)`` for provenance.
    **options
        Further :class:`~contcore_po.periodic_orbit.OrbitSpec` fields of the new problem.
    """
    if ntst is not None and (int(ntst) != ntst or ntst < 1):
        raise ProblemSpecError(f"doubled_cycles: `ntst` must be a positive integer, got {ntst!r}")
    segment = segment_of(field, point.metadata)
    v = np.asarray(point.u, float)
    x, period, p = segment.split(v)
    floquet = multipliers_at(segment, v)
    k = int(np.argmin(np.abs(floquet.multipliers + 1.0)))
    mu = floquet.multipliers[k]
    if abs(mu + 1.0) > 0.1:
        raise ProblemSpecError(
            f"doubled_cycles: the point has no Floquet multiplier near -1 (closest {mu:.4g}); "
            "pass a PD point"
        )
    vals, vecs = np.linalg.eig(floquet.monodromy)
    eig = np.real(vecs[:, int(np.argmin(np.abs(vals - mu)))])
    psi = variational_solution(segment.state_blocks(v), segment.dim, eig)
    mesh = segment.mesh
    breaks = np.concatenate([0.5 * mesh.breaks, 0.5 + 0.5 * mesh.breaks[1:]])
    doubled = Mesh(breaks, mesh.basis)
    shape = np.concatenate([psi[:-1], np.real(mu) * psi])
    shape = shape / np.max(np.abs(shape))
    # a rotation traversed twice gains twice its turns
    windings = np.asarray(rotations_of(point.metadata) or np.zeros(field.dim, dtype=int))
    x2 = np.concatenate([x[:-1], x + 2.0 * np.pi * windings]) + amplitude * shape
    options.setdefault("rotations", tuple(2 * windings) if np.any(windings) else ())
    if ntst is not None:
        moved = equidistributed_mesh(doubled, x2, int(ntst))
        x2, shape = transfer(doubled, moved, x2), transfer(doubled, moved, shape)
        doubled = moved
    periods = 2 * segment.periods if not field.autonomous else 1
    spec = _spec(field, mesh.ncol, options, periods=periods)
    problem = orbit_problem(spec, doubled, x2, 2.0 * period, p)
    direction = np.zeros(problem.dim)
    direction[: x2.size] = shape.ravel() / np.linalg.norm(shape)
    return BranchStart(problem=problem, direction=direction, parent=parent)


def cycles_from_branch_point(field: VectorField, point, active, *, amplitude: float = 1e-2,
                             parent=None, **options) -> BranchStart:
    """Start the second branch of cycles through a ``BP`` point of a ``contcore_po`` run.

    At a simple branch point the extended Jacobian ``H_U`` of the run has a two-dimensional
    null space spanned by the tangent ``t`` of the old branch and a vector ``phi``; ``phi`` is
    the null vector of the square matrix ``[H_U; t^T]`` (singular there), found by two steps of
    inverse iteration on its sparse LU.

    Parameters
    ----------
    field : VectorField
        The vector field of the run.
    point : SpecialPoint
        A BP point (kernel ``detect_bp=True``) of a run of the same problem family.
    active : sequence of str
        The active parameters of that run (the ones the new run frees as well).
    amplitude : float
        Size of the displacement along ``phi`` in ``u`` (Euclidean norm).
    parent : tuple, optional
        ``(run, label)`` for provenance.
    **options
        Further :class:`~contcore_po.periodic_orbit.OrbitSpec` fields of the new problem.
    """
    active = _names(active)
    segment = segment_of(field, point.metadata)
    v = np.asarray(point.u, float)
    x, period, p = segment.split(v)
    options.setdefault("rotations", rotations_of(point.metadata))
    spec = _spec(field, segment.mesh.ncol, options, periods=segment.periods)
    problem = orbit_problem(spec, segment.mesh, x, period, p)
    system = ExtendedSystem(problem, active, dict(point.params), WorkCounters())
    U = np.concatenate([v, [point.params[a] for a in active]])
    tangent = np.asarray(point.tangent, float)
    if tangent.shape != U.shape:
        raise ProblemSpecError(
            f"cycles_from_branch_point: the point's tangent has length {tangent.size}, expected "
            f"{U.size} for active parameters {active}"
        )
    lu = spla.splu(bordered(system.jacobian(U), tangent))
    phi = np.random.default_rng(1).standard_normal(U.size)
    for _ in range(2):
        phi = lu.solve(phi)
        phi = phi - (phi @ tangent) * tangent / (tangent @ tangent)
        phi = phi / np.linalg.norm(phi)
    u_new = v + amplitude * phi[: v.size]
    xs, ts, ps = segment.split(u_new)
    problem = orbit_problem(spec, segment.mesh, xs, ts, ps)
    return BranchStart(problem=problem, direction=phi[: v.size],
                       parameter_direction={a: float(phi[v.size + j]) for j, a in enumerate(active)},
                       parent=parent)
