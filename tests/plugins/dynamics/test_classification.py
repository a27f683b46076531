"""The steady-state classifier on attractors of known kind."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_dynamics.classification import classify_steady_state
from contcore_dynamics.lyapunov import map_lyapunov_spectrum
from contcore_dynamics.reference_systems import henon


def circle_rotation(n=2048, rho=np.sqrt(2.0) - 1.0):
    k = np.arange(n)
    return np.stack([np.cos(2 * np.pi * rho * k), np.sin(2 * np.pi * rho * k)], axis=1)


def henon_orbit(n=2048):
    dmap, x, out = henon(), np.array([0.1, 0.1]), []
    for _ in range(n + 100):
        x = dmap.image(x, [1.4, 0.3])
        out.append(x)
    return np.array(out[100:])


def test_constant_trajectory_is_an_equilibrium():
    states = np.ones((4, 50)) + 1e-9 * np.arange(50)
    verdict = classify_steady_state(np.ones((5, 4)), trajectory=states)
    assert verdict.kind == "equilibrium"
    assert verdict.confidence == 1.0


@pytest.mark.parametrize("multiple", [1, 2, 3, 8])
def test_repeating_section_gives_its_period_multiple(multiple):
    cycle = np.random.default_rng(multiple).standard_normal((multiple, 3))
    points = np.tile(cycle, (64 // multiple + 1, 1))[:64]
    verdict = classify_steady_state(points, exponent=-0.1)
    assert (verdict.kind, verdict.period_multiple) == ("periodic", multiple)
    assert verdict.confidence == 1.0


def test_rotation_on_a_circle_with_zero_exponent_is_quasi_periodic():
    verdict = classify_steady_state(circle_rotation(), exponent=1e-5, exponent_tol=1e-4)
    assert verdict.kind == "quasi-periodic"
    assert verdict.confidence == 1.0


def test_henon_attractor_with_its_exponent_is_chaotic():
    estimate = map_lyapunov_spectrum(henon(), [0.1, 0.1], [1.4, 0.3], n_iterations=2000)
    verdict = classify_steady_state(henon_orbit(), exponent=estimate)
    assert verdict.kind == "chaotic"
    assert verdict.confidence == 1.0
    assert [e.test for e in verdict.evidence] == [
        "return distance", "maximum Lyapunov exponent", "peak power fraction"]


def test_conflicting_evidence_lowers_the_confidence():
    verdict = classify_steady_state(circle_rotation(), exponent=0.5)
    assert verdict.kind == "chaotic"  # a tie goes to the exponent
    assert verdict.confidence == pytest.approx(2 / 3)


def test_too_few_points_are_rejected():
    with pytest.raises(ProblemSpecError, match="section"):
        classify_steady_state(np.ones((2, 2)))


def test_spectral_test_abstains_on_a_short_sequence():
    verdict = classify_steady_state(henon_orbit(n=100), exponent=0.4)
    spectral = next(e for e in verdict.evidence if e.test == "peak power fraction")
    assert spectral.supports == "inconclusive"
    assert verdict.kind == "chaotic" and verdict.confidence == 1.0
