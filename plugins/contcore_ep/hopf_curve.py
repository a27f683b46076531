r"""Curves of Hopf points of equilibria in two parameters (standard augmented system).

Unknowns ``u = (x, p, v, kappa)`` with ``v`` real; equations

.. math:: f(x, p) = 0, \qquad (A^2 + \kappa I)\, v = 0, \qquad q_1^T v = 1, \qquad q_2^T v = 0,

``A = f_x(x, p)`` (Roose & Hlavacek 1985; Kuznetsov 2004, Sect. 10.2.2).  At a Hopf point
with eigenvalues ``+- i omega`` the real two-dimensional invariant subspace of the pair is the
kernel of ``A^2 + omega^2 I``, so ``kappa = omega^2``; ``q_1, q_2`` (an orthonormal pair in that
subspace at the previous point, reset after every accepted point) pick one ``v`` in it.  The
system is regular at Bogdanov-Takens points, where ``kappa`` passes through 0 and the curve
goes on as a curve of neutral saddles (real eigenvalues ``+- sqrt(-kappa)``): ``BT`` is
the event ``kappa = 0``.  ``GH`` (generalised Hopf, Bautin) is the event ``l_1 = 0`` of the
first Lyapunov coefficient (:mod:`contcore_ep.lyapunov_coefficient`), evaluated with
``q = A v + i omega v`` (an eigenvector: ``A q = i omega q`` as ``A^2 v = -omega^2 v``);
it is undefined (NaN, no event) on neutral saddles.  With the eigenvalues of the
curve's pair removed (dense eigenproblem, ``dim <= dense_limit``), ``ZH`` (zero-Hopf, fold-
Hopf) is a zero of their product (a real eigenvalue through 0) and ``HH`` (Hopf-Hopf, double
Hopf) a zero of their pairwise sums (a second imaginary pair; neutral saddles discarded).
Only ``dim + 1`` unknowns are added, sparse Jacobians stay sparse, and the frequency comes
out directly (``omega = sqrt(kappa)``).

Jacobian: ``d[(A^2 + kappa) v]/dz = A_z (A v) + A (A_z v)`` with ``A_z u`` from
:mod:`contcore_model.directional_derivatives`, ``d/dv = A^2 + kappa I``, ``d/dkappa = v``.
"""

from __future__ import annotations

import attrs
import numpy as np
import scipy.sparse as sp
from attrs import field, frozen

from contcore.arrays import readonly_float
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore.extended_system import ExtendedSystem
from contcore.newton import WorkCounters, bordered_newton
from contcore.problem import ProblemBuilder, TestResult
from contcore.rebuild import RebuildSpec, resolve
from contcore.switching import null_space_at
from contcore_model.directional_derivatives import hessian_x_along, mixed_along
from contcore_ep.fold_curve import point_state
from contcore_model.vector_field import check_curve_parameters
from contcore_model.hopf import hopf_data
from contcore_ep.lyapunov_coefficient import first_lyapunov_coefficient
from contcore_ep.normal_forms import jordan_chain
from contcore_ep.point_normal_forms import StepMemo, columns_near_events
from contcore_ep.stability import classify_hopf, signed_min
from contcore.curve_start import CurveStart
from contcore_model.vector_field import VectorField

#: below this ratio |A v_perp| / (|A| |v|) the previous q_2 is kept (A v almost parallel to v)
DEGENERATE_RATIO = 1e-8
#: the events of the test function, in the order of its values
EVENTS = ("BT", "GH", "ZH", "HH")


@frozen(kw_only=True, eq=False)
class HopfCurveData:
    """Field, split of ``u`` and the normalisation vectors ``q_1``, ``q_2``."""

    field: VectorField
    q1: np.ndarray = field(converter=readonly_float)
    q2: np.ndarray = field(converter=readonly_float)
    dense_limit: int = 200
    #: the test values at the last accepted point (``dim <= dense_limit``; the normal-form gate)
    reference: tuple | None = None
    #: what this step's test evaluations share (:class:`~contcore_ep.point_normal_forms.StepMemo`)
    memo: StepMemo = field(factory=StepMemo)

    @property
    def dim(self) -> int:
        return self.field.dim


