"""Stroboscopic references and curve distances (``contcore_dynamics.torus_reference``)."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_dynamics.implicit_schemes import generalized_alpha
from contcore_dynamics.structural_integration import NewtonSettings, integrate_mechanical
from contcore_dynamics.torus_reference import curve_distance, output_plane, stroboscopic_march
from contcore_model.mechanical_system import HarmonicForcing, MechanicalSystem, PolynomialTensor


def _circle(radius, count, start=0.0, stop=2 * np.pi):
    angle = np.linspace(start, stop, count, endpoint=False)
    return radius * np.stack([np.cos(angle), np.sin(angle)])


def test_points_off_a_circle_are_at_their_radial_distance():
    d = curve_distance(_circle(1.0, 2000), _circle(1.01, 37, start=0.1))
    sag = 1.0 - np.cos(np.pi / 2000)  # the inscribed polyline lies inside the circle by at most this
    assert 0.01 <= d.off_curve <= 0.01 + sag
    assert d.diameter == pytest.approx(2.0, rel=1e-6)


def test_points_on_half_the_curve_leave_the_other_half_uncovered():
    d = curve_distance(_circle(1.0, 400), _circle(1.0, 200, stop=np.pi))
    assert d.off_curve < 1e-4
    # (0, -1) is the curve point farthest from the upper half: sqrt(2) from (+-1, 0)
    assert d.uncovered == pytest.approx(np.sqrt(2.0), rel=1e-4)
    assert d.relative == pytest.approx(np.sqrt(2.0) / 2.0, rel=1e-4)


def test_bad_curve_shapes_are_named():
    with pytest.raises(ProblemSpecError, match="`curve`"):
        curve_distance(np.zeros((2, 2)), np.zeros((2, 5)))


def test_stroboscopic_states_match_contcore_dynamics_run():
    M, K = np.diag([1.0, 2.0]), np.array([[3.0, -1.0], [-1.0, 2.0]])
    cubic = PolynomialTensor(n=2, rows=[0], cols=[[1, 1, 1]], values=[0.5])
    system = MechanicalSystem(M=M, C=0.02 * M + 0.01 * K, K=K, nonlinearity=(cubic,),
                              forcing=HarmonicForcing(amplitude_cos=np.array([1.0, 0.5])), eps=0.4,
                              outputs={"x1": 0, "x2": 1})
    z0 = np.array([0.1, -0.2, 0.0, 0.3])
    strob = stroboscopic_march(system, z0, 1.2, 6, steps_per_period=40, tol=1e-13)
    reference = integrate_mechanical(system, z0[:2], z0[2:], Omega=1.2, n_periods=6, steps_per_period=40,
                                     scheme=generalized_alpha(0.9), save_every=40,
                                     newton=NewtonSettings(tol=1e-13))
    np.testing.assert_allclose(strob, reference.state, rtol=0, atol=1e-11)
    plane = output_plane(system, strob, ("x1", "x2"), 1.2)
    np.testing.assert_allclose(plane, np.concatenate([strob[:2], strob[2:] / 1.2]), rtol=0, atol=0)
