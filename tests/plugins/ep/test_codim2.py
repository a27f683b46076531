"""Two-parameter curves of folds and Hopf points of equilibria against closed forms.

* ``x' = a + b x - x^3``: folds on ``4 b^3 = 27 a^2``, a cusp (CP) at the origin;
* Brusselator: Hopf points on ``B = 1 + A^2`` with frequency ``A``;
* Bogdanov-Takens normal form ``x' = y, y' = b1 + b2 x + x^2 + x y``: folds on
  ``b1 = b2^2 / 4``, Hopf points on ``b1 = 0, b2 < 0`` with ``omega^2 = -b2`` (neutral saddles
  for ``b2 > 0``), both curves through the BT point at the origin.
"""

import networkx as nx
import numpy as np
import pytest
import scipy.sparse as sp

from contcore import ProblemSpecError, Settings, Study, continuation
from contcore_model import VectorField
from contcore_ep import equilibrium_problem
from contcore_ep.fold_curve import fold_curve
from contcore_ep.hopf_curve import hopf_curve

from tests.plugins.ep.models import brusselator, brusselator_with_slaved_chain

S = Settings(h0=0.05, hmax=0.1)

CUSP = VectorField(dim=1, parameters=("a", "b"),
                   f=lambda x, p: np.array([p[0] + p[1] * x[0] - x[0] ** 3]),
                   dfdx=lambda x, p: np.array([[p[1] - 3 * x[0] ** 2]]), name="cusp")


def _bt_rhs(x, p):
    return np.array([x[1], p[0] + p[1] * x[0] + x[0] ** 2 + x[0] * x[1]])


def _bt_dfdx(x, p):
    zero, one = np.zeros_like(x[0]), np.ones_like(x[0])
    return np.array([[zero, one], [p[1] + 2 * x[0] + x[1], x[0]]])


BT = VectorField(dim=2, parameters=("b1", "b2"), f=_bt_rhs, dfdx=_bt_dfdx, name="BT normal form")


@pytest.fixture(scope="module")
def cusp_curve():
    ep = continuation(equilibrium_problem(CUSP, [1.2], [0.0, 1.0]), ["a"], bounds={"a": (-1, 1)},
                      settings=S, name="ep")
    sn = ep.special("SN")[0]
    run = fold_curve(CUSP, sn, ("a", "b"), parent=("ep", sn.label)).continuation(
        bounds={"b": (-1, 1.5)}, settings=S, name="fold")
    for _ in run:
        pass
    return run.branch()


def test_fold_curve_of_the_cusp_lies_on_the_discriminant(cusp_curve):
    a, b = cusp_curve.columns["a"], cusp_curve.columns["b"]
    assert np.ptp(b) > 1.4
    np.testing.assert_allclose(4 * b ** 3, 27 * a ** 2, atol=1e-12, rtol=0)
    x = np.array(cusp_curve.solutions)[:, 0]
    np.testing.assert_allclose(b, 3 * x ** 2, atol=1e-12, rtol=0)


def test_cusp_point_is_labelled_at_the_origin(cusp_curve):
    cp = cusp_curve.special("CP")
    assert len(cp) == 1
    assert abs(cp[0].params["a"]) < 1e-12 and abs(cp[0].params["b"]) < 1e-9
    assert not cusp_curve.special("BT")


def test_extremum_of_b_at_the_cusp(cusp_curve):
    ex = cusp_curve.special("EX")
    assert len(ex) == 1 and abs(ex[0].params["b"]) < 1e-9


def test_fold_curve_ends_at_the_bounds_on_both_sides(cusp_curve):
    assert cusp_curve.status == "ok"
    assert cusp_curve.message.count("parameter bound reached") == 2
    ends = [s for s in cusp_curve.special("EP") if s.index in (0, cusp_curve.n_points - 1)]
    assert sorted(round(s.params["b"], 12) for s in ends) == [1.5, 1.5]