def _split(v, data):
    n, npar = data.dim, data.field.npar
    return v[:n], v[n : n + npar], v[n + npar : 2 * n + npar], float(v[-1])


def _rhs(v, data):
    x, p, _, _ = _split(v, data)
    return data.field.rhs(x, p)


def _eigen(v, data):
    x, p, vec, kappa = _split(v, data)
    A = data.field.jacobian_x(x, p)
    return np.asarray(A @ (A @ vec)).reshape(-1) + kappa * vec


def _normalisation(v, data):
    _, _, vec, _ = _split(v, data)
    return np.array([data.q1 @ vec - 1.0, data.q2 @ vec])


def _sparse_or_dense(block):
    return sp.csr_array(block) if sp.issparse(block) else np.asarray(block, float)


def _jacobian(v, data):
    """Rows of ``f`` and of ``(A^2 + kappa) v`` over ``(x, p, v, kappa)``."""
    x, p, vec, kappa = _split(v, data)
    n = data.dim
    fd = data.field
    A = _sparse_or_dense(fd.jacobian_x(x, p))
    fp = np.asarray(fd.jacobian_p(x, p), float).reshape(n, -1)
    avec = np.asarray(A @ vec).reshape(-1)
    dx = hessian_x_along(fd, x, p, avec) + A @ hessian_x_along(fd, x, p, vec)
    dp = mixed_along(fd, x, p, avec) + A @ mixed_along(fd, x, p, vec)
    dv = A @ A + kappa * (sp.identity(n, format="csr") if sp.issparse(A) else np.eye(n))
    if sp.issparse(A):
        return sp.block_array([[A, sp.csr_array(fp), None, None],
                               [sp.csr_array(dx), sp.csr_array(dp), sp.csr_array(dv),
                                sp.csr_array(vec.reshape(-1, 1))]], format="csr")
    top = np.hstack([A, fp, np.zeros((n, n + 1))])
    bottom = np.hstack([np.asarray(dx), np.asarray(dp), np.asarray(dv), vec.reshape(-1, 1)])
    return np.vstack([top, bottom])


def _normalisation_jacobian(v, data):
    n, npar = data.dim, data.field.npar
    jac = np.zeros((2, 2 * n + npar + 1))
    jac[0, n + npar : 2 * n + npar] = data.q1
    jac[1, n + npar : 2 * n + npar] = data.q2
    return jac


def normalisation_pair(A, vec: np.ndarray, previous_q2: np.ndarray | None = None):
    """``(q_1, q_2)``: ``vec`` normalised and the unit part of ``A vec`` orthogonal to it.

    If ``A vec`` is (almost) parallel to ``vec`` (a real eigenvector on a neutral-saddle
    curve) the part of ``previous_q2`` orthogonal to ``q_1`` is used instead.
    """
    q1 = vec / np.linalg.norm(vec)
    avec = np.asarray(A @ vec).reshape(-1)
    perp = avec - (q1 @ avec) * q1
    scale = np.linalg.norm(avec) + np.linalg.norm(vec)
    if np.linalg.norm(perp) <= DEGENERATE_RATIO * scale:
        if previous_q2 is None:
            raise ProblemSpecError(
                "hopf_curve: A v is parallel to v at the start point, so v spans no invariant "
                "plane of a complex pair; start from a Hopf point"
            )
        perp = previous_q2 - (q1 @ previous_q2) * q1
    return q1, perp / np.linalg.norm(perp)


def _updated(v, data):
    x, p, vec, _ = _split(v, data)
    q1, q2 = normalisation_pair(data.field.jacobian_x(x, p), vec, data.q2)
    return HopfCurveData(field=data.field, q1=q1, q2=q2, dense_limit=data.dense_limit)


