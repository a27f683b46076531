"""The torus amplitude outputs of ROM cycles (plugins/contcore_recipes/outputs.py)."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_po import periodic_orbit
from contcore_recipes.outputs import add_torus_outputs


def _cycle_problem(rom, radius):
    t = np.linspace(0.0, 200.0, 60)
    states = radius * np.stack([np.cos(2 * np.pi * t / 200.0), np.sin(2 * np.pi * t / 200.0), np.zeros_like(t),
                                np.zeros_like(t)])
    return add_torus_outputs(periodic_orbit(rom.cartesian, t, states, [0.99, 0.01], ntst=10),
                             rom, omega_range=(0.7, 1.1))


def test_torus_outputs_refuse_a_cycle_that_collapsed_onto_a_fixed_point(rom3):
    """Past HB2 the cycles shrink to a point and ``T`` slides (issue 20: 1.3, 0.29, then <= 0,
    where the spline gave 'times must be strictly increasing'): a named error instead."""
    problem = _cycle_problem(rom3, 0.1)
    u = problem.u0.copy()
    assert all(np.isfinite(list(problem.output_values(u).values())))
    u[problem.slices["po.T"]] = 0.0
    with pytest.raises(ProblemSpecError, match="degenerate.*collapse test"):
        problem.output_values(u)
    with pytest.raises(ProblemSpecError, match="degenerate.*size 0"):
        problem.output_values(_cycle_problem(rom3, 0.0).u0)
