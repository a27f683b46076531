"""PD curve of a forced (parametrically excited) cycle against direct integration.

``x'' + c x' + (1 + h cos(Omega t)) x + x^3 = 0``: the trivial orbit ``x = 0`` is a forced
periodic orbit of period ``2 pi / Omega``; it period-doubles on the boundary of the
principal instability tongue of the damped Mathieu equation, a V-shaped curve in
``(Omega, h)`` with its tip near ``Omega = 2, h = 2 c``.  The reference is the monodromy
matrix of the linear Mathieu equation integrated by DOP853 (rtol 1e-12), independent of the
collocation: on the computed PD curve it must have the eigenvalue -1.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore import Study
from contcore.settings import Settings
from contcore_model.vector_field import VectorField
from contcore_po import forced_periodic_orbit
from contcore_po.codim2 import pd_curve

DAMPING = 0.1


def _rhs(t, x, p):
    omega, h, c = p
    return np.array([x[1], -c * x[1] - (1 + h * np.cos(omega * t)) * x[0] - x[0] ** 3])


def _dfdx(t, x, p):
    omega, h, c = p
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, one], [-(1 + h * np.cos(omega * t)) - 3 * x[0] ** 2, -c * one]])


MATHIEU = VectorField(dim=2, parameters=("Omega", "h", "c"), f=_rhs, dfdx=_dfdx, autonomous=False,
                      period_parameter="Omega", name="Mathieu-Duffing")


def _monodromy_eigenvalues(omega, h):
    p = np.array([omega, h, DAMPING])

    def variational(t, y):
        return (_dfdx(t, np.zeros(2), p) @ y.reshape(2, 2)).ravel()

    sol = solve_ivp(variational, (0, 2 * np.pi / omega), np.eye(2).ravel(), method="DOP853",
                    rtol=1e-12, atol=1e-13)
    return np.linalg.eigvals(sol.y[:, -1].reshape(2, 2))


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    study = Study(tmp_path_factory.mktemp("mathieu"))
    trivial = forced_periodic_orbit(MATHIEU, np.zeros((2, 16)), [2.0, 0.0, DAMPING], ntst=20)
    first = study.run("trivial", trivial, ["h"], bounds={"h": (0.0, 1.0)},
                      settings=Settings(h0=0.05, hmax=0.2, directions=(1,)))
    pd = first.special("PD")[0]
    start = pd_curve(MATHIEU, pd, ("Omega", "h"), parent=("trivial", pd.label))
    study.run("tongue", start.problem, bounds={"Omega": (1.7, 2.3)}, settings=Settings(h0=0.05, hmax=0.5),
              **start.study_arguments())
    return study


@pytest.fixture(scope="module")
def tongue(study):
    return study.load("tongue")


def test_pd_curve_has_the_integrated_multiplier_minus_one(tongue):
    for i in np.linspace(0, tongue.n_points - 1, 6).astype(int):
        lam = _monodromy_eigenvalues(tongue.columns["Omega"][i], tongue.columns["h"][i])
        assert np.min(np.abs(lam + 1)) < 1e-9
    assert np.max(tongue.columns["critical_error"]) < 1e-12


def test_tongue_tip_is_the_extremum_of_h(tongue):
    ex = tongue.special("EX")
    assert len(ex) == 1
    assert ex[0].params["h"] == pytest.approx(np.min(tongue.columns["h"]), abs=1e-9)
    assert abs(ex[0].params["Omega"] - 2.0) < 0.01 and abs(ex[0].params["h"] - 2 * DAMPING) < 0.01
    lam = _monodromy_eigenvalues(ex[0].params["Omega"], ex[0].params["h"])
    assert np.min(np.abs(lam + 1)) < 1e-9


def test_tongue_leaves_through_both_frequency_bounds(tongue):
    assert tongue.message.count("parameter bound reached") == 2
    assert tongue.columns["Omega"].min() == pytest.approx(1.7)
    assert tongue.columns["Omega"].max() == pytest.approx(2.3)


def test_pd_curve_is_an_edge_of_the_branch_graph(study, tongue):
    pd = study.load("trivial").special("PD")[0]
    assert study.graph.has_edge("trivial", "tongue")
    assert study.graph.edges["trivial", "tongue"]["label"] == pd.label
    assert study.graph.edges["trivial", "tongue"]["kind"] == "PD"
    assert tongue.parent == ("trivial", pd.label)


def test_a_point_of_the_curve_restarts_the_curve(tongue):
    ex = tongue.special("EX")[0]
    again = pd_curve(MATHIEU, ex, ("h", "Omega"))
    n = again.problem.slices["po.p"][-1] + 1
    np.testing.assert_array_equal(again.problem.u0[:n], ex.u[:n])
    assert again.problem.dim == ex.u.size
    assert again.active == ("h", "Omega")