def _updated_tests(v, data):
    """:func:`_updated` plus the test values at the accepted point (``reference``)."""
    new = _updated(v, data)
    if data.dim > data.dense_limit:
        return new
    known = data.memo.values_at(v)  # the atlas has just evaluated the tests at v
    return attrs.evolve(new, reference=known if known is not None else _reference(v, data))


def _reference(v, data):
    return tuple(_test_values(v, data).values) if data.dim <= data.dense_limit else None


def _tests(v, data):
    """The tests, and at a located ``BT``, ``GH``, ``ZH`` or ``HH`` its normal-form
    coefficients (:mod:`contcore_ep.point_normal_forms`; ``dim <= dense_limit``)."""
    result = _test_values(v, data)
    if data.dim > data.dense_limit:
        return result
    data.memo.remember(v, result.values)
    x, p, _, _ = _split(v, data)
    extra = columns_near_events(data.field, v, x, p, EVENTS, result.values, data.reference, data.memo)
    return TestResult(values=result.values, columns={**result.columns, **extra}) if extra else result


def _test_values(v, data):
    x, p, vec, kappa = _split(v, data)
    A = data.field.jacobian_x(x, p)
    omega, l1 = float("nan"), float("nan")
    if kappa > 0:
        omega = float(np.sqrt(kappa))
        q = np.asarray(A @ vec).reshape(-1) + 1j * omega * vec
        try:
            l1 = first_lyapunov_coefficient(data.field, x, p, omega, q)
        except (np.linalg.LinAlgError, RuntimeError):
            # A itself is singular: a zero-Hopf point, where l_1 (which needs A^-1) is
            # undefined, as on neutral saddles
            l1 = float("nan")
    columns = {"kappa": kappa, "omega": omega, "hopf.l1": l1}
    zero_hopf = hopf_hopf = float("nan")
    if data.dim <= data.dense_limit:
        dense = A.toarray() if sp.issparse(A) else np.asarray(A)
        lam = np.sort_complex(np.linalg.eigvals(dense))
        columns["eigenvalues"] = lam
        rest = remaining_eigenvalues(lam, kappa)
        zero_hopf = signed_min(rest)
        iu = np.triu_indices(rest.size, k=1)
        hopf_hopf = signed_min(rest[iu[0]] + rest[iu[1]]) if rest.size > 1 else 1.0
    return TestResult(values=[kappa, l1, zero_hopf, hopf_hopf], columns=columns)


def remaining_eigenvalues(lam: np.ndarray, kappa: float) -> np.ndarray:
    """The eigenvalues other than the curve's pair ``+- i sqrt(kappa)`` (or ``+- sqrt(-kappa)``
    on neutral saddles): the two roots of ``lambda^2 + kappa`` nearest in ``lam`` removed."""
    critical = np.abs(lam * lam + kappa)
    keep = np.ones(lam.size, dtype=bool)
    keep[np.argsort(critical, kind="stable")[:2]] = False
    return lam[keep]


def _classify(v, data, event):
    """``HH`` only where the second pair crossing is imaginary (not a neutral saddle);
    ``GH`` only where ``l_1`` has a zero, not a pole: its value at the located point must be
    below the one at the last accepted point (``l_1`` needs ``A^{-1}`` and changes sign
    through infinity at a zero-Hopf point; ``dim <= dense_limit``, where the data carries it)."""
    if event == "GH":
        if data.reference is None:
            return event
        return event if abs(_test_values(v, data).values[1]) < abs(data.reference[1]) else None
    if event != "HH":
        return event
    x, p, _, kappa = _split(v, data)
    A = data.field.jacobian_x(x, p)
    dense = A.toarray() if sp.issparse(A) else np.asarray(A)
    rest = remaining_eigenvalues(np.linalg.eigvals(dense), kappa)
    return "HH" if kappa > 0 and rest.size > 1 and classify_hopf(rest)[0] == "HB" else None


