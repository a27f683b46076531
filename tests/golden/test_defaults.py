"""Every recipe of every problem runs with its defaults (issue 20): ``contcore run PROBLEM RECIPE``
with no ``--set`` for the two-dof system and the beam; for the shell, whose defaults take
hours, every recipe's defaults resolve and validate against its option schema, and every
recipe with a step-count option starts from its defaults with only the step counts cut."""

import pytest

from contcore.cli import main
from contcore.plugin_manager import get_plugin_manager, problem_defaults, recipes
from contcore.study import Study
from contcore_recipes.options import recipe_options

RECIPES = ("frc-po", "frc-qo", "pd-curves", "sn-curves", "cascade", "tinf", "isolas", "attractors", "frc-po-full",
           "validate")

#: The shell's step-count options, cut to the first steps (everything else at its default).
SHELL_STEPS = {"qo_steps": "2", "steps": "2", "full_steps": "1"}


def _finished(folder) -> None:
    study = Study(folder)
    assert study.runs, "the recipe wrote no run"
    for name in study.runs:
        branch = study.load(name)
        assert branch.status in ("ok", "stopped") and branch.n_points >= 2, (name, branch.status, branch.message)


@pytest.fixture(scope="module")
def pm():
    return get_plugin_manager()


def test_every_problem_declares_defaults_for_the_recipes(pm):
    assert set(problem_defaults(pm)) == {"two-dof", "beam", "shell"}


@pytest.mark.parametrize("recipe", RECIPES)
def test_the_shells_defaults_resolve_against_the_option_schema(pm, recipe):
    defaults = problem_defaults(pm)["shell"]
    options = recipe_options(recipe, defaults.parameters, defaults.order, defaults.omega_range,
                             ntst=40 if recipe == "frc-po-full" else None)
    declared = [o for o in options if o.default is not None]
    assert declared and all(o.convert(o.default) == o.default for o in declared), recipe
    recipes(pm)[("shell", recipe)].check({})  # raises ProblemSpecError if a default is refused
    lo, hi = defaults.omega_range
    assert all(lo <= w <= hi for w in defaults.at)  # isolas simulates inside the window


@pytest.mark.slow
@pytest.mark.parametrize("problem, recipe", [(p, r) for p in ("two-dof", "beam") for r in RECIPES])
def test_the_recipe_runs_with_its_defaults_from_the_command_line(problem, recipe, tmp_path):
    folder = tmp_path / "study"
    assert main(["run", problem, recipe, "--out", str(folder)]) == 0
    _finished(folder)


def _cut_steps_command(recipe, folder) -> list:
    """``contcore run shell RECIPE`` with every step-count option the recipe declares cut."""
    entry = recipes(get_plugin_manager())[("shell", recipe)]
    # an option's line of the help is "  name: ..." ("steps:" alone would match "qo_steps:")
    cut = [f"{k}={v}" for k, v in SHELL_STEPS.items() if f"\n  {k}:" in entry.help]
    assert cut, f"shell {recipe} has no step-count option"
    args = ["run", "shell", recipe, "--out", str(folder)]
    for item in cut:
        args += ["--set", item]
    return args


@pytest.mark.slow
@pytest.mark.parametrize("recipe", [r for r in RECIPES if r not in ("frc-po", "attractors", "cascade")])
def test_the_shell_recipe_starts_from_its_defaults_with_its_step_counts_cut(recipe, tmp_path):
    folder = tmp_path / "study"
    assert main(_cut_steps_command(recipe, folder)) == 0
    _finished(folder)


@pytest.mark.slow
def test_the_shell_cascade_with_its_steps_cut_names_the_missing_pd_point(tmp_path, capsys):
    # two FRC-QO steps from HB1 reach none of its PD points: the cascade has nothing to double
    # and says so by name (exit 2) after the FRC-PO and FRC-QO ran from their defaults
    folder = tmp_path / "study"
    assert main(_cut_steps_command("cascade", folder)) == 2
    assert "the FRC-QO has no PD point" in capsys.readouterr().err
    assert {"frc_po", "frc_qo"} <= set(Study(folder).runs)
