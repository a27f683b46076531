"""The start of a period-doubled family is a branch point the SN test must not report twice.

AUTO demo lor: from the PD point of the Lorenz cycles (r = 229.407), the doubled family's
nontrivial multiplier ``1 - delta`` only touches 1 at the branch point.  Deflating the
trivial multiplier by the flow direction reads ``1 + 1.6e-6`` there (the discretisation
error), which put a false BP label on each side of the start and cost ~90 Newton iterations;
the multipliers near 1 now come from the bordered discretised problem.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore.atlas import Continuation, continuation
from contcore.settings import Settings
from contcore_po import doubled_cycles, periodic_orbit
from tests.plugins.po.auto_demos import lorenz


@pytest.mark.slow
def test_doubled_lorenz_family_has_no_branch_point_beside_its_start():
    field, p = lorenz(), np.array([280.0, 8.0 / 3.0, 10.0])
    rhs = lambda t, x: field.rhs(x, p, t)  # noqa: E731

    def section(t, x):
        return x[0]

    section.direction = 1.0
    sol = solve_ivp(rhs, (0, 30), [1.0, 1.0, 250.0], method="DOP853", rtol=1e-11, atol=1e-10,
                    dense_output=True, events=section)
    t = np.linspace(sol.t_events[0][-2], sol.t_events[0][-1], 400)
    bounds = {"r": (200.0, 281.0)}
    cycles = continuation(periodic_orbit(field, t, sol.sol(t), p, ntst=20, ncol=4), active=("r", "T"),
                          bounds=bounds, settings=Settings(h0=0.5, hmax=25.0, max_steps=30, directions=(-1,)))
    pd = cycles.special("PD")[0]
    assert pd.params["r"] == pytest.approx(229.407, rel=1e-5)  # AUTO's PD1
    start = doubled_cycles(field, pd, amplitude=1e-2)
    run = Continuation(start.problem, active=("r", "T"), bounds=bounds,
                       settings=Settings(h0=0.1, hmax=25.0, max_steps=12),
                       start_tangent=start.start_tangent(("r", "T")))
    for _ in run:
        pass
    doubled = run.branch()
    s = doubled.columns["arclength"]
    assert s.min() < -1.0 and s.max() > 1.0  # both sides of the start, past the old false labels (|s| = 0.1-0.2)
    assert not [s for s in doubled.special_points if s.kind in ("BP", "SN")]