def hopf_curve(field: VectorField, point=None, params=("a", "b"), *, x=None, p=None,
               name: str = "hopf_curve", parent=None, dense_limit: int = 200) -> CurveStart:
    """The curve of Hopf points of equilibria through a labelled ``HB`` point, in two parameters.

    Parameters
    ----------
    field : VectorField
        Autonomous field ``x' = f(x, p)``.
    point : SpecialPoint, optional
        An ``HB`` point of a :func:`~contcore_ep.equilibrium_problem` run.
    params : pair of str
        The two parameters freed along the curve (the first sets the positive direction).
    x, p : array, optional
        State and parameters at a Hopf point (instead of, or overriding, ``point``).
    name : str
        Problem name.
    parent : tuple, optional
        ``(run, label)`` of ``point`` (branch-graph edge).
    dense_limit : int
        Up to this dimension the eigenvalues are recorded in the column ``eigenvalues``.

    Returns
    -------
    CurveStart
        The augmented problem of the module docstring, unknown slices ``ep.x``, ``ep.p``,
        ``hopf.v``, ``hopf.kappa``; tests ``BT`` (``kappa = 0``), ``GH`` (``l_1 = 0``), ``ZH``
        and ``HH`` (``dim <= dense_limit``);
        columns ``kappa``, ``omega``, ``hopf.l1``, ``eigenvalues`` (``dim <= dense_limit``);
        up to ``dense_limit`` unknowns the located points also get their normal-form
        coefficients ``nf.bt.*``, ``nf.gh.*``, ``nf.zh.*``, ``nf.hh.*``
        (:mod:`contcore_ep.point_normal_forms`).
    """
    if not field.autonomous:
        raise ProblemSpecError(f"hopf_curve: {field.name!r} is forced; Hopf points need x' = f(x, p)")
    params = check_curve_parameters(field, params)
    x0, p0 = point_state(field, point, x, p)
    hopf = hopf_data(field, x0, p0)
    A = field.jacobian_x(x0, p0)
    vec = np.real(hopf.vector)
    q1, q2 = normalisation_pair(A, vec)
    return _curve(field, x0, p0, vec, hopf.omega ** 2, q1, q2, params, name, parent, dense_limit)


def hopf_curve_from_bt(field: VectorField, point=None, params=("a", "b"), *, x=None, p=None,
                       step: float = 1e-3, name: str = "hopf_curve", parent=None,
                       dense_limit: int = 200) -> CurveStart:
    """The Hopf curve emanating from a Bogdanov-Takens point (a ``BT`` label of a fold curve).

    At the BT point ``kappa = 0`` and the plane of the curve's pair is the generalised kernel
    ``span(q_0, q_1)`` of the Jordan chain ``A q_0 = 0``, ``A q_1 = q_0``
    (:func:`contcore_ep.normal_forms.jordan_chain`), where ``A^2 v = 0``: the augmented
    system of :func:`hopf_curve` is regular there and starts with ``v = q_0``.  A run in both
    directions gives the Hopf branch (``kappa > 0``) on one side and the neutral saddles
    (``kappa < 0``) on the other (BifurcationKit's and MATCONT's BT -> Hopf switch).
    Parameters as in :func:`hopf_curve`.
    """
    if not field.autonomous:
        raise ProblemSpecError(f"hopf_curve_from_bt: {field.name!r} is forced")
    params = check_curve_parameters(field, params)
    x0, p0 = point_state(field, point, x, p)
    A = field.jacobian_x(x0, p0)
    q0, chain, _ = jordan_chain(A.toarray() if sp.issparse(A) else np.asarray(A, float),
                                "hopf_curve_from_bt")
    q1, q2 = normalisation_pair(A, q0, chain)
    start = _curve(field, x0, p0, q0, 0.0, q1, q2, params, name, parent, dense_limit)
    # the fold curve with kappa = 0, v = q_0 solves the augmented system too: the BT point is
    # a branch point of it, and the Hopf curve leaves along the null vector with a kappa part
    problem = start.problem
    system = ExtendedSystem(problem, start.active, problem.parameter_values(problem.u0), WorkCounters())
    U = np.concatenate([problem.u0, [problem.parameter_values(problem.u0)[a] for a in start.active]])
    basis = null_space_at(system, U)
    kappa_row = basis[problem.slices["hopf.kappa"][0]]
    tangent = basis @ kappa_row
    tangent = tangent / np.linalg.norm(tangent)
    # the kernel's start corrector is singular at a branch point: start one step along it
    res = bordered_newton(system, U + step * tangent, tangent, tangent @ U + step, WorkCounters(),
                          max_iter=20)
    if not res.converged:
        raise ConvergenceError(f"hopf_curve_from_bt: no Hopf curve found at distance {step:g} from "
                               f"the BT point ({res.message}); try another `step`", history=res.history)
    return attrs.evolve(start, problem=attrs.evolve(problem, u0=res.x[: problem.dim]), tangent=tangent)