def test_brusselator_hopf_curve_and_frequency():
    field = brusselator()
    A, B0 = 1.0, 1.5
    ep = continuation(equilibrium_problem(field, [A, B0 / A], [A, B0]), ["B"],
                      bounds={"B": (1.5, 2.5)}, settings=S)
    hb = ep.special("HB")[0]
    hc = continuation(hopf_curve(field, hb, ("A", "B")).problem, ["A", "B"], bounds={"A": (0.3, 2.0)},
                      settings=Settings(h0=0.05, hmax=0.2))
    a, b = hc.columns["A"], hc.columns["B"]
    assert a.min() == pytest.approx(0.3) and a.max() == pytest.approx(2.0)
    np.testing.assert_allclose(b, 1 + a ** 2, atol=1e-11, rtol=0)
    np.testing.assert_allclose(hc.columns["omega"], a, atol=1e-11, rtol=0)
    assert not hc.special("BT")


def test_sparse_hopf_curve_of_a_brusselator_driving_a_chain():
    # the equilibrium (A, B / A, 0, ..., 0) has the Brusselator's Hopf point at B = 1 + A^2
    field = brusselator_with_slaved_chain(60)
    x = np.concatenate([[1.0, 2.0], np.zeros(60)])
    start = hopf_curve(field, x=x, p=[1.0, 2.0], params=("A", "B"), dense_limit=10)
    hc = continuation(start.problem, ["A", "B"], bounds={"A": (0.5, 1.5)},
                      settings=Settings(h0=0.05, hmax=0.2))
    a, b = hc.columns["A"], hc.columns["B"]
    assert a.min() == pytest.approx(0.5) and a.max() == pytest.approx(1.5)
    np.testing.assert_allclose(b, 1 + a ** 2, atol=1e-11, rtol=0)
    np.testing.assert_allclose(hc.columns["omega"], a, atol=1e-11, rtol=0)
    assert "eigenvalues" not in hc.columns


@pytest.fixture(scope="module")
def bt_equilibria():
    # at b2 = -1.5 the equilibria x^2 + b2 x + b1 = 0 have a Hopf point at x = 0 (b1 = 0)
    # and a fold at x = 0.75 (b1 = 0.5625)
    x0 = (1.5 - np.sqrt(1.25)) / 2
    ep = continuation(equilibrium_problem(BT, [x0, 0.0], [0.25, -1.5]), ["b1"],
                      bounds={"b1": (-1, 1)}, settings=S, name="ep")
    return ep


def test_bt_normal_form_fold_curve(bt_equilibria):
    sn = bt_equilibria.special("SN")[0]
    fc = fold_curve(BT, sn, ("b2", "b1")).continuation(bounds={"b2": (-2, 1)}, settings=S)
    for _ in fc:
        pass
    br = fc.branch()
    b1, b2 = br.columns["b1"], br.columns["b2"]
    np.testing.assert_allclose(b1, b2 ** 2 / 4, atol=1e-12, rtol=0)
    bt = br.special("BT")
    assert len(bt) == 1 and abs(bt[0].params["b2"]) < 1e-9 and abs(bt[0].params["b1"]) < 1e-12
    assert not br.special("CP")


def test_bt_normal_form_hopf_curve_becomes_neutral_saddles(bt_equilibria):
    hb = bt_equilibria.special("HB")[0]
    assert abs(hb.params["b1"]) < 1e-9
    hc = continuation(hopf_curve(BT, hb, ("b2", "b1")).problem, ["b2", "b1"],
                      bounds={"b2": (-2, 1)}, settings=S)
    b1, b2 = hc.columns["b1"], hc.columns["b2"]
    assert b2.min() == pytest.approx(-2) and b2.max() == pytest.approx(1)
    np.testing.assert_allclose(b1, 0.0, atol=1e-12, rtol=0)
    np.testing.assert_allclose(hc.columns["kappa"], -b2, atol=1e-12, rtol=0)
    bt = hc.special("BT")
    assert len(bt) == 1 and abs(bt[0].params["b2"]) < 1e-12


