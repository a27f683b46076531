"""The recipes register themselves for every problem that declares its defaults (hook
``contcore_problem_defaults``); a problem package never imports contcore_recipes."""

import ast
import types
from pathlib import Path

import attrs
import pytest

import contcore
import contcore_recipes.plugin
from contcore import PluginError, Study
from contcore.plugin_manager import get_plugin_manager, problem_defaults, recipes
from contcore.registry import ProblemEntry
from contcore_model import ProblemDefaults
from contcore_oscillators.two_dof import OUTPUTS, TwoDOFParameters, two_dof

PROBLEMS = Path(__file__).resolve().parents[3] / "problems"
TEN = {"frc-po", "frc-qo", "pd-curves", "sn-curves", "cascade", "tinf", "isolas", "attractors", "frc-po-full",
       "validate"}


def _third_party_problem(name="tiny", defaults=True):
    """A problem package as a third party writes it: a problem and its defaults, nothing of the recipes."""
    mod = types.ModuleType(f"third_party_{name}")

    @contcore.hookimpl
    def contcore_register_problems():
        return [ProblemEntry(name=name, build=two_dof, parameters=attrs.asdict(TwoDOFParameters()),
                             outputs=OUTPUTS)]

    @contcore.hookimpl
    def contcore_problem_defaults():
        return [ProblemDefaults(problem=name, build=two_dof, parameters=attrs.asdict(TwoDOFParameters()),
                                omega_range=(0.7, 1.1), outputs=OUTPUTS, at=0.9884)]

    mod.contcore_register_problems = contcore_register_problems
    if defaults:
        mod.contcore_problem_defaults = contcore_problem_defaults
    return mod


def _manager(*problems):
    # the recipes' rebuilders come with their plugin; the ep toolbox rebuilds the FRC-PO's fixed points
    import contcore_ep.plugin

    return get_plugin_manager(load_entry_points=False,
                              plugins=[contcore_recipes.plugin, contcore_ep.plugin, *problems])


def test_a_problem_that_declares_defaults_gets_all_ten_recipes():
    pm = _manager(_third_party_problem())
    assert {name for problem, name in recipes(pm) if problem == "tiny"} == TEN


def test_a_problem_without_defaults_gets_no_recipe():
    pm = _manager(_third_party_problem(defaults=False))
    assert recipes(pm) == {}


def test_defaults_of_another_analyses_package_are_passed_over():
    other = types.ModuleType("other_defaults")
    other.contcore_problem_defaults = contcore.hookimpl(lambda: [types.SimpleNamespace(problem="elsewhere")])
    pm = _manager(other)
    assert list(problem_defaults(pm)) == ["elsewhere"] and recipes(pm) == {}


def test_two_declarations_for_one_problem_are_an_error():
    pm = _manager(_third_party_problem())
    pm.register(_third_party_problem(), name="second-copy")
    with pytest.raises(PluginError, match="two packages register the problem defaults 'tiny'"):
        recipes(pm)


def test_no_problem_package_imports_the_recipes():
    imported = {}
    for path in PROBLEMS.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            imported[path.relative_to(PROBLEMS)] = imported.get(path.relative_to(PROBLEMS), []) + names
    assert len(imported) > 20  # every module of the three problem packages was read
    assert {str(p): n for p, n in imported.items() if any(m.split(".")[0] == "contcore_recipes" for m in n)} == {}


@pytest.mark.slow
def test_a_third_party_problem_runs_and_resumes_a_recipe(tmp_path):
    pm = _manager(_third_party_problem())
    study = Study(tmp_path)
    assert recipes(pm)[("tiny", "frc-po")].run(study) == ["frc_po"]
    branch = study.load("frc_po")
    hb = branch.special("HB")[0]
    resumed = study.resume("frc_po", hb.label, plugins=pm, max_steps=200)
    assert set(resumed.columns) == set(branch.columns)
    # the next special point after HB1 on the FRC-PO is found again from the resumed run
    after = [p for p in branch.special_points if p.index > hb.index][0]
    again = [p for p in resumed.special_points if p.kind == after.kind][0]
    assert again.params["Omega"] == pytest.approx(after.params["Omega"], abs=1e-6)
    assert study.manifest("frc_po")["rebuild"][0]["kwargs"]["field"]["kwargs"]["problem"] == "tiny"
