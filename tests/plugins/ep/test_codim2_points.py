"""Zero-Hopf and Hopf-Hopf points on curves of equilibria, and normal-form coefficients at
cusp and Bogdanov-Takens points, against closed forms (center-manifold reductions by hand)."""

import numpy as np
import pytest

from contcore import ProblemSpecError, Settings
from contcore_model import VectorField
from contcore_ep.fold_curve import fold_curve
from contcore_ep.hopf_curve import hopf_curve, hopf_curve_from_bt
from contcore_ep.normal_forms import bogdanov_takens_coefficients, cusp_coefficient


def _run(start, bounds, **settings):
    run = start.continuation(bounds=bounds, settings=Settings(directions=(1,), **settings), name="curve")
    for _ in run:
        pass
    return run.branch()


def _fold_hopf(x, p):
    """A Hopf block ``(mu +- i)`` beside ``x_3' = nu + x_3^2``: folds at ``nu = 0`` (``x_3 = 0``),
    Hopf points at ``mu = 0``; they meet in a zero-Hopf point at the origin."""
    mu, nu = p
    return np.array([mu * x[0] - x[1], x[0] + mu * x[1], nu + x[2] ** 2])


FOLD_HOPF = VectorField(dim=3, parameters=("mu", "nu"), f=_fold_hopf, name="fold-Hopf")


def _double_hopf(x, p):
    """Two Hopf blocks ``(mu_1 +- i)`` and ``(mu_2 +- 2 i)``: a Hopf-Hopf point at the origin."""
    m1, m2 = p
    return np.array([m1 * x[0] - x[1], x[0] + m1 * x[1], m2 * x[2] - 2 * x[3], 2 * x[2] + m2 * x[3]])


DOUBLE_HOPF = VectorField(dim=4, parameters=("mu1", "mu2"), f=_double_hopf, name="double Hopf")


def test_zero_hopf_on_the_fold_curve():
    curve = _run(fold_curve(FOLD_HOPF, x=np.zeros(3), p=[-0.3, 0.0], params=("mu", "nu")),
                 {"mu": (-0.3, 0.3)}, h0=0.05, hmax=0.1)
    zh = curve.special("ZH")
    assert len(zh) == 1 and abs(zh[0].params["mu"]) < 1e-10 and abs(zh[0].params["nu"]) < 1e-12


def test_zero_hopf_on_the_hopf_curve():
    # Hopf points at mu = 0 on the branch x_3 = -sqrt(-nu) (eigenvalue -2 sqrt(-nu) -> 0)
    curve = _run(hopf_curve(FOLD_HOPF, x=[0.0, 0.0, -0.5], p=[0.0, -0.25], params=("nu", "mu")),
                 {"nu": (-0.25, 0.0)}, h0=0.02, hmax=0.05, max_steps=40)
    zh = curve.special("ZH")
    assert len(zh) == 1 and abs(zh[0].params["nu"]) < 1e-9 and abs(zh[0].params["mu"]) < 1e-12


def test_hopf_hopf_on_the_hopf_curve():
    curve = _run(hopf_curve(DOUBLE_HOPF, x=np.zeros(4), p=[0.0, -0.3], params=("mu2", "mu1")),
                 {"mu2": (-0.3, 0.3)}, h0=0.05, hmax=0.1)
    hh = curve.special("HH")
    assert len(hh) == 1 and abs(hh[0].params["mu2"]) < 1e-10
    assert not curve.special("ZH")


@pytest.mark.parametrize("s, d, e", [(1.0, 0.0, 0.0), (-0.5, 2.0, 0.75)])
def test_cusp_coefficient(s, d, e):
    # x' = a + b x + s x^3 + d x y, y' = -y + e x^2: on the center manifold y = e x^2 + O(x^4),
    # so x' = (s + d e) x^3 at a = b = 0
    def f(x, p):
        return np.array([p[0] + p[1] * x[0] + s * x[0] ** 3 + d * x[0] * x[1], -x[1] + e * x[0] ** 2])

    field = VectorField(dim=2, parameters=("a", "b"), f=f)
    assert cusp_coefficient(field, np.zeros(2), np.zeros(2)) == pytest.approx(s + d * e, abs=1e-6)


@pytest.mark.parametrize("a, b, c", [(1.0, 1.0, 0.0), (-0.7, 2.0, 0.4)])
def test_bogdanov_takens_coefficients(a, b, c):
    # x1' = x2, x2' = b1 + b2 x1 + a x1^2 + b x1 x2 + c x3, x3' = -x3 + x1^2: on the center
    # manifold x3 = x1^2 - 2 x1 x2 + 2 x2^2 + O(3), so x2' = (a + c) x1^2 + (b - 2c) x1 x2 + 2c x2^2;
    # the x2^2 term of the second equation leaves the normal form (Kuznetsov Lemma 8.7)
    def f(x, p):
        return np.array([x[1], p[0] + p[1] * x[0] + a * x[0] ** 2 + b * x[0] * x[1] + c * x[2],
                         -x[2] + x[0] ** 2])

    field = VectorField(dim=3, parameters=("b1", "b2"), f=f)
    bt = bogdanov_takens_coefficients(field, np.zeros(3), np.zeros(2))
    assert bt.a == pytest.approx(a + c, abs=1e-7) and bt.b == pytest.approx(b - 2 * c, abs=1e-7)


def test_normal_forms_refuse_a_regular_point():
    with pytest.raises(ProblemSpecError, match="not singular"):
        cusp_coefficient(FOLD_HOPF, [0.0, 0.0, 1.0], [0.5, -1.0])


def _bt_normal_form(x, p):
    """``x' = y, y' = b1 + b2 x + x^2 + x y``: folds on ``b1 = b2^2 / 4``, BT at the origin,
    Hopf points on ``b1 = 0, b2 < 0`` with ``omega^2 = -b2`` (neutral saddles for ``b2 > 0``)."""
    return np.array([x[1], p[0] + p[1] * x[0] + x[0] ** 2 + x[0] * x[1]])


def test_hopf_curve_from_the_bt_point_of_a_fold_curve():
    field = VectorField(dim=2, parameters=("b1", "b2"), f=_bt_normal_form)
    folds = _run(fold_curve(field, x=[0.5, 0.0], p=[0.25, -1.0], params=("b2", "b1")),
                 {"b2": (-1.0, 1.0)}, h0=0.05, hmax=0.1)
    bt = folds.special("BT")
    assert len(bt) == 1
    run = hopf_curve_from_bt(field, bt[0], ("b2", "b1")).continuation(
        bounds={"b2": (-0.5, 0.5)}, settings=Settings(h0=0.02, hmax=0.05), name="hopf")
    for _ in run:
        pass
    hopf = run.branch()
    b2, kappa = hopf.columns["b2"], hopf.columns["kappa"]
    assert hopf.status == "ok" and b2.min() == pytest.approx(-0.5) and b2.max() == pytest.approx(0.5)
    assert np.max(np.abs(hopf.columns["b1"])) < 1e-9
    np.testing.assert_allclose(kappa, -b2, atol=1e-9)
