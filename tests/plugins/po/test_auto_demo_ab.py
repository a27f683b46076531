"""AUTO demo ab (the A -> B reaction): cycles from the second Hopf point at B = 18 to T = 1000.

``u1' = -u1 + Da (1 - u1) e^{u2}``, ``u2' = -u2 + Da B (1 - u1) e^{u2} - beta u2``, beta = 3.
AUTO's c.ab.3 (NTST 50, IAD 3, DSMAX 0.5, THL = {11: 0}: the period has weight zero in its
step norm) reaches the user stop T = 1000 within NMX = 500 steps.  Here ``hmax = 5`` plays the
role of AUTO's DSMAX (the period at weight one and the N ~ 1000 state unknowns in the
Euclidean norm; with ``hmax = 0.5`` every step is at ``hmax`` and T reaches 51.6).  Once Da is
constant to rounding (its tangent component 6e-13) the fold-pair guard must not read that
noise as two turning points per step: it did, and halved every step down to ``hmin`` (stall
at T = 20.6 from step 388 on), until ``turns_twice`` ignored motion below the corrector's
resolution.  At T = 1000 the flow underflows at mesh points next to the saddle; the Floquet
deflation carries the flow direction there instead of dividing by zero.
"""

import numpy as np
import pytest

from contcore import Settings, continuation
from contcore_po.collocation.mesh_adaptation import MeshAdaptation
from contcore_ep import equilibrium_problem
from contcore_model import VectorField
from contcore_po import cycles_from_hopf

pytestmark = pytest.mark.slow


def _ab(u, p):
    e = np.exp(u[1])
    return np.array([-u[0] + p[0] * (1 - u[0]) * e, -u[1] + p[0] * p[1] * (1 - u[0]) * e - p[2] * u[1]])


def _ab_dfdx(u, p):
    e = np.exp(u[1])
    return np.array([[-1 - p[0] * e, p[0] * (1 - u[0]) * e],
                     [-p[0] * p[1] * e, -1 + p[0] * p[1] * (1 - u[0]) * e - p[2]]])


AB = VectorField(dim=2, parameters=("Da", "B", "beta"), f=_ab, dfdx=_ab_dfdx, name="ab")


@pytest.fixture(scope="module")
def second_hopf():
    ep = continuation(equilibrium_problem(AB, [0.0, 0.0], [0.0, 18.0, 3.0]), ("Da",), bounds={"Da": (0, 0.5)},
                      settings=Settings(h0=1e-3, hmax=0.05, max_steps=400, directions=(1,)), name="ep")
    hb = ep.special("HB")
    assert len(hb) == 2
    return hb[1]


def _cycles(hopf):
    start = cycles_from_hopf(AB, hopf, amplitude=1e-3, ntst=50,
                             adaptation=MeshAdaptation(ntst_min=10, ntst_max=400))
    run = start.continuation(("Da", "T"), bounds={"Da": (0, 0.5), "T": (0, 1000)}, name="po",
                             settings=Settings(h0=1e-2, hmax=5.0, max_steps=500, directions=(1,)))
    for _ in run:
        pass
    return run.branch()


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_ab_cycles_reach_period_1000_in_500_steps(second_hopf):
    cycles = _cycles(second_hopf)
    assert cycles.columns["T"][-1] == pytest.approx(1000.0) and cycles.status == "ok"
    assert cycles.columns["T"].size <= 501
