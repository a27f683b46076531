"""Normal-form coefficients recorded at the GH, ZH and HH points that fold and Hopf curves
locate, against the closed forms of tests/plugins/ep/test_normal_forms_codim2.py, and their
rows in ``contcore show``."""

import numpy as np
import pytest

from contcore import Settings, Study
from contcore.cli import main
from contcore_model import VectorField
from contcore_ep.fold_curve import fold_curve
from contcore_ep.hopf_curve import hopf_curve

from .test_normal_forms_codim2 import (_coupled_van_der_pol, _expected_e, _langford, _lienard,
                                      _zero_hopf_form)


def _curve(start, bounds, **settings):
    run = start.continuation(bounds=bounds, settings=Settings(directions=(1,), **settings), name="curve")
    for _ in run:
        pass
    return run.branch()


def test_the_bautin_point_of_a_hopf_curve_carries_l2():
    # Lienard x'' + (mu + a x^2 + b x^4) x' + x = 0: Hopf curve mu = 0, l1 = -a / 4, l2 = -b / 4
    curve = _curve(hopf_curve(_lienard(0.7), x=[0.0, 0.0], p=[0.0, -0.3], params=("a", "mu")),
                   {"a": (-0.3, 0.3)}, h0=0.1, hmax=0.2)
    gh = curve.special("GH")
    assert len(gh) == 1 and abs(gh[0].params["a"]) < 1e-7
    assert gh[0].columns["nf.gh.l2"] == pytest.approx(-0.7 / 4, rel=1e-6)
    assert gh[0].columns["nf.gh.nondegenerate"] == 1.0
    # recorded at the labelled point only
    assert np.count_nonzero(np.isfinite(curve.columns["nf.gh.l2"])) == 1


def test_the_zero_hopf_point_of_langfords_hopf_curve_carries_its_coefficients():
    curve = _curve(hopf_curve(_langford(), x=np.zeros(3), p=[-0.2, 3.2], params=("lam", "rho")),
                   {"lam": (-0.2, 0.1)}, h0=0.05, hmax=0.1)
    zh = curve.special("ZH")
    assert len(zh) == 1 and abs(zh[0].params["lam"]) < 1e-9
    c = zh[0].columns
    assert (c["nf.zh.b"], c["nf.zh.c"], c["nf.zh.theta"], c["nf.zh.E"]) == pytest.approx((-1, -2, -1, -3), rel=1e-7)
    assert (c["nf.zh.s"], c["nf.zh.torus"], c["nf.zh.nondegenerate"]) == (1.0, 1.0, 1.0)


def test_the_hopf_hopf_point_of_coupled_oscillators_carries_p11_to_p22():
    a, w1, w2 = ((1.0, 0.5), (-0.7, 2.0)), np.sqrt(5.0), 1.0
    curve = _curve(hopf_curve(_coupled_van_der_pol(a), x=np.zeros(4), p=[0.0, -0.3], params=("mu2", "mu1")),
                   {"mu2": (-0.3, 0.3)}, h0=0.1, hmax=0.2)
    hh = curve.special("HH")
    assert len(hh) == 1 and abs(hh[0].params["mu2"]) < 1e-9
    c = hh[0].columns
    expected = (-a[0][0] / (2 * (1 + w1 ** 2)), -a[0][1] / (1 + w2 ** 2), -a[1][0] / (1 + w1 ** 2),
                -a[1][1] / (2 * (1 + w2 ** 2)))
    assert (c["nf.hh.p11"], c["nf.hh.p12"], c["nf.hh.p21"], c["nf.hh.p22"]) == pytest.approx(expected, rel=1e-7)
    assert c["nf.hh.simple"] == 1.0 and c["nf.hh.nondegenerate"] == 1.0


ZH = dict(b=0.9, c=-0.6, d=0.3, f=-0.45, a=0.7 + 0.2j, g=-0.4 + 0.3j, h=0.5 - 0.1j)


def _unfolded_zero_hopf():
    """The zero-Hopf form of test_normal_forms_codim2 (``omega = 0.8``) plus ``beta_1`` in
    ``w'`` and ``beta_2 z`` in ``z'``: fold curve ``beta_1 = 0`` (at ``w = z = 0``), zero-Hopf
    at ``beta_2 = 0``."""
    form = _zero_hopf_form(**ZH)

    def f(x, p):
        return form.rhs(x) + np.array([p[0], p[1] * x[1], p[1] * x[2], 0.0])

    def dfdx(x, p):
        return form.jacobian(x) + np.diag([0.0, p[1], p[1], 0.0])

    return VectorField(dim=4, parameters=("beta1", "beta2"), f=f, dfdx=dfdx, name="zero-Hopf")


