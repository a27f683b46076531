r"""Equilibria of ``x' = f(x, p)`` as a continuation problem.

Unknowns ``u = (x, p)``; zero function ``f(x, p) = 0``; every parameter of the vector field
is a continuation parameter.  The stability test function reports SN, HB and BP events and
the columns ``n_unstable`` and ``eigenvalues`` at every point.  A zero of the SN test at
which ``[f_x  f_p]`` loses rank is a branch point (BP) rather than a fold.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from attrs import frozen

from contcore.errors import ProblemSpecError
from contcore.problem import ProblemBuilder, TestResult
from contcore.rebuild import RebuildSpec, resolve
from contcore_ep.stability import classify_hopf, dense_tests, sparse_tests
from contcore_model.vector_field import VectorField, real_vector


# rank loss of [f_x  f_p] is judged scale-free, smallest singular value against the next one:
# an SN zero located next to a branch point (where the corrector is ill-conditioned, so the
# location is only accurate to ~1e-5) still counts as that branch point, while at a fold the
# parameter columns keep the matrix of full rank with a ratio of order one
BP_RANK_TOL = 1e-3


@frozen(kw_only=True, eq=False)
class EquilibriumData:
    """What the equilibrium functions need: the field and the split of ``u``."""

    field: VectorField
    dim: int
    dense_limit: int
    active_bp: bool = True


def _split(v, data):
    return v[: data.dim], v[data.dim :]


def _residual(v, data):
    x, p = _split(v, data)
    return data.field.rhs(x, p)


def _jacobian(v, data):
    x, p = _split(v, data)
    fx = data.field.jacobian_x(x, p)
    fp = np.asarray(data.field.jacobian_p(x, p)).reshape(data.dim, -1)
    if sp.issparse(fx):
        return sp.hstack([sp.csr_array(fx), sp.csr_array(fp)], format="csr")
    return np.hstack([np.asarray(fx), fp])


def _stability(v, data):
    x, p = _split(v, data)
    A = data.field.jacobian_x(x, p)
    if data.dim > data.dense_limit:
        psi_sn, psi_hb, n_unstable, lam = sparse_tests(A)
    else:
        A = A.toarray() if sp.issparse(A) else np.asarray(A)
        psi_sn, psi_hb, n_unstable, lam = dense_tests(A)
    return TestResult(values=[psi_sn, psi_hb], columns={"n_unstable": n_unstable, "eigenvalues": lam})


def _classify(v, data, event):
    x, p = _split(v, data)
    A = data.field.jacobian_x(x, p)
    if event == "HB":
        if data.dim > data.dense_limit:
            lam = sparse_tests(A)[3]
        else:
            lam = dense_tests(A.toarray() if sp.issparse(A) else np.asarray(A))[3]
        return classify_hopf(lam)[0]
    if event == "SN" and data.dim <= data.dense_limit:
        full = np.asarray(_jacobian(v, data).toarray() if sp.issparse(_jacobian(v, data)) else _jacobian(v, data))
        sv = np.linalg.svd(full, compute_uv=False)
        if sv.size == 1:  # one equation: rank loss means the whole row vanishes
            return "BP" if sv[0] < 1e-6 else "SN"
        return "BP" if sv[-1] < BP_RANK_TOL * sv[-2] else "SN"
    return event


def equilibrium_problem(field: VectorField, x0, p0, name: str = "ep", stability: bool = True,
                        dense_limit: int = 200):
    """Continuation problem of equilibria of ``field`` from the guess ``(x0, p0)``.

    Parameters
    ----------
    field : VectorField
        An autonomous vector field.
    x0 : (dim,) array
        Initial guess of the equilibrium.
    p0 : (npar,) array or dict
        Parameter values (a dict is ordered by ``field.parameters``).
    stability : bool
        Add the SN/HB test function and stability columns.
    dense_limit : int
        Above this dimension, stability uses sparse LU and shift-invert Arnoldi.
    """
    if not field.autonomous:
        raise ProblemSpecError(f"{field.name} is non-autonomous; equilibria need x' = f(x, p)")
    x0 = real_vector(x0, "x0")
    if isinstance(p0, dict):
        missing = [k for k in field.parameters if k not in p0]
        if missing:
            raise ProblemSpecError(f"parameter values missing for {missing}")
        unknown = sorted(set(p0) - set(field.parameters))
        if unknown:
            raise ProblemSpecError(
                f"`p0` names unknown parameters {unknown}; {field.name} has parameters {field.parameters}"
            )
        p0 = [p0[k] for k in field.parameters]
    p0 = real_vector(p0, "p0")
    if x0.shape != (field.dim,):
        raise ProblemSpecError(f"`x0` has shape {x0.shape}, expected ({field.dim},) for {field.name}")
    if p0.shape != (field.npar,):
        raise ProblemSpecError(f"`p0` has {p0.size} values, expected {field.npar} for {field.parameters}")
    data = EquilibriumData(field=field, dim=field.dim, dense_limit=dense_limit)
    b = ProblemBuilder(name=name)
    ix = b.add_unknowns("ep.x", x0)
    ip = b.add_unknowns("ep.p", p0)
    iv = np.concatenate([ix, ip])
    b.add_zero("ep.f", _residual, iv, dim=field.dim, jac=_jacobian, data=data)
    b.add_parameters(field.parameters, ip)
    # marks the labelled points as equilibria of a `dim`-dimensional field (branch switching
    # recognises them without a rebuild specification)
    b.set_metadata("ep.dim", field.dim)
    if stability:
        b.add_test("ep.stability", _stability, iv, events=("SN", "HB"), data=data, classify=_classify)
    if field.rebuild is not None:
        b.set_rebuild("ep.equilibrium", field=field.rebuild.as_json(), name=name, stability=stability,
                      dense_limit=dense_limit)
    return b.build()


def rebuild_equilibrium(point, base, plugins, *, field, **options):
    """Rebuilder ``ep.equilibrium``: the equilibrium problem at a saved point of its run."""
    vf = resolve(plugins, RebuildSpec.from_json(field, "ep.equilibrium"), point)
    u = np.asarray(point.u, float)
    return equilibrium_problem(vf, u[: vf.dim], u[vf.dim :], **options)


def equilibrium_state(problem, u):
    """``(x, p)`` of an equilibrium problem's unknown vector ``u``."""
    return u[problem.slices["ep.x"]], u[problem.slices["ep.p"]]
