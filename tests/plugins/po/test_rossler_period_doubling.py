"""Period-doubling cascade of the Rossler system against the simulated Poincare map.

``x' = -y - z, y' = x + a y, z' = b + z (x - c)`` with a = b = 0.2: the cycle born at small
``c`` doubles its period near c = 2.83 and the doubled cycle again near c = 3.84.  The
reference is the return map to the section ``y = 0, y' > 0`` integrated with DOP853: at each
located PD point its fixed point (period 1 or 2) has an eigenvalue -1, and direct simulation
just below / above the first PD point shows a 1-cycle / 2-cycle of the map.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore.atlas import Continuation, continuation
from contcore.settings import Settings
from contcore_model.vector_field import VectorField
from contcore_po import doubled_cycles, periodic_orbit

A = B = 0.2


def _rhs(x, p):
    return np.array([-x[1] - x[2], x[0] + p[0] * x[1], p[1] + x[2] * (x[0] - p[2])])


def _dfdx(x, p):
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, -one, -one], [one, p[0] * one, zero], [x[2], zero, x[0] - p[2]]])


FIELD = VectorField(dim=3, parameters=("a", "b", "c"), f=_rhs, dfdx=_dfdx, name="Rossler")


def _upward(t, x):
    return x[1]


_upward.direction = 1.0


def _returns(xz, c, n, rtol=1e-12):
    """The first ``n`` returns ``(x, z)`` to ``y = 0, y' > 0`` from ``(x, 0, z)``."""
    p = np.array([A, B, c])
    x0 = np.array([xz[0], 0.0, xz[1]])

    def section(t, x):
        return x[1]

    # the start lies on the section and may count as a hit at t = 0
    section.direction, section.terminal = 1.0, n + 1
    sol = solve_ivp(lambda t, x: _rhs(x, p), (0.0, 20.0 * n), x0, method="DOP853", rtol=rtol,
                    atol=1e-12, events=section)
    return sol.y_events[0][sol.t_events[0] > 1e-6][:n][:, [0, 2]]


def _map_eigenvalues(xz, c, k):
    """Eigenvalues of the k-th iterate of the return map at its fixed point near ``xz``."""
    def g(z):
        return _returns(z, c, k)[k - 1] - z

    z = np.asarray(xz, float)
    for _ in range(8):
        jac = np.stack([(g(z + e) - g(z - e)) / 2e-7 for e in 1e-7 * np.eye(2)], axis=1)
        step = np.linalg.solve(jac, -g(z))
        z = z + step
        if np.linalg.norm(step) < 1e-10:
            break
    jac = np.stack([(g(z + e) - g(z - e)) / 2e-6 for e in 1e-6 * np.eye(2)], axis=1) + np.eye(2)
    return np.linalg.eigvals(jac)


def _on_section(point):
    """``(x, z)`` where the collocated orbit of ``point`` crosses ``y = 0`` upwards."""
    x = np.asarray(point.u[:-4]).reshape(-1, 3)
    k = np.flatnonzero((x[:-1, 1] < 0) & (x[1:, 1] >= 0))[0]
    w = -x[k, 1] / (x[k + 1, 1] - x[k, 1])
    return (1 - w) * x[k, [0, 2]] + w * x[k + 1, [0, 2]]


@pytest.fixture(scope="module")
def cascade():
    p = np.array([A, B, 2.5])
    sol = solve_ivp(lambda t, x: _rhs(x, p), (0, 300), [1.0, 1.0, 0.0], rtol=1e-10, atol=1e-12,
                    dense_output=True, events=_upward)
    t0, t1 = sol.t_events[0][-3], sol.t_events[0][-2]
    t = np.linspace(t0, t1, 200)
    settings = Settings(h0=0.05, hmax=0.5, directions=(1,))
    first = continuation(periodic_orbit(FIELD, t, sol.sol(t), p, ntst=25, ncol=4),
                         active=("c", "T"), bounds={"c": (2.5, 4.0)}, settings=settings, name="p1")
    pd = first.special("PD")[0]
    start = doubled_cycles(FIELD, pd, amplitude=1e-2, parent=("p1", pd.label))
    run = Continuation(start.problem, active=("c", "T"), bounds={"c": (2.5, 4.0)}, settings=settings,
                       name="p2", parent=start.parent, start_tangent=start.start_tangent(("c", "T")))
    for _ in run:
        pass
    return first, run.branch()


def test_one_period_doubling_on_each_branch(cascade):
    first, second = cascade
    assert first.status == "ok" and second.status == "ok"
    assert len(first.special("PD")) == 1 and len(second.special("PD")) == 1
    assert second.parent == ("p1", first.special("PD")[0].label)


def test_doubled_branch_starts_at_the_pd_point_with_twice_the_period(cascade):
    first, second = cascade
    pd = first.special("PD")[0]
    assert abs(second.columns["c"][0] - pd.params["c"]) < 1e-4
    assert abs(second.columns["T"][0] - 2 * pd.params["T"]) < 1e-3
    # on the doubled branch the old multiplier -1 appears squared: +1 at its start
    assert abs(np.max(second.columns["multipliers"][0].real) - 1.0) < 1e-3


@pytest.mark.parametrize("branch, iterate", [(0, 1), (1, 2)])
def test_pd_points_have_return_map_eigenvalue_minus_one(cascade, branch, iterate):
    pd = cascade[branch].special("PD")[0]
    eig = _map_eigenvalues(_on_section(pd), pd.params["c"], iterate)
    assert np.min(np.abs(eig + 1.0)) < 1e-6  # 7e-9 and 3e-8 measured (difference Jacobian of the map)


@pytest.mark.slow
def test_simulation_shows_period_one_then_period_two(cascade):
    c_pd = cascade[0].special("PD")[0].params["c"]
    spread = []
    for c in (c_pd - 0.05, c_pd + 0.05):
        z = _returns(np.array([-4.0, 0.05]), c, 300, rtol=1e-10)[-4:]
        spread.append((np.abs(z[0] - z[1]).max(), np.abs(z[0] - z[2]).max()))
    (below_1, below_2), (above_1, above_2) = spread
    assert below_1 < 1e-4 and below_2 < 1e-4
    assert above_1 > 1e-1 and above_2 < 1e-4


def test_doubled_branch_on_a_chosen_number_of_intervals(cascade):
    # AUTO restarts at a PD point with the run's NTST; the default here is the point's mesh
    # traversed twice (50 intervals)
    pd = cascade[0].special("PD")[0]
    start = doubled_cycles(FIELD, pd, amplitude=1e-2, ntst=40)
    assert len(start.problem.metadata["coll.mesh"]) == 41
    run = start.continuation(("c", "T"), bounds={"c": (2.5, 4.0)},
                             settings=Settings(h0=0.05, hmax=0.5, directions=(1,), max_steps=5))
    for _ in run:
        pass
    doubled = run.branch()
    assert doubled.status == "stopped" and doubled.ends == ("max-steps",)
    assert abs(doubled.columns["c"][0] - pd.params["c"]) < 1e-4
    assert abs(doubled.columns["T"][0] - 2 * pd.params["T"]) < 1e-3