def _curve(field, x0, p0, vec, kappa, q1, q2, params, name, parent, dense_limit) -> CurveStart:
    data = HopfCurveData(field=field, q1=q1, q2=q2, dense_limit=dense_limit)
    n = field.dim
    b = ProblemBuilder(name=name)
    ix = b.add_unknowns("ep.x", x0)
    ip = b.add_unknowns("ep.p", p0)
    iv = b.add_unknowns("hopf.v", vec / (q1 @ vec))
    ik = b.add_unknowns("hopf.kappa", [kappa])
    iall = np.concatenate([ix, ip, iv, ik])
    b.add_zero("ep.f+hopf.eig", lambda v, d: np.concatenate([_rhs(v, d), _eigen(v, d)]), iall,
               dim=2 * n, jac=_jacobian, data=data, update=_updated)
    b.add_zero("hopf.norm", _normalisation, iall, dim=2, jac=_normalisation_jacobian, data=data,
               update=_updated)
    b.add_parameters(field.parameters, ip)
    v0 = np.concatenate([np.asarray(x0, float), np.asarray(p0, float), vec / (q1 @ vec), [kappa]])
    b.add_test("hopf.tests", _tests, iall, events=EVENTS, update=_updated_tests, classify=_classify,
               data=attrs.evolve(data, reference=_reference(v0, data)))
    # marks the labelled points as Hopf points of a `dim`-dimensional field (branch switching
    # onto cycle curves at GH / ZH / HH recognises them without a rebuild specification)
    b.set_metadata("hopf.dim", n)
    if field.rebuild is not None:
        b.set_rebuild("ep.hopf-curve", field=field.rebuild.as_json(), params=list(params), name=name,
                      dense_limit=dense_limit)
    return CurveStart(problem=b.build(), active=params, curve_parameters=params, parent=parent)


def rebuild_hopf_curve(point, base, plugins, *, field, params, name, dense_limit):
    """Rebuilder ``ep.hopf-curve``: the Hopf curve at a saved point ``(x, p, v, kappa)`` of its
    run, with the normalisation pair ``q_1, q_2`` of the point's ``v`` (as the run resets it
    after every accepted point), so that neutral saddles (``kappa < 0``) rebuild too."""
    vf = resolve(plugins, RebuildSpec.from_json(field, "ep.hopf-curve"), point)
    params = check_curve_parameters(vf, tuple(params))
    u, n, npar = np.asarray(point.u, float), vf.dim, vf.npar
    if u.size != 2 * n + npar + 1:
        raise ProblemSpecError(f"ep.hopf-curve: label {point.label} has {u.size} unknowns; a Hopf-curve "
                               f"point of {vf.name!r} has 2 dim + npar + 1 = {2 * n + npar + 1}")
    x, p, vec, kappa = u[:n], u[n:n + npar], u[n + npar:2 * n + npar], float(u[-1])
    q1, q2 = normalisation_pair(vf.jacobian_x(x, p), vec)
    return _curve(vf, x, p, vec, kappa, q1, q2, params, name, None, dense_limit).problem