def test_curves_are_runs_in_the_branch_graph(tmp_path):
    study = Study(tmp_path / "study")
    ep = study.run("ep", equilibrium_problem(CUSP, [1.2], [0.0, 1.0]), ["a"], bounds={"a": (-1, 1)},
                   settings=S)
    sn = ep.special("SN")[0]
    start = fold_curve(CUSP, sn, ("a", "b"), parent=("ep", sn.label))
    study.run("fold", start.problem, bounds={"b": (0.5, 1.5)}, settings=S, **start.study_arguments())
    assert study.graph.has_edge("ep", "fold")
    assert study.graph.edges["ep", "fold"]["label"] == sn.label
    assert nx.is_directed_acyclic_graph(study.graph)
    assert study.load("fold").parent == ("ep", sn.label)


def test_wrong_curve_parameters_are_reported():
    with pytest.raises(ProblemSpecError, match="two different parameters"):
        fold_curve(CUSP, x=[1.0], p=[0.0, 1.0], params=("a",))
    with pytest.raises(ProblemSpecError, match="unknown parameter 'c'"):
        hopf_curve(brusselator(), x=[1.0, 2.0], p=[1.0, 2.0], params=("A", "c"))


def test_closed_fold_curve_ends_as_a_closed_loop():
    # x' = x^2 + a^2 + b^2 - 1 folds at x = 0 on the unit circle of (a, b)
    ring = VectorField(dim=1, parameters=("a", "b"),
                       f=lambda x, p: np.array([x[0] ** 2 + p[0] ** 2 + p[1] ** 2 - 1.0]),
                       dfdx=lambda x, p: np.array([[2 * x[0]]]), name="ring")
    curve = fold_curve(ring, x=[0.0], p=[1.0, 0.0], params=("b", "a")).continuation(
        settings=Settings(h0=0.1, hmax=0.2, max_steps=200))
    for _ in curve:
        pass
    br = curve.branch()
    assert "closed loop" in br.message
    np.testing.assert_allclose(np.hypot(br.columns["a"], br.columns["b"]), 1.0, atol=1e-12, rtol=0)
    assert len(br.special("EX")) == 4  # extrema of a and b around the circle


def _shifted_bratu(n):
    """``u'' + lam e^u + s = 0`` on (0, 1), Dirichlet, n interior nodes: sparse ``f_x``."""
    h = 1.0 / (n + 1)
    lap = sp.diags([np.ones(n - 1), -2 * np.ones(n), np.ones(n - 1)], [-1, 0, 1], format="csr") / h ** 2
    return VectorField(dim=n, parameters=("lam", "s"), f=lambda x, p: lap @ x + p[0] * np.exp(x) + p[1],
                       dfdx=lambda x, p: sp.csr_array(lap + sp.diags(p[0] * np.exp(x))),
                       dfdp=lambda x, p: np.column_stack([np.exp(x), np.ones(n)]), name=f"bratu{n}+s")


def test_sparse_fold_curve_matches_one_parameter_folds():
    field = _shifted_bratu(20)
    ep = continuation(equilibrium_problem(field, np.zeros(20), [0.0, 0.0]), ["lam"],
                      bounds={"lam": (0.0, 4.0)},
                      settings=Settings(h0=0.1, hmax=0.5, directions=(1,), max_steps=25))
    sn = ep.special("SN")[0]
    curve = continuation(fold_curve(field, sn, ("s", "lam")).problem, ["s", "lam"],
                         bounds={"s": (-0.5, 0.5)}, settings=Settings(h0=0.05, hmax=0.2))
    assert curve.message.count("parameter bound reached") == 2
    for i in (1, curve.n_points - 2):
        u = curve.solutions[i]
        lam, s = curve.columns["lam"][i], curve.columns["s"][i]
        one = continuation(equilibrium_problem(field, u[:20], [lam - 0.05, s]), ["lam"],
                           bounds={"lam": (lam - 0.05, lam + 0.05)},
                           settings=Settings(h0=0.02, hmax=0.05, directions=(1,)))
        found = one.special("SN")
        assert len(found) == 1 and abs(found[0].params["lam"] - lam) < 1e-8


