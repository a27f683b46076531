"""Attractor sweeps: known period doublings, coexisting attractors, shooting references."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_dynamics.attractor_diagram import attractor_diagram, count_distinct
from contcore_dynamics.observables import Observable
from contcore_dynamics.ode_integration import integrate
from contcore_dynamics.reference_systems import duffing, rossler
from contcore_dynamics.shooting import OdeShooting, shoot

DUFFING_P = [0.1, 1.0, 1.0, 1.0, 0.3]  # c, k, alpha, Omega, F


def duffing_sweep(n_transient=80, **kwargs):
    # transients decay like exp(-c t / 2): 80 periods leave ~1e-7 of them
    return attractor_diagram(duffing(), DUFFING_P, "Omega", [1.3, 1.6, 1.9], [[0.0, 0.0]],
                             Observable.component(0, 2), n_transient=n_transient, n_record=3,
                             max_step=0.5, rtol=1e-8, atol=1e-10, **kwargs)


def test_rossler_maxima_show_the_period_doubling_cascade():
    diagram = attractor_diagram(rossler(), [0.2, 0.2, 2.5], "c", [2.5, 3.5, 4.0], [[1.0, 1.0, 0.0]],
                                Observable.component(0, 3), n_transient=200, n_record=100,
                                follow=False, rtol=1e-8, atol=1e-10)
    assert [s.n_distinct for b in diagram.branches for s in b.samples] == [1, 2, 4]


def _orbit_maximum(p, u):
    field = duffing()
    period = 2 * np.pi / p[3]
    t = np.linspace(0.0, period, 4001)
    return np.max(integrate(field, u, p, (0.0, period), t_eval=t).state[0])


def test_sweeps_up_and_down_follow_coexisting_orbits_that_shooting_confirms():
    diagram = duffing_sweep()
    up, down = (next(b for b in diagram.branches if b.direction == d) for d in ("up", "down"))
    high = next(s for s in up.samples if s.value == 1.6)
    low = next(s for s in down.samples if s.value == 1.6)
    assert high.points.max() > 1.0 > 0.5 > low.points.max()
    p = np.array(DUFFING_P)
    p[3] = 1.6
    for sample in (high, low):
        # the chain ends at forcing phase 0, so its final state starts the shooting
        orbit = shoot(OdeShooting(field=duffing(), p=p, amplitude_parameter="F"),
                      sample.final_state, 1.6, 0.3)
        assert orbit.stable
        np.testing.assert_allclose(sample.points, _orbit_maximum(p, orbit.u), atol=1e-6)


def test_independent_runs_restart_every_value_from_the_initial_state():
    diagram = duffing_sweep(n_transient=5, follow=False)
    assert len(diagram.branches) == 3
    assert all(np.array_equal(b.start, [0.0, 0.0]) and b.direction == "none" for b in diagram.branches)
    x, y = diagram.scatter()
    assert x.shape == y.shape and set(x) == {1.3, 1.6, 1.9}


def test_count_distinct_separates_clusters():
    assert count_distinct(np.array([1.0, 1.0 + 1e-9, 2.0, 2.0, 3.0]), 1e-6) == 3
    assert count_distinct(np.zeros(0), 1e-6) == 0


def test_fractional_periods_of_a_forced_field_are_rejected():
    with pytest.raises(ProblemSpecError, match="whole numbers"):
        attractor_diagram(duffing(), DUFFING_P, "Omega", [1.3], [[0.0, 0.0]],
                          Observable.component(0, 2), n_transient=10.5, n_record=3)
