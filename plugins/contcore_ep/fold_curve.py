r"""Curves of folds (saddle-nodes) of equilibria in two parameters, minimally augmented.

Unknowns ``u = (x, p)``; equations

.. math:: f(x, p) = 0, \qquad g(x, p) = 0, \qquad
          \begin{pmatrix} A & b \\ c^T & 0 \end{pmatrix}
          \begin{pmatrix} v \\ g \end{pmatrix} = \begin{pmatrix} 0 \\ 1 \end{pmatrix},

with ``A = f_x(x, p)`` and borders ``b, c`` (Govaerts 2000, Sect. 4.4; Kuznetsov 2004,
Sect. 10.2.1).  ``g`` vanishes exactly where ``A`` is singular, the bordered matrix stays
regular at a simple fold, and only one scalar equation is added, so a sparse ``A`` of any
size keeps its sparsity.  With the adjoint solution ``[A^T c; b^T 0] [w; h] = [0; 1]``,
``g_z = -w^T A_z v``; ``A_z v`` comes from :mod:`contcore_model.directional_derivatives`.
After every accepted point the borders are reset to the normalised ``v`` and ``w`` there.

Test functions along the curve (at ``g = 0``, ``v`` and ``w`` are the right and left null
vectors, normalised continuously by the borders):

* ``CP`` (cusp): ``w^T f_xx(v, v) / (|w| |v|^2)``, the quadratic normal-form coefficient;
* ``ZH`` (zero-Hopf, fold-Hopf): with the zero eigenvalue removed, a zero of the pairwise
  sums of the others (dense eigenproblem, ``dim <= dense_limit``): an imaginary pair
  ``+- i omega`` (neutral saddles discarded);
* ``BT`` (Bogdanov-Takens): ``w^T v / (|w| |v|)``, zero when the zero eigenvalue becomes
  a double, non-semisimple one.
"""

from __future__ import annotations

import attrs
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from attrs import field, frozen

from contcore.arrays import readonly_float
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore.problem import ProblemBuilder, TestResult
from contcore.rebuild import RebuildSpec, resolve
from contcore_model.directional_derivatives import hessian_form, hessian_x_along, mixed_along
from contcore_ep.point_normal_forms import StepMemo, columns_near_events
from contcore_ep.stability import classify_hopf, signed_min
from contcore.curve_start import CurveStart
from contcore_model.vector_field import VectorField, check_curve_parameters


#: the events of the test function, in the order of its values
EVENTS = ("CP", "BT", "ZH")


@frozen(kw_only=True, eq=False)
class FoldBorders:
    """Borders ``b`` (column) and ``c`` (row) of the bordered fold matrix."""

    b: np.ndarray = field(converter=readonly_float)
    c: np.ndarray = field(converter=readonly_float)


@frozen(kw_only=True, eq=False)
class FoldData:
    """What the fold-curve functions read: the field, the split of ``u``, the borders."""

    field: VectorField
    borders: FoldBorders
    dense_limit: int
    #: the test values at the last accepted point (the normal-form gate of the tests)
    reference: tuple | None = None
    #: what this step's test evaluations share (:class:`~contcore_ep.point_normal_forms.StepMemo`)
    memo: StepMemo = field(factory=StepMemo)

    @property
    def dim(self) -> int:
        return self.field.dim


def bordered_null_vectors(A, borders: FoldBorders):
    """``(v, w, g)`` from the bordered system and its transpose (see module docstring)."""
    n = A.shape[0]
    rhs = np.zeros(n + 1)
    rhs[-1] = 1.0
    b, c = borders.b.reshape(-1, 1), borders.c.reshape(1, -1)
    try:
        if sp.issparse(A):
            lu = spla.splu(sp.csc_matrix(sp.block_array([[sp.csr_array(A), b], [c, None]])))
            right, left = lu.solve(rhs), lu.solve(rhs, trans="T")
        else:
            m = np.block([[np.asarray(A), b], [c, np.zeros((1, 1))]])
            right, left = np.linalg.solve(m, rhs), np.linalg.solve(m.T, rhs)
    except (RuntimeError, np.linalg.LinAlgError):
        raise ConvergenceError(
            "the bordered fold matrix [A b; c^T 0] is singular: the zero eigenvalue of f_x is "
            "not simple here (or the borders are orthogonal to the null vectors); start the fold "
            "curve from another point"
        ) from None
    return right[:n], left[:n], float(right[n])


def _split(v, data):
    return v[: data.dim], v[data.dim :]


def _rhs(v, data):
    x, p = _split(v, data)
    return data.field.rhs(x, p)


