"""Recipe options: declared types and ranges, checked before any work."""

import pytest

from contcore import Study
from contcore.errors import ProblemSpecError
from contcore_oscillators.two_dof import two_dof
from contcore_recipes.options import RECIPES, Option, check_settings, describe, recipe_options
from contcore_model import ProblemDefaults
from contcore_recipes.registry import recipe_entries

DEFAULTS = ProblemDefaults(problem="two-dof", build=two_dof, parameters={"eps": 0.01, "n": 5},
                           omega_range=(0.7, 1.1), outputs=("x1",))


def test_every_registered_recipe_declares_its_options():
    assert {e.name for e in recipe_entries(DEFAULTS)} == set(RECIPES)


@pytest.mark.parametrize("kind, text, value", [
    ("int", "7", 7), ("float", "0.5", 0.5), ("range", "0.7:1.1", (0.7, 1.1)), ("floats", "1:2:3", (1.0, 2.0, 3.0)),
    ("ints", "4:7", (4, 7)), ("bool", "True", True)])
def test_command_line_texts_convert_to_the_declared_type(kind, text, value):
    assert Option(name="a", kind=kind).convert(text) == value


@pytest.mark.parametrize("kind, value", [
    ("int", 1.5), ("int", True), ("int", "1e3"), ("float", float("nan")), ("float", "inf"), ("range", (1.0,)),
    ("range", (2.0, 1.0)), ("floats", ()), ("ints", (1, 2.5)), ("bool", "yes")])
def test_python_values_of_the_wrong_type_are_refused(kind, value):
    with pytest.raises(ProblemSpecError, match="is not allowed"):
        Option(name="a", kind=kind).convert(value)


def test_integral_floats_pass_as_integers():
    assert Option(name="order", kind="int", minimum=1).convert(5.0) == 5


def test_problem_parameters_are_typed_by_their_defaults():
    options = recipe_options("frc-po", DEFAULTS.parameters, 3, (0.7, 1.1))
    assert check_settings(options, {"eps": "0.02", "n": "7"}, "t") == {"eps": 0.02, "n": 7}
    with pytest.raises(ProblemSpecError, match="`n` = '7.5'"):
        check_settings(options, {"n": "7.5"}, "t")


def test_a_window_check_uses_the_given_window():
    options = recipe_options("isolas", {}, 3, (0.7, 1.1))
    assert check_settings(options, {"at": "1.2", "Omega": "1.0:1.3"}, "t")["at"] == (1.2,)
    with pytest.raises(ProblemSpecError, match="outside Omega = 0.7:1.1"):
        check_settings(options, {"at": "1.2"}, "t")


def test_the_api_is_checked_before_any_work(tmp_path):
    entry = {e.name: e for e in recipe_entries(DEFAULTS)}["frc-po"]
    study = Study(tmp_path / "s")
    with pytest.raises(ProblemSpecError, match="`order` = 1.5"):
        entry.run(study, order=1.5)
    assert study.runs == []


def test_help_lists_parameters_with_defaults_and_options_with_ranges():
    text = describe(recipe_options("cascade", DEFAULTS.parameters, 3, (0.7, 1.1)))
    assert "eps = 0.01" in text and "n = 5" in text
    assert "depth: number of period doublings (an integer in [1, 8]; default 2)" in text
