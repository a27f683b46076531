"""Bad input raises ProblemSpecError naming the argument."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_model.vector_field import VectorField
from contcore_po import doubled_cycles, forced_periodic_orbit, periodic_orbit


def _forced():
    return VectorField(dim=2, parameters=("Omega",), f=lambda t, x, p: np.array([x[1], -x[0] + np.cos(p[0] * t)]),
                       autonomous=False, period_parameter="Omega")


def test_samples_shape_is_checked(sl_field):
    with pytest.raises(ProblemSpecError, match="`x` must have shape"):
        periodic_orbit(sl_field, np.linspace(0, 1, 10), np.zeros((2, 10)), [0.1, 1.0, 0.0, 0.5])


def test_parameter_names_are_checked(sl_field, sl_samples):
    t, x = sl_samples(0.5, 1.0, 0.0)
    with pytest.raises(ProblemSpecError, match="lacks values"):
        periodic_orbit(sl_field, t, x, {"mu": 0.5})


def test_forced_orbit_must_span_whole_forcing_periods():
    t = np.linspace(0, 5.0, 20)
    with pytest.raises(ProblemSpecError, match="whole number of forcing"):
        periodic_orbit(_forced(), t, np.zeros((2, 20)), [1.0])


def test_forced_constructor_rejects_autonomous_field(sl_field):
    with pytest.raises(ProblemSpecError, match="autonomous"):
        forced_periodic_orbit(sl_field, np.zeros((3, 8)), [0.5, 1.0, 0.0, 0.5])


def test_period_doubling_needs_a_multiplier_near_minus_one():
    problem = forced_periodic_orbit(_forced(), np.zeros((2, 16)), [0.5], ntst=8)

    class Point:
        u = problem.u0
        metadata = problem.metadata
        params = {"Omega": 0.5}

    with pytest.raises(ProblemSpecError, match="no Floquet multiplier near -1"):
        doubled_cycles(_forced(), Point())


def test_points_without_po_metadata_are_rejected(sl_field):
    class Point:
        u = np.zeros(4)
        metadata = {}
        params = {}

    with pytest.raises(ProblemSpecError, match="coll.mesh"):
        doubled_cycles(sl_field, Point())
