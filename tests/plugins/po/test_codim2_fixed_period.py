"""Families of cycles at fixed period against the closed form of a SNIC oscillator.

``r' = r (1 - r^2), theta' = nu - mu r sin(theta)`` (Cartesian form) has the cycle ``r = 1``
with period ``T = 2 pi / sqrt(nu^2 - mu^2)`` for ``nu > |mu|``; the period grows without
bound towards the saddle-node-on-invariant-circle (homoclinic) curve ``nu = |mu|``.  The
cycles of one fixed period lie on the hyperbola ``nu^2 - mu^2 = (2 pi / T)^2``, on which
``nu`` is smallest (``EX``) at ``mu = 0``: below ``nu = 2 pi / T`` no such cycle exists.
"""

import numpy as np
import pytest

from contcore import ProblemSpecError, Settings, continuation
from contcore_model.vector_field import VectorField
from contcore_po import periodic_orbit
from contcore_po.codim2 import fixed_period_family

from tests.plugins.po.test_codim2_curves import DUFFING

PERIOD = 20.0


def _rhs(x, p):
    mu, nu = p
    s = 1 - x[0] ** 2 - x[1] ** 2
    w = nu - mu * x[1]
    return np.array([x[0] * s - x[1] * w, x[1] * s + x[0] * w])


def _dfdx(x, p):
    mu, nu = p
    a, b = x[0], x[1]
    s = 1 - a * a - b * b
    w = nu - mu * b
    return np.array([[s - 2 * a * a, -2 * a * b - w + mu * b], [-2 * a * b + w, s - 2 * b * b - mu * a]])


SNIC = VectorField(dim=2, parameters=("mu", "nu"), f=_rhs, dfdx=_dfdx, name="SNIC oscillator")


def _family(ntst):
    t = np.linspace(0, 2 * np.pi, 50)
    start = periodic_orbit(SNIC, t, np.array([np.cos(t), np.sin(t)]), [0.0, 1.0], ntst=ntst,
                           period_threshold=PERIOD)
    cycles = continuation(start, ["mu", "T"], bounds={"mu": (0.0, 0.99)},
                          settings=Settings(h0=0.05, hmax=0.5, directions=(1,)), name="po")
    tinf = cycles.special("Tinf")[0]
    run = fixed_period_family(SNIC, tinf, ("mu", "nu"), parent=("po", tinf.label)).continuation(
        bounds={"mu": (-0.95, 0.96)}, settings=Settings(h0=0.05, hmax=0.5), name="homoclinic")
    for _ in run:
        pass
    return tinf, run.branch()


def _hyperbola_error(branch):
    mu, nu = branch.columns["mu"], branch.columns["nu"]
    return np.max(np.abs(nu ** 2 - mu ** 2 - (2 * np.pi / PERIOD) ** 2))


@pytest.fixture(scope="module")
def family():
    return _family(30)


def test_period_threshold_is_crossed_where_the_closed_form_says(family):
    tinf, _ = family
    assert tinf.params["mu"] == pytest.approx(np.sqrt(1 - (2 * np.pi / PERIOD) ** 2), abs=1e-7)


def test_fixed_period_family_lies_on_the_hyperbola(family):
    _, branch = family
    np.testing.assert_allclose(branch.columns["T"], PERIOD, rtol=1e-14)
    assert _hyperbola_error(branch) < 1e-7
    assert branch.active == ("mu", "nu") and branch.parent[0] == "po"


def test_critical_nu_is_the_extremum_at_mu_zero(family):
    _, branch = family
    ex = branch.special("EX")
    assert len(ex) == 1
    assert abs(ex[0].params["mu"]) < 1e-9
    assert ex[0].params["nu"] == pytest.approx(2 * np.pi / PERIOD, abs=1e-10)
    assert np.min(branch.columns["nu"]) >= ex[0].params["nu"] - 1e-12


def test_fixed_period_family_ends_at_the_bounds(family):
    _, branch = family
    assert branch.status == "ok" and branch.message.count("parameter bound reached") == 2
    assert branch.columns["mu"].min() == pytest.approx(-0.95)
    assert branch.columns["mu"].max() == pytest.approx(0.96)


@pytest.mark.slow
def test_hyperbola_error_converges_at_the_collocation_order(family):
    _, coarse = family
    _, fine = _family(60)
    # superconvergence of Gauss collocation with ncol = 4: error ~ ntst^-8 at mesh points
    assert _hyperbola_error(coarse) / _hyperbola_error(fine) > 2 ** 6


def test_forced_fields_are_refused():
    with pytest.raises(ProblemSpecError, match="is forced"):
        fixed_period_family(DUFFING, None, ("F", "Omega"))
