"""The fold-of-cycles curve starts at a fold located to rounding (AUTO demo plp's LP).

There the linearised collocation operator is singular to rounding (smallest singular value
7e-16 against a norm of 9) and SuperLU met an exactly zero pivot: the start refused with
"exactly singular in more than one direction".  The null vector found instead must be the
operator's (``op @ w = 0`` to rounding, a one-dimensional null space).  With AUTO's analytic
``df/dp`` (the demo's JAC = 1) the fold lands where the pivot is exactly zero; with
finite-difference ``df/dp`` it does not, and the old code passed.
"""

import numpy as np

from contcore import Settings, continuation
from contcore_ep import equilibrium_problem
from contcore_po import cycle_fold_curve, cycles_from_hopf
from contcore_po.codim2.eigenfunction import EigenfunctionEquations
from contcore_po.codim2.extended_orbit import orbit_unknowns
from contcore_po.phase_condition import PhaseCondition
from tests.plugins.po.auto_demos import plp


def test_fold_curve_starts_where_the_operator_is_singular_to_rounding():
    eq = continuation(equilibrium_problem(plp(), [45.55974, 177.7987], [110.0, 500.0, 0.2, 2.021628, 0.1]),
                      ("rho",), stop={"rho": 6.0}, name="ss",
                      settings=Settings(h0=0.1, hmin=0.01, hmax=3.0, max_steps=200, directions=(1,), newton_tol=1e-9))
    start = cycles_from_hopf(plp(), eq.special("HB")[0], amplitude=1e-2, ntst=20, ncol=4)
    run = start.continuation(("rho", "T"), stop={"rho": 4.0}, name="ps",
                             settings=Settings(h0=0.1, hmin=1e-4, hmax=3.0 * 9, max_steps=500, directions=(1,)))
    for _ in run:
        pass
    fold = run.branch().special("SN")[0]
    assert abs(fold.params["rho"] / 2.75969 - 1) < 1e-5  # AUTO's LP
    segment, v = orbit_unknowns(plp(), fold)
    equations = EigenfunctionEquations(segment=segment, sign=1.0, with_period=True)
    phase = PhaseCondition.from_orbit(segment.mesh, segment.split(v)[0])
    op = equations.operator(v, phase).toarray()
    singular = np.linalg.svd(op, compute_uv=False)
    assert singular[-1] < 1e-12 * singular[0] < singular[-2]  # singular to rounding, once
    w = equations.null_vector(v, phase)
    assert np.linalg.norm(op @ w) < 1e-10 * np.linalg.norm(op) * np.linalg.norm(w)
    curve = cycle_fold_curve(plp(), fold, ("rho", "S0"))
    assert "eig.w" in curve.problem.slices
