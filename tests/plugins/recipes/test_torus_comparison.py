"""Predicted torus sections against generalized-alpha runs of the full model (two-dof, O(3))."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_recipes.torus_comparison import (
    cycle_state_samples, full_run, section_curve, section_distances, torus_surface,
)

OUTPUTS = ("x1", "x2")


def test_section_distances_of_a_circle_and_offset_points():
    theta = np.linspace(0.0, 2 * np.pi, 400, endpoint=False)
    circle = np.stack([np.cos(theta), np.sin(theta)])
    on = section_distances(circle, circle[:, ::7])
    assert on["diameter"] == pytest.approx(2.0, rel=1e-4)
    assert on["off_curve"] < 1e-12
    outside = section_distances(circle, 1.1 * circle[:, :1])  # one point 0.1 off, the rest uncovered
    assert outside["off_curve"] == pytest.approx(0.05, rel=1e-3)
    assert outside["hausdorff"] == pytest.approx(2.1 / 2.0, rel=1e-3)  # from (-1, 0) to (1.1, 0)


def test_torus_grid_at_phase_zero_is_the_section_curve(qo_study, rom3):
    """Two paths to the section (``rom.torus`` on the grid, ``rom.poincare_points``) agree."""
    states, omega, eps, period = cycle_state_samples(rom3, qo_study.load("frc_qo"), 30, 64)
    curve, z0 = section_curve(rom3, states, omega, eps, OUTPUTS)
    surface = torus_surface(rom3, states, omega, eps, period, OUTPUTS, n_phase=8)
    assert surface.shape == (4, 64, 8) and z0.shape == (4,)
    assert np.max(np.abs(surface[:, :, 0] - curve)) < 1e-12 * np.max(np.abs(curve)) + 1e-15


def test_full_run_from_a_stable_torus_stays_near_its_section(qo_study, rom3):
    """The 4-D SSM is the two-dof phase space: only the O(3) truncation separates the two
    (test_validation measures 5.4 % of the response size with DOP853); 200 generalized-alpha
    steps per period add O(h^2)."""
    states, omega, eps, _ = cycle_state_samples(rom3, qo_study.load("frc_qo"), 30, 2000)
    curve, z0 = section_curve(rom3, states, omega, eps, OUTPUTS)
    run = full_run(rom3.system, z0, omega, eps, 10, OUTPUTS, steps_per_period=200, save_per_period=5)
    assert run.trajectory.shape == (4, 51) and run.returns.shape == (4, 11)
    assert np.allclose(run.returns[:, 0], curve[:, 0])
    # measured 0.035 of the curve's diameter after 10 periods
    assert section_distances(curve, run.returns)["off_curve"] < 0.07


def test_full_run_refuses_a_save_count_that_does_not_divide_the_steps(qo_study, rom3):
    with pytest.raises(ProblemSpecError, match="save_per_period"):
        full_run(rom3.system, np.zeros(4), 1.0, 0.01, 1, OUTPUTS, steps_per_period=500, save_per_period=7)
