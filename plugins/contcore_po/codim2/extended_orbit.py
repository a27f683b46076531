"""A periodic-orbit problem extended by its Floquet eigenfunction (PD and fold curves).

The orbit part is rebuilt from a labelled point with :func:`contcore_po.orbit_problem` on the
point's mesh (fixed: no adaptation, whose rebuild would drop the extension) and its zero and
monitor functions are copied unchanged into a new problem, so the orbit equations, the phase
condition and the continuation parameters are exactly those of the one-parameter runs.  The
equations of :mod:`contcore_po.codim2.eigenfunction` are appended.  The one-parameter
``po.floquet`` test is left out (its PD or SN test function vanishes identically on the
curve); the test ``codim2.floquet`` records the multipliers and locates the codimension-two
points of :mod:`contcore_po.codim2.cycle_points` instead.
"""

from __future__ import annotations

import attrs
import numpy as np

from contcore.errors import ProblemSpecError
from contcore.problem import Problem, ProblemBuilder, TestResult
from contcore.rebuild import RebuildSpec, resolve
from contcore_po.collocation.segment import CollocationSegment
from contcore_model.vector_field import check_curve_parameters
from contcore.curve_start import CurveStart
from contcore_model.vector_field import VectorField
from contcore_po.codim2.cycle_points import EVENTS, classify_point, point_tests
from contcore_po.codim2.eigenfunction import EigenfunctionEquations
from contcore_po.periodic_orbit import (PERIOD, OrbitSpec, multiplier_error, multipliers_at, orbit_problem,
                                        rotations_of, segment_of)
from contcore_po.phase_condition import PhaseCondition

#: largest distance of the critical multiplier from +-1 accepted at a start point
START_TOLERANCE = 0.1
#: multiplier error above which the codimension-two multiplier tests pause (as on cycle branches)
TRIVIAL_TOL = attrs.fields(OrbitSpec).trivial_tol.default


def copy_orbit(builder: ProblemBuilder, base: Problem) -> None:
    """Add the unknowns, zero and monitor functions and metadata of the orbit problem ``base``."""
    for name in ("po.x", "po.T", "po.p"):
        if name in base.slices:
            builder.add_unknowns(name, base.u0[base.slices[name]])
    for f in base.zeros:
        builder.add_zero(f.name, f.fn, f.idx, f.dim, jac=f.jac, data=f.data, update=f.update, linear=f.linear)
    for m in base.monitors:
        builder.add_monitor(m.name, m.fn, m.idx, m.params, jac=m.jac, data=m.data, update=m.update,
                            linear=m.linear)
    for key, value in base.metadata.items():
        builder.set_metadata(key, value)


def orbit_unknowns(field: VectorField, point):
    """``(segment, v)``: the collocation segment of ``point`` and its orbit unknowns ``(x, [T], p)``.

    A point of a PD, fold or NS curve (metadata ``codim2.sign`` or ``codim2.ns``) carries the
    eigenfunction after the orbit; it is dropped, so such points restart curves and families too.
    """
    segment = segment_of(field, point.metadata)
    v = np.asarray(point.u, float)
    extended = "codim2.sign" in point.metadata or "codim2.ns" in point.metadata
    if extended and v.size > segment.n_unknowns:
        v = v[: segment.n_unknowns]
    if v.size != segment.n_unknowns:
        raise ProblemSpecError(
            f"`point` has {v.size} unknowns, its periodic-orbit metadata implies "
            f"{segment.n_unknowns}; pass a point of a contcore_po run of {field.name!r}"
        )
    return segment, v