def _hstack(blocks):
    if any(sp.issparse(blk) for blk in blocks):
        return sp.hstack([sp.csr_array(blk) for blk in blocks], format="csr")
    return np.hstack([np.asarray(blk, float) for blk in blocks])


def _rhs_jacobian(v, data):
    x, p = _split(v, data)
    fp = np.asarray(data.field.jacobian_p(x, p), float).reshape(data.dim, -1)
    return _hstack([data.field.jacobian_x(x, p), fp])


def _singularity(v, data):
    x, p = _split(v, data)
    return np.array([bordered_null_vectors(data.field.jacobian_x(x, p), data.borders)[2]])


def _singularity_jacobian(v, data):
    x, p = _split(v, data)
    right, left, _ = bordered_null_vectors(data.field.jacobian_x(x, p), data.borders)
    gx = -np.asarray(hessian_x_along(data.field, x, p, right).T @ left).reshape(-1)
    gp = -(mixed_along(data.field, x, p, right).T @ left)
    return np.concatenate([gx, gp]).reshape(1, -1)


def _borders_at(v, data) -> FoldData:
    x, p = _split(v, data)
    right, left, _ = bordered_null_vectors(data.field.jacobian_x(x, p), data.borders)
    borders = FoldBorders(b=left / np.linalg.norm(left), c=right / np.linalg.norm(right))
    return FoldData(field=data.field, borders=borders, dense_limit=data.dense_limit)


def _tests_and_reference(v, data) -> FoldData:
    """:func:`_borders_at` plus the test values at the accepted point (``reference``)."""
    new = _borders_at(v, data)
    if data.dim > data.dense_limit:
        return new
    known = data.memo.values_at(v)  # the atlas has just evaluated the tests at v
    if known is None:
        known = tuple(_normal_form_tests(v, data).values)
    return attrs.evolve(new, reference=known)


def _tests(v, data) -> TestResult:
    """The tests, and at a located ``CP``, ``BT`` or ``ZH`` its normal-form coefficients
    (:mod:`contcore_ep.point_normal_forms`)."""
    result = _normal_form_tests(v, data)
    if data.dim > data.dense_limit:
        return result  # the normal forms use dense matrices
    data.memo.remember(v, result.values)
    x, p = _split(v, data)
    extra = columns_near_events(data.field, v, x, p, EVENTS, result.values, data.reference, data.memo)
    return TestResult(values=result.values, columns={**result.columns, **extra}) if extra else result


def _normal_form_tests(v, data) -> TestResult:
    x, p = _split(v, data)
    A = data.field.jacobian_x(x, p)
    right, left, g = bordered_null_vectors(A, data.borders)
    nr, nl = np.linalg.norm(right), np.linalg.norm(left)
    cusp = float(left @ hessian_form(data.field, x, p, right)) / (nl * nr * nr)
    bt = float(left @ right) / (nl * nr)
    columns = {"fold.cusp": cusp, "fold.bt": bt, "fold.g": g}
    zero_hopf = float("nan")
    if data.dim <= data.dense_limit:
        dense = A.toarray() if sp.issparse(A) else np.asarray(A)
        lam = np.sort_complex(np.linalg.eigvals(dense))
        columns["eigenvalues"] = lam
        rest = np.delete(lam, int(np.argmin(np.abs(lam))))
        iu = np.triu_indices(rest.size, k=1)
        zero_hopf = signed_min(rest[iu[0]] + rest[iu[1]]) if rest.size > 1 else 1.0
    return TestResult(values=[cusp, bt, zero_hopf], columns=columns)


def _classify(v, data, event):
    """``ZH`` only where the pair whose sum vanishes is imaginary (not a neutral saddle)."""
    if event != "ZH":
        return event
    x, p = _split(v, data)
    A = data.field.jacobian_x(x, p)
    lam = np.linalg.eigvals(A.toarray() if sp.issparse(A) else np.asarray(A))
    rest = np.delete(lam, int(np.argmin(np.abs(lam))))
    return "ZH" if rest.size > 1 and classify_hopf(rest)[0] == "HB" else None


def initial_borders(A) -> FoldBorders:
    """Borders near the null vectors of an (almost) singular ``A``: two sweeps of bordered
    inverse iteration from fixed pseudo-random borders (dense or sparse ``A``)."""
    rng = np.random.default_rng(12345)
    n = A.shape[0]
    borders = FoldBorders(b=rng.standard_normal(n), c=rng.standard_normal(n))
    for _ in range(2):
        right, left, _ = bordered_null_vectors(A, borders)
        borders = FoldBorders(b=left / np.linalg.norm(left), c=right / np.linalg.norm(right))
    return borders