def _bautin(x, p):
    b1, b2 = p
    r2 = x[0] ** 2 + x[1] ** 2
    g = b1 + b2 * r2 - r2 * r2
    return np.array([g * x[0] - x[1], x[0] + g * x[1]])


BAUTIN = VectorField(dim=2, parameters=("b1", "b2"), f=_bautin, name="Bautin normal form")


def test_bautin_point_and_first_lyapunov_coefficient_on_the_hopf_curve():
    # z' = (b1 + i) z + b2 z |z|^2 - z |z|^4: Hopf curve b1 = 0 with omega = 1; with <q, q> = 1
    # the real state is sqrt(2) z, so the first Lyapunov coefficient is l1 = 2 b2
    start = hopf_curve(BAUTIN, x=[0.0, 0.0], p=[0.0, -0.5], params=("b2", "b1"))
    hc = continuation(start.problem, ["b2", "b1"], bounds={"b2": (-0.5, 0.5)}, settings=S)
    np.testing.assert_allclose(hc.columns["b1"], 0.0, atol=1e-12, rtol=0)
    np.testing.assert_allclose(hc.columns["hopf.l1"], 2 * hc.columns["b2"], atol=1e-6, rtol=0)
    gh = hc.special("GH")
    assert len(gh) == 1 and abs(gh[0].params["b2"]) < 1e-7
    assert not hc.special("BT")


def _bautin_dfdx(x, p):
    b1, b2 = p
    r2 = x[0] ** 2 + x[1] ** 2
    g = b1 + b2 * r2 - r2 * r2
    g0, g1 = 2 * x[0] * (b2 - 2 * r2), 2 * x[1] * (b2 - 2 * r2)
    return np.array([[g + x[0] * g0, x[0] * g1 - 1], [1 + x[1] * g0, g + x[1] * g1]])


def _bent_bautin(a=0.7):
    """The Bautin form in coordinates ``x = y + Q(y)``, ``Q(y) = a (y0^2, y0 y1 + 2 y1^2)``.

    ``y' = M(y)^{-1} F(y + Q(y))`` with ``M = I + DQ``: quadratic terms appear (at b2 = 0.3 the
    cubic term of the l1 formula alone gives 0.845 instead of 0.6), the linear part and hence
    the normalisation of ``q`` stay, and ``l1`` is invariant.  Point evaluations only.
    """
    def q_map(y):
        return a * np.array([y[0] ** 2, y[0] * y[1] + 2 * y[1] ** 2])

    def jac_q(y):
        return a * np.array([[2 * y[0], 0.0], [y[1], y[0] + 4 * y[1]]])

    def f(y, p):
        return np.linalg.solve(np.eye(2) + jac_q(y), _bautin(y + q_map(y), p))

    def dfdx(y, p):
        m = np.eye(2) + jac_q(y)
        fx = _bautin_dfdx(y + q_map(y), p) @ m
        dm = [a * np.array([[2.0, 0.0], [0.0, 1.0]]), a * np.array([[0.0, 0.0], [1.0, 4.0]])]
        g = f(y, p)
        return np.linalg.solve(m, fx - np.column_stack([dm[j] @ g for j in range(2)]))

    return VectorField(dim=2, parameters=("b1", "b2"), f=f, dfdx=dfdx, name="bent Bautin")


def test_first_lyapunov_coefficient_is_invariant_under_a_quadratic_change_of_coordinates():
    field = _bent_bautin()
    start = hopf_curve(field, x=[0.0, 0.0], p=[0.0, -0.4], params=("b2", "b1"))
    hc = continuation(start.problem, ["b2", "b1"], bounds={"b2": (-0.4, 0.4)}, settings=S)
    np.testing.assert_allclose(hc.columns["hopf.l1"], 2 * hc.columns["b2"], atol=1e-6, rtol=0)
    gh = hc.special("GH")
    assert len(gh) == 1 and abs(gh[0].params["b2"]) < 1e-7