def _floquet_columns(segment: CollocationSegment, sign: float, z: np.ndarray) -> TestResult:
    """The multipliers, and the codimension-two tests of :mod:`contcore_po.codim2.cycle_points`."""
    v, w = z[: segment.n_unknowns], z[segment.n_unknowns : segment.n_unknowns + segment.n_states]
    floquet = multipliers_at(segment, v)
    mu = floquet.multipliers
    critical = mu[int(np.argmin(np.abs(mu - sign)))]
    curve = "PD" if sign < 0 else "LPC"
    values, extra = point_tests(segment, v, mu, curve, orientation=w[: segment.dim],
                                reliable=multiplier_error(floquet) <= TRIVIAL_TOL)
    columns = {
        "multipliers": mu,
        "n_unstable": floquet.count_unstable(),
        "critical_multiplier": float(critical.real),
        "critical_error": float(abs(critical - sign)),
        "period": segment.period(v),
        "floquet.trivial_error": floquet.trivial_error,
        **extra,
    }
    return TestResult(values=values, columns=columns)


def _classify(segment: CollocationSegment, sign: float, z: np.ndarray, event: str):
    mu = multipliers_at(segment, z[: segment.n_unknowns]).multipliers
    return classify_point(mu, "PD" if sign < 0 else "LPC", event)


def eigenfunction_curve(field: VectorField, point, params, sign: float, *, name: str,
                        parent=None) -> CurveStart:
    """The orbit of ``point`` with its eigenfunction for the multiplier ``sign`` (-1 or +1).

    See :func:`contcore_po.codim2.pd_curve` and :func:`contcore_po.codim2.cycle_fold_curve`.
    """
    params = check_curve_parameters(field, params)
    segment, v = orbit_unknowns(field, point)
    mu = multipliers_at(segment, v).multipliers
    gap = float(np.min(np.abs(mu - sign))) if mu.size else np.inf
    if gap > START_TOLERANCE:
        raise ProblemSpecError(
            f"the point has no Floquet multiplier near {sign:+.0f} (closest at distance "
            f"{gap:.3g}); start from a {'PD' if sign < 0 else 'SN'} point"
        )
    x, period, p = segment.split(v)
    spec = OrbitSpec(field=field, ncol=segment.mesh.ncol, periods=segment.periods, name=name,
                     rotations=rotations_of(point.metadata))
    base = orbit_problem(spec, segment.mesh, x, period, p)
    with_period = field.autonomous and sign > 0
    equations = EigenfunctionEquations(segment=segment, sign=float(sign), with_period=with_period)
    mesh, dim, nx = segment.mesh, segment.dim, segment.n_states
    phase = PhaseCondition.from_orbit(mesh, x) if with_period else None
    extra0 = equations.null_vector(v, phase)

    b = ProblemBuilder(name=name)
    copy_orbit(b, base)
    iv = np.concatenate([base.slices[k] for k in ("po.x", "po.T", "po.p") if k in base.slices])
    iw = b.add_unknowns("eig.w", extra0[:nx])
    iz = [iv, iw]
    if with_period:
        iz.append(b.add_unknowns("eig.beta", extra0[nx:]))
    update = None
    if with_period:
        def update(z, data):
            return PhaseCondition.from_orbit(mesh, z[:nx].reshape(-1, dim))
    b.add_zero("eig", equations.residual, np.concatenate(iz), dim=equations.n_rows,
               jac=equations.jacobian, data=phase, update=update)
    b.add_test("codim2.floquet", lambda z, d: _floquet_columns(segment, sign, z), np.concatenate(iz),
               events=EVENTS["PD" if sign < 0 else "LPC"],
               classify=lambda z, d, event: _classify(segment, sign, z, event))
    b.set_metadata("codim2.sign", float(sign))
    if field.rebuild is not None:
        b.set_rebuild("po.eigenfunction-curve", field=field.rebuild.as_json(), params=list(params),
                      sign=float(sign), name=name)
    active = params + ((PERIOD,) if field.autonomous else ())
    return CurveStart(problem=b.build(), active=active, curve_parameters=params, parent=parent)


def rebuild_eigenfunction_curve(point, base, plugins, *, field, params, sign, name):
    """Rebuilder ``po.eigenfunction-curve``: a PD or fold curve of cycles at a saved point of it."""
    vf = resolve(plugins, RebuildSpec.from_json(field, "po.eigenfunction-curve"), point)
    return eigenfunction_curve(vf, point, tuple(params), sign, name=name).problem
