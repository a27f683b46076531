"""First turn of a closed branch recognised in its columns; stroboscopic section distances."""

import numpy as np
import pytest

from contcore.branch import Branch
from contcore.errors import ProblemSpecError
from contcore_recipes.isola_loops import first_turn, truncated
from contcore_recipes.sections import section_distance


def _loop_branch(turns: float, n_per_turn: int = 40, directions=None) -> Branch:
    """An ellipse in (Omega, T) with a size column, traversed ``turns`` times from angle 0."""
    s = np.linspace(0.0, 2 * np.pi * turns, int(n_per_turn * turns) + 1)
    columns = {"Omega": 39.47 + 1e-3 * np.cos(s), "T": 400.0 + 40.0 * np.sin(s),
               "ptp.a": 0.03 + 0.002 * np.cos(s), "ptp.b": 0.05 + 0.0 * s,
               "direction": np.ones(s.size, int) if directions is None else directions(s)}
    return Branch(name="loop", problem="test", active=("Omega", "T"), columns=columns,
                  solutions=tuple(np.array([x]) for x in s), special_points=(), status="ok", message="")


def test_first_turn_of_a_twice_traversed_loop_ends_one_period_later():
    branch = _loop_branch(2.0)
    stop, gap = first_turn(branch)
    # 40 points per turn: the segment 39 -> 40 ends on the start (angle 2 pi)
    assert stop == 40
    assert gap < 1e-9
    assert truncated(branch, stop).n_points == 41


def test_an_open_arc_has_no_first_turn():
    stop, gap = first_turn(_loop_branch(0.8))
    assert stop is None and gap > 0.1


def test_runs_in_both_directions_are_refused():
    with pytest.raises(ProblemSpecError, match="both ways"):
        first_turn(_loop_branch(1.5, directions=lambda s: np.where(s < 3.0, -1, 1)))


def test_section_distance_is_relative_to_the_reference_diameter():
    t = np.linspace(0.0, 2 * np.pi, 4000, endpoint=False)
    circle = np.vstack([np.cos(t), np.sin(t)])  # diameter 2
    points = 1.1 * circle[:, ::400]  # 0.1 outside the circle
    assert section_distance(points, circle) == pytest.approx(np.full(points.shape[1], 0.05), abs=1e-6)
    with pytest.raises(ProblemSpecError, match="one dim"):
        section_distance(np.zeros((3, 2)), circle)