def test_the_zero_hopf_point_of_a_fold_curve_carries_its_coefficients():
    curve = _curve(fold_curve(_unfolded_zero_hopf(), x=np.zeros(4), p=[0.0, -0.2], params=("beta2", "beta1")),
                   {"beta2": (-0.2, 0.2)}, h0=0.1, hmax=0.2)
    zh = curve.special("ZH")
    assert len(zh) == 1 and abs(zh[0].params["beta2"]) < 1e-9
    c = zh[0].columns
    # unit eigenvectors: q_0 = e_0, q_1 = (e_1 - i e_2) / sqrt 2, so |z|^2 = 2 |z_unit|^2
    assert (c["nf.zh.b"], c["nf.zh.c"]) == pytest.approx((ZH["b"], 2 * ZH["c"]), rel=1e-8)
    assert c["nf.zh.theta"] == pytest.approx(ZH["a"].real / ZH["b"], rel=1e-8)
    assert c["nf.zh.E"] == pytest.approx(_expected_e(**ZH), rel=1e-8)
    assert c["nf.zh.torus"] == 1.0


def test_contcore_show_lists_the_coefficients_of_a_special_point(tmp_path, capsys):
    study = Study(tmp_path / "s")
    start = hopf_curve(_lienard(0.7), x=[0.0, 0.0], p=[0.0, -0.3], params=("a", "mu"))
    study.run("hopf", start.problem, bounds={"a": (-0.3, 0.3)},
              settings=Settings(directions=(1,), h0=0.1, hmax=0.2), **start.study_arguments())
    assert main(["show", str(tmp_path / "s")]) == 0
    lines = capsys.readouterr().out.splitlines()
    header = next(line for line in lines if line.startswith("run ") and "label" in line)
    gh = next(line for line in lines if " GH " in line)
    start = header.index("nf.gh.l2")  # aligned columns (blank cells where a row has none)
    assert float(gh[start:].split()[0]) == pytest.approx(-0.175, rel=1e-6)


def test_the_cusp_point_of_a_fold_curve_carries_c():
    # x' = a + b x - x^3: the cusp at the origin, w' = -w^3 (q = 1)
    cusp = VectorField(dim=1, parameters=("a", "b"),
                       f=lambda x, p: np.array([p[0] + p[1] * x[0] - x[0] ** 3]),
                       dfdx=lambda x, p: np.array([[p[1] - 3 * x[0] ** 2]]))
    x0 = np.sqrt(0.5 / 3)
    run = fold_curve(cusp, x=[x0], p=[x0 ** 3 - 0.5 * x0, 0.5], params=("b", "a")).continuation(
        bounds={"b": (-0.1, 0.6)}, settings=Settings(directions=(-1,), h0=0.05, hmax=0.1), name="fold")
    for _ in run:
        pass
    cp = run.branch().special("CP")
    assert len(cp) == 1 and cp[0].columns["nf.cp.c"] == pytest.approx(-1.0, rel=1e-9)
    assert cp[0].columns["nf.cp.nondegenerate"] == 1.0


def test_the_bogdanov_takens_point_of_a_fold_curve_carries_a_and_b():
    # x' = y, y' = b1 + b2 x + x^2 + x y: q0 = (1, 0), q1 = (0, 1), p1 = (0, 1), p0 = (1, 0),
    # a = f2_xx / 2 = 1, b = f2_xy = 1
    field = VectorField(dim=2, parameters=("b1", "b2"),
                        f=lambda x, p: np.array([x[1], p[0] + p[1] * x[0] + x[0] ** 2 + x[0] * x[1]]),
                        dfdx=lambda x, p: np.array([[0.0, 1.0], [p[1] + 2 * x[0] + x[1], x[0]]]))
    folds = _curve(fold_curve(field, x=[0.5, 0.0], p=[0.25, -1.0], params=("b2", "b1")),
                   {"b2": (-1.0, 1.0)}, h0=0.1, hmax=0.2)
    bt = folds.special("BT")
    assert len(bt) == 1
    assert (bt[0].columns["nf.bt.a"], bt[0].columns["nf.bt.b"]) == pytest.approx((1.0, 1.0), rel=1e-6)


def test_a_pole_of_l1_at_a_zero_hopf_point_is_no_bautin_point():
    # on Langford's Hopf curve l1 ~ 8 / lam changes sign through infinity at the ZH point
    curve = _curve(hopf_curve(_langford(), x=np.zeros(3), p=[-0.1, 3.1], params=("lam", "rho")),
                   {"lam": (-0.1, 0.05)}, h0=0.05, hmax=0.1)
    assert len(curve.special("ZH")) == 1
    assert curve.special("GH") == []