def point_state(field: VectorField, point, x=None, p=None):
    """``(x, p)`` of an equilibrium run's labelled point (or the given overrides)."""
    if point is not None:
        u = np.asarray(point.u, float)
        if u.size != field.dim + field.npar:
            raise ProblemSpecError(
                f"`point` has {u.size} unknowns; an equilibrium point of {field.name!r} has "
                f"dim + npar = {field.dim + field.npar}; pass a point of a contcore_ep run"
            )
        x = u[: field.dim] if x is None else x
        p = [point.params[n] for n in field.parameters] if p is None else p
    if x is None or p is None:
        raise ProblemSpecError("give a labelled `point` or both the state `x` and parameters `p`")
    x = np.asarray(x, float).reshape(-1)
    p = np.asarray(p, float).reshape(-1)
    if x.shape != (field.dim,) or p.shape != (field.npar,):
        raise ProblemSpecError(
            f"`x` must have {field.dim} and `p` {field.npar} values for {field.name!r}; got "
            f"{x.size} and {p.size}"
        )
    return x, p


def fold_curve(field: VectorField, point=None, params=("a", "b"), *, x=None, p=None,
               name: str = "fold_curve", parent=None, dense_limit: int = 200) -> CurveStart:
    """The curve of folds of equilibria through a labelled ``SN`` point, in two parameters.

    Parameters
    ----------
    field : VectorField
        Autonomous field ``x' = f(x, p)``.
    point : SpecialPoint, optional
        An ``SN`` point of a :func:`~contcore_ep.equilibrium_problem` run.
    params : pair of str
        The two parameters freed along the curve (the first sets the positive direction).
    x, p : array, optional
        State and parameter vector at a fold (instead of, or overriding, ``point``).
    name : str
        Problem name.
    parent : tuple, optional
        ``(run, label)`` of ``point``, recorded as the branch-graph edge.
    dense_limit : int
        Up to this dimension the eigenvalues are recorded in the column ``eigenvalues``.

    Returns
    -------
    CurveStart
        The minimally augmented problem (module docstring) with tests ``CP``, ``BT`` and
        ``ZH`` and columns ``fold.cusp``, ``fold.bt``, ``fold.g``; ``active = params``.  Up to
        ``dense_limit`` unknowns the located points also get their normal-form coefficients,
        ``nf.cp.*``, ``nf.bt.*``, ``nf.zh.*`` (:mod:`contcore_ep.point_normal_forms`).
    """
    if not field.autonomous:
        raise ProblemSpecError(f"fold_curve: {field.name!r} is forced; folds of equilibria need x' = f(x, p)")
    params = check_curve_parameters(field, params)
    x0, p0 = point_state(field, point, x, p)
    data = FoldData(field=field, borders=initial_borders(field.jacobian_x(x0, p0)),
                    dense_limit=dense_limit)
    b = ProblemBuilder(name=name)
    ix = b.add_unknowns("ep.x", x0)
    ip = b.add_unknowns("ep.p", p0)
    iv = np.concatenate([ix, ip])
    b.add_zero("ep.f", _rhs, iv, dim=field.dim, jac=_rhs_jacobian, data=data)
    b.add_zero("fold.g", _singularity, iv, dim=1, jac=_singularity_jacobian, data=data,
               update=_borders_at)
    b.add_parameters(field.parameters, ip)
    v0 = np.concatenate([x0, p0])
    reference = tuple(_normal_form_tests(v0, data).values) if field.dim <= dense_limit else None
    b.add_test("fold.tests", _tests, iv, events=EVENTS, update=_tests_and_reference, classify=_classify,
               data=attrs.evolve(data, reference=reference))
    # marks the labelled points as folds of equilibria of a `dim`-dimensional field (branch
    # switching recognises them without a rebuild specification)
    b.set_metadata("fold.dim", field.dim)
    if field.rebuild is not None:
        b.set_rebuild("ep.fold-curve", field=field.rebuild.as_json(), params=list(params), name=name,
                      dense_limit=dense_limit)
    return CurveStart(problem=b.build(), active=params, curve_parameters=params, parent=parent)


def rebuild_fold_curve(point, base, plugins, *, field, params, name, dense_limit):
    """Rebuilder ``ep.fold-curve``: the fold curve at a saved point of its run (its unknowns
    are the point's ``(x, p)``; the borders are those of the point's Jacobian)."""
    vf = resolve(plugins, RebuildSpec.from_json(field, "ep.fold-curve"), point)
    return fold_curve(vf, point, tuple(params), name=name, dense_limit=dense_limit).problem
