r"""Curves of Neimark-Sacker (torus) bifurcations of cycles in two parameters.

At a Neimark-Sacker point the cycle ``v = (x, [T], p)`` has a pair of multipliers
``e^{+- i theta}``.  The complex Floquet eigenfunction ``w = w_r + i w_i`` solves the
linearised collocation problem of the orbit (the same discretisation as the orbit and its
monodromy matrix, :mod:`contcore_po.codim2.eigenfunction`) with a rotated boundary condition:

.. math::
    r_x(v) w_r = 0, \quad r_x(v) w_i = 0, \quad
    \begin{pmatrix} w_r(1) \\ w_i(1) \end{pmatrix} =
    \begin{pmatrix} \cos\theta & -\sin\theta \\ \sin\theta & \cos\theta \end{pmatrix}
    \begin{pmatrix} w_r(0) \\ w_i(0) \end{pmatrix},

    \tfrac{1}{N} (w_r^T w_r + w_i^T w_i) = 1, \qquad
    \tfrac{1}{N} (\hat w_r^T w_i - \hat w_i^T w_r) = 0,

the last row fixing the complex phase of ``w`` against the previous accepted point's
``\hat w`` (AUTO's TR continuation and MATCONT's ``NS`` curve use the same real pair with
the angle ``theta`` as an unknown).  Unknowns added: ``2 N dim + 1``; equations added:
``2 N dim + 2``, so two system parameters are free (plus ``T`` for an autonomous cycle).

Strong resonances are zeros of ``theta - 2 pi / q``: ``R1`` (``theta = 0``, 1:1, where the
curve meets a fold-of-cycles curve), ``R2`` (``theta = pi``, 1:2, meets a PD curve), ``R3``
(``theta = 2 pi / 3``) and ``R4`` (``theta = pi / 2``).  The other codimension-two points
(``LPNS``, ``PDNS``, ``NSNS``, Chenciner ``CH``) are those of
:mod:`contcore_po.codim2.cycle_points`.  Columns: ``ns.theta``, ``ns.d``,
``ns.rotation`` (``theta / 2 pi``), ``multipliers``, ``critical_error`` (distance of the
multipliers of the one-parameter machinery from ``e^{i theta}``), ``period``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from attrs import field, frozen

from contcore.curve_start import CurveStart
from contcore.errors import ProblemSpecError
from contcore.problem import ProblemBuilder, TestResult
from contcore.rebuild import RebuildSpec, resolve
from contcore_model.vector_field import VectorField, check_curve_parameters
from contcore_po.collocation.segment import CollocationSegment
from contcore_po.codim2.eigenfunction import EigenfunctionEquations
from contcore_po.codim2.cycle_points import EVENTS, classify_point, point_tests
from contcore_po.codim2.extended_orbit import START_TOLERANCE, TRIVIAL_TOL, copy_orbit, orbit_unknowns
from contcore_po.floquet import variational_solution
from contcore_po.periodic_orbit import (PERIOD, OrbitSpec, multiplier_error, multipliers_at, orbit_problem,
                                        rotations_of)

#: the resonance events and their angles theta = 2 pi / q
RESONANCES = (("R1", 0.0), ("R2", np.pi), ("R3", 2.0 * np.pi / 3.0), ("R4", np.pi / 2.0))


@frozen(kw_only=True, eq=False)
class NeimarkSackerEquations:
    """The rows of the module docstring over ``z = (v, w_r, w_i, theta)``."""

    segment: CollocationSegment
    linear: EigenfunctionEquations = field(init=False)

    def __attrs_post_init__(self):
        object.__setattr__(self, "linear", EigenfunctionEquations(segment=self.segment, sign=1.0,
                                                                  with_period=False))

    @property
    def n_rows(self) -> int:
        """``2 N dim + 2``."""
        return 2 * (self.segment.n_equations + self.segment.dim) + 2

    def split(self, z: np.ndarray):
        """``(v, w_r, w_i, theta)``."""
        nv, nx = self.segment.n_unknowns, self.segment.n_states
        return z[:nv], z[nv : nv + nx], z[nv + nx : nv + 2 * nx], float(z[nv + 2 * nx])

    def residual(self, z: np.ndarray, ref: np.ndarray) -> np.ndarray:
        """All rows; ``ref = (w_r, w_i)`` of the previous point fixes the complex phase."""
        v, wr, wi, theta = self.split(z)
        dim, npts, nx = self.segment.dim, self.segment.mesh.npoints, self.segment.n_states
        c, s = np.cos(theta), np.sin(theta)
        return np.concatenate([
            self.linear.collocation(v, wr, 0.0),
            self.linear.collocation(v, wi, 0.0),
            wr[-dim:] - c * wr[:dim] + s * wi[:dim],
            wi[-dim:] - s * wr[:dim] - c * wi[:dim],
            [(wr @ wr + wi @ wi) / npts - 1.0],
            [(ref[:nx] @ wi - ref[nx:] @ wr) / npts],
        ])

    def jacobian(self, z: np.ndarray, ref: np.ndarray) -> sp.csr_array:
        """Sparse Jacobian: exact in ``(w_r, w_i, theta)``, the orbit columns as in
        :meth:`EigenfunctionEquations.orbit_derivative`."""
        v, wr, wi, theta = self.split(z)
        seg = self.segment
        nv, nx, dim, npts, neq = seg.n_unknowns, seg.n_states, seg.dim, seg.mesh.npoints, seg.n_equations
        c, s = np.cos(theta), np.sin(theta)
        rx = sp.csr_array(seg.jacobian(v)[:, :nx])
        zero_c = sp.csr_array((neq, nx))
        first = sp.lil_array((dim, nx))
        first[:, :dim] = np.eye(dim)
        last = sp.lil_array((dim, nx))
        last[:, nx - dim :] = np.eye(dim)
        first, last = sp.csr_array(first), sp.csr_array(last)
        blocks = [
            [sp.csr_array(self.linear.orbit_derivative(v, wr, 0.0)), rx, zero_c, sp.csr_array((neq, 1))],
            [sp.csr_array(self.linear.orbit_derivative(v, wi, 0.0)), zero_c, rx, sp.csr_array((neq, 1))],
            [sp.csr_array((dim, nv)), last - c * first, s * first,
             sp.csr_array((s * wr[:dim] + c * wi[:dim]).reshape(-1, 1))],
            [sp.csr_array((dim, nv)), -s * first, last - c * first,
             sp.csr_array((-c * wr[:dim] + s * wi[:dim]).reshape(-1, 1))],
            [sp.csr_array((1, nv)), sp.csr_array(2.0 * wr.reshape(1, -1) / npts),
             sp.csr_array(2.0 * wi.reshape(1, -1) / npts), sp.csr_array((1, 1))],
            [sp.csr_array((1, nv)), sp.csr_array(-ref[nx:].reshape(1, -1) / npts),
             sp.csr_array(ref[:nx].reshape(1, -1) / npts), sp.csr_array((1, 1))],
        ]
        return sp.csr_array(sp.block_array(blocks, format="csr"))


def discrete_monodromy(segment: CollocationSegment, v: np.ndarray) -> np.ndarray:
    """The monodromy matrix of the discretised variational equation, column by column."""
    blocks = segment.state_blocks(v)
    eye = np.eye(segment.dim)
    return np.stack([variational_solution(blocks, segment.dim, e)[-1] for e in eye], axis=1)


def _start_eigenfunction(segment: CollocationSegment, v: np.ndarray):
    """``(w_r, w_i, theta)`` for the multiplier pair closest to the unit circle."""
    lam, vecs = np.linalg.eig(discrete_monodromy(segment, v))
    upper = np.flatnonzero(lam.imag > 1e-8 * np.maximum(1.0, np.abs(lam)))
    if upper.size == 0:
        raise ProblemSpecError("the point has no complex pair of Floquet multipliers; start "
                               "a Neimark-Sacker curve from an NS point")
    k = upper[int(np.argmin(np.abs(np.abs(lam[upper]) - 1.0)))]
    gap = abs(abs(lam[k]) - 1.0)
    if gap > START_TOLERANCE:
        raise ProblemSpecError(
            f"the point's complex multipliers are off the unit circle by {gap:.3g} or more; "
            "start from an NS point")
    w = variational_solution(segment.state_blocks(v), segment.dim, vecs[:, k]).ravel()
    # the complex phase making w_r and w_i orthogonal is the one the phase row keeps
    a, b, c = np.real(w) @ np.real(w), np.imag(w) @ np.imag(w), np.real(w) @ np.imag(w)
    w = w * np.exp(-0.5j * np.arctan2(2 * c, a - b))
    w = w / np.sqrt(np.vdot(w, w).real / segment.mesh.npoints)
    return np.real(w), np.imag(w), float(np.angle(lam[k]))


def _saved_eigenfunction(segment: CollocationSegment, point):
    """``(w_r, w_i, theta)`` stored in a point of a Neimark-Sacker curve, else ``None``.

    A curve rebuilt at one of its own points (resume) keeps that point's eigenfunction: a
    fresh one is fixed only up to its sign, and the phase row would then start from the
    opposite reference."""
    nx, nv = segment.n_states, segment.n_unknowns
    u = np.asarray(point.u, float)
    if "codim2.ns" not in point.metadata or u.size != nv + 2 * nx + 1:
        return None
    return u[nv : nv + nx].copy(), u[nv + nx : nv + 2 * nx].copy(), float(u[nv + 2 * nx])


def rebuild_ns_curve(point, base, plugins, *, field, params, name):
    """Rebuilder ``po.ns-curve``: a Neimark-Sacker curve of cycles at a saved point of it."""
    vf = resolve(plugins, RebuildSpec.from_json(field, "po.ns-curve"), point)
    return ns_curve(vf, point, tuple(params), name=name).problem


def _columns(segment: CollocationSegment, nx: int, z: np.ndarray) -> TestResult:
    nv = segment.n_unknowns
    v, theta = z[:nv], float(z[nv + 2 * nx])
    floquet = multipliers_at(segment, v)
    mu = floquet.multipliers
    target = np.exp(1j * theta)
    points, extra = point_tests(segment, v, mu, "NS", theta=theta,
                                reliable=multiplier_error(floquet) <= TRIVIAL_TOL)
    columns = {
        "ns.theta": theta,
        "ns.rotation": theta / (2.0 * np.pi),
        "multipliers": mu,
        "critical_error": float(np.min(np.abs(mu - target))) if mu.size else np.nan,
        "period": segment.period(v),
        **extra,
    }
    return TestResult(values=[theta - angle for _, angle in RESONANCES] + points, columns=columns)


def _classify(segment: CollocationSegment, nx: int, z: np.ndarray, event: str):
    nv = segment.n_unknowns
    mu = multipliers_at(segment, z[:nv]).multipliers
    return classify_point(mu, "NS", event, float(z[nv + 2 * nx]))


def ns_curve(field: VectorField, point, params, *, name: str = "ns_curve", parent=None) -> CurveStart:
    r"""The curve of Neimark-Sacker (torus, AUTO's TR) points through a labelled ``NS`` point.

    Parameters
    ----------
    field : VectorField
        The vector field of the run that found ``point``.
    point : SpecialPoint
        An ``NS`` point of a :func:`contcore_po.periodic_orbit` run (its mesh is used, fixed).
    params : pair of str
        The two system parameters freed along the curve.
    name : str
        Problem name.
    parent : tuple, optional
        ``(run, label)`` of ``point`` (branch-graph edge).

    Returns
    -------
    CurveStart
        Problem with unknown slices ``po.x``, ``po.T`` (autonomous), ``po.p``, ``ns.wr``,
        ``ns.wi``, ``ns.theta``; events ``R1`` .. ``R4`` (strong resonances 1:1 .. 1:4),
        ``LPNS``, ``PDNS``, ``NSNS``, ``CH``;
        columns as in the module docstring.
    """
    params = check_curve_parameters(field, params)
    segment, v = orbit_unknowns(field, point)
    wr, wi, theta = _saved_eigenfunction(segment, point) or _start_eigenfunction(segment, v)
    x, period, p = segment.split(v)
    spec = OrbitSpec(field=field, ncol=segment.mesh.ncol, periods=segment.periods, name=name,
                     rotations=rotations_of(point.metadata))
    base = orbit_problem(spec, segment.mesh, x, period, p)
    equations = NeimarkSackerEquations(segment=segment)
    nx = segment.n_states

    b = ProblemBuilder(name=name)
    copy_orbit(b, base)
    iv = np.concatenate([base.slices[k] for k in ("po.x", "po.T", "po.p") if k in base.slices])
    iwr = b.add_unknowns("ns.wr", wr)
    iwi = b.add_unknowns("ns.wi", wi)
    ith = b.add_unknowns("ns.theta", [theta])
    iz = np.concatenate([iv, iwr, iwi, ith])
    b.add_zero("ns", lambda z, ref: equations.residual(z, ref), iz, dim=equations.n_rows,
               jac=lambda z, ref: equations.jacobian(z, ref), data=np.concatenate([wr, wi]),
               update=lambda z, ref: z[segment.n_unknowns : segment.n_unknowns + 2 * nx].copy())
    b.add_test("ns.resonances", lambda z, d: _columns(segment, nx, z), iz,
               events=tuple(code for code, _ in RESONANCES) + EVENTS["NS"],
               classify=lambda z, d, event: _classify(segment, nx, z, event))
    b.set_metadata("codim2.ns", 1.0)
    if field.rebuild is not None:
        b.set_rebuild("po.ns-curve", field=field.rebuild.as_json(), params=list(params), name=name)
    active = params + ((PERIOD,) if field.autonomous else ())
    return CurveStart(problem=b.build(), active=active, curve_parameters=params, parent=parent)
