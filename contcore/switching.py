"""Branch switching at simple branch points of the continuation system.

At a simple branch point ``U*`` the Jacobian ``H_U`` of the continuation system has a
two-dimensional null space spanned by the current tangent ``t`` and a second vector ``v``.
The other branch crosses the hyperplane ``v . (U - U*) = h`` near ``U* + h v``; a corrector
on that hyperplane lands on it for small ``h``.
"""

from __future__ import annotations

import attrs
import numpy as np
import scipy.linalg as sla

from contcore.branch import SpecialPoint
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore.extended_system import ExtendedSystem
from contcore.newton import WorkCounters, bordered_newton
from contcore.problem import Problem
from contcore.settings import Settings

DENSE_LIMIT = 3000


def null_space_at(system: ExtendedSystem, U: np.ndarray) -> np.ndarray:
    """Orthonormal basis (columns) of the two smallest right singular vectors of ``H_U``."""
    if U.size > DENSE_LIMIT:
        raise ProblemSpecError(
            f"branch switching needs the null space of a {U.size}-unknown Jacobian; above "
            f"{DENSE_LIMIT} unknowns start the other branch from a guess instead"
        )
    jac = system.jacobian(U).toarray()
    _, _, vt = sla.svd(jac, full_matrices=True)
    return vt[-2:].T


def switch_at_branch_point(problem: Problem, point: SpecialPoint, active, step=1e-3,
                           settings: Settings | None = None):
    """Start data on the branch crossing the current one at the branch point ``point``.

    Parameters
    ----------
    problem : Problem
        The problem of the run that found ``point`` (same unknowns).
    point : SpecialPoint
        A ``BP`` point (its tangent is the current branch's direction).
    active : sequence of str
        The active parameters of that run.
    step : float
        Distance ``h`` from the branch point along the new direction.

    Returns
    -------
    (Problem, ndarray)
        The problem with ``u0`` on the other branch, and the new branch's tangent over
        ``(u, mu_active)`` to pass as ``start_tangent``.
    """
    settings = settings or Settings()
    active = tuple(active)
    counters = WorkCounters()
    system = ExtendedSystem(problem, active, problem.parameter_values(point.u), counters)
    U = system.unknowns(np.asarray(point.u, float))
    basis = null_space_at(system, U)
    t = point.tangent / np.linalg.norm(point.tangent)
    coeffs = basis.T @ t
    other = basis @ np.array([-coeffs[1], coeffs[0]])
    other /= np.linalg.norm(other)
    res = bordered_newton(system, U + step * other, other, other @ U + step, counters,
                          tol=settings.newton_tol, max_iter=max(settings.max_newton, 20))
    if not res.converged:
        raise ConvergenceError(
            f"no second branch found at label {point.label} with step {step:g} ({res.message}); "
            "try a smaller or larger `step`", history=res.history,
        )
    u_new = res.x[: problem.dim]
    return attrs.evolve(problem, u0=u_new), other
