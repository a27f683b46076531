"""Tuning the rise for an exact 1:2 ratio of the first two natural frequencies."""

import pytest

from contcore.errors import ProblemSpecError
from contcore_shell.rise_tuning import frequency_ratio, tune_rise
from contcore_shell.shell_model import ShellParameters


def test_paper_rise_gives_the_reference_ratio():
    assert frequency_ratio(ShellParameters()) == pytest.approx(298.7812 / 149.2239, rel=1e-6)


def test_tuned_rise_makes_the_ratio_exactly_two():
    rise = tune_rise()
    assert 0.0405 < rise < 0.041
    assert frequency_ratio(ShellParameters(rise=rise)) == pytest.approx(2.0, abs=1e-9)


def test_tuning_works_for_other_meshes_and_ratios():
    params = ShellParameters(n_width=4, n_length=8)
    rise = tune_rise(params, ratio=2.05, bracket=(0.04, 0.07))
    assert frequency_ratio(ShellParameters(n_width=4, n_length=8, rise=rise)) == pytest.approx(2.05, abs=1e-9)


def test_bracket_without_a_crossing_is_rejected():
    with pytest.raises(ProblemSpecError, match="bracket"):
        tune_rise(ShellParameters(n_width=4, n_length=8), bracket=(0.06, 0.08))
