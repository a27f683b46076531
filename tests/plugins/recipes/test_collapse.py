"""The collapse test extrapolates a cycle family's end onto a Hopf point (closed form).

``z' = (Omega - 1 - sin |z|^2 + i (1 + |z|^2)) z``: cycles ``|z|^2 = arcsin(Omega - 1)`` born at
the Hopf point ``Omega = 1`` (a polynomial law to no order), continued towards it from
``Omega = 1.04`` until their size is 5 % of the first one's.
"""

import numpy as np
import pytest

from contcore import Settings
from contcore.atlas import Continuation
from contcore_model.vector_field import VectorField
from contcore_po import periodic_orbit
from contcore_recipes.collapse import add_collapse_test, collapse_of, matched_hopf


def _hopf(x, p):
    r2 = x[0] ** 2 + x[1] ** 2
    a = p[0] - 1.0 - np.sin(r2)
    w = 1.0 + r2
    return np.array([a * x[0] - w * x[1], a * x[1] + w * x[0]])


@pytest.fixture(scope="module")
def shrinking():
    field = VectorField(dim=2, parameters=("Omega",), f=_hopf, name="Hopf")
    r2 = np.arcsin(0.04)
    period = 2 * np.pi / (1 + r2)
    t = np.linspace(0, period, 100)
    cycle = np.sqrt(r2) * np.array([np.cos(2 * np.pi * t / period), np.sin(2 * np.pi * t / period)])
    problem = add_collapse_test(periodic_orbit(field, t, cycle, [1.04], ntst=10, ncol=4), 2, 1e-6, 0.05,
                                hopf=[(7, 1.0, 1e-12), (9, 1.1, 1e-12)])
    run = Continuation(problem, ("Omega", "T"), settings=Settings(h0=0.01, hmax=0.05, max_steps=200, directions=(-1,)))
    for _ in run:
        pass
    return run.branch()


def test_the_end_of_a_shrinking_family_is_extrapolated_onto_its_hopf_point(shrinking):
    end = collapse_of(shrinking)
    assert shrinking.special_points[-1].kind == "EP"
    assert end.distance == pytest.approx(1e-4, rel=0.05)  # the last cycle: 5 % of the first's size
    assert end.hopf == 7 and end.hopf_omega == 1.0
    assert end.omega == pytest.approx(1.0, abs=1e-10)  # measured 1e-15
    assert end.error < 1e-9


def test_an_extrapolated_end_far_from_every_hopf_point_matches_none(shrinking):
    end = collapse_of(shrinking)
    label, at = matched_hopf(end.omega, end.error, end.residual, [(7, 1.0 + 1e-6, 1e-12)])
    assert label == -1 and np.isnan(at)
    # within 10 error estimates plus the HB point's own accuracy it matches
    assert matched_hopf(end.omega, end.error, end.residual, [(7, end.omega + 9 * end.error + 1e-7, 1e-7)])[0] == 7
