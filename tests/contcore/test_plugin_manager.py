import types

import pytest

import contcore
from contcore import PluginError, hookspecs
from contcore.plugin_manager import executors, get_plugin_manager, problem, problems, rebuilders, recipes, toolboxes
from contcore.registry import ExecutorEntry, ProblemEntry, RebuilderEntry, RecipeEntry, ToolboxEntry


def _fake_plugin(name="fake", module="fake"):
    """A plugin module implementing every hook of contcore/hookspecs.py."""
    mod = types.ModuleType(f"{module}_{name}")

    @contcore.hookimpl
    def contcore_register_toolboxes():
        return [ToolboxEntry(name=f"{name}-tb", description="fake toolbox")]

    @contcore.hookimpl
    def contcore_register_problems():
        return [ProblemEntry(name=f"{name}-problem", build=lambda **kw: kw, parameters={"a": 1})]

    @contcore.hookimpl
    def contcore_register_recipes():
        return [RecipeEntry(problem=f"{name}-problem", name="frc", run=lambda study, **kw: [])]

    @contcore.hookimpl
    def contcore_register_executors():
        return [ExecutorEntry(name=f"{name}-exec", make=lambda workers: None)]

    @contcore.hookimpl
    def contcore_register_rebuilders():
        return [RebuilderEntry(name=f"{name}.orbit", build=lambda point, base, plugins: None)]

    @contcore.hookimpl
    def contcore_branch_switch(point, rebuild, active, run_active, plugins, options):
        return None

    for fn in (contcore_register_toolboxes, contcore_register_problems, contcore_register_recipes,
               contcore_register_executors, contcore_register_rebuilders, contcore_branch_switch):
        setattr(mod, fn.__name__, fn)
    return mod


def test_fake_plugin_implements_every_hook():
    specs = {n for n in dir(hookspecs) if n.startswith("contcore_")}
    assert specs <= set(dir(_fake_plugin()))


def test_fresh_manager_collects_registrations():
    pm = get_plugin_manager(load_entry_points=False, plugins=[_fake_plugin()])
    assert list(problems(pm)) == ["fake-problem"]
    assert list(recipes(pm)) == [("fake-problem", "frc")]
    assert list(toolboxes(pm)) == ["fake-tb"]
    assert list(executors(pm)) == ["fake-exec"]
    assert list(rebuilders(pm)) == ["fake.orbit"]
    assert pm.hook.contcore_branch_switch(point=None, rebuild=None, active=(), run_active=(), plugins=pm,
                                          options={}) is None


def test_duplicate_problem_names_are_an_error():
    pm = get_plugin_manager(load_entry_points=False, plugins=[_fake_plugin(), _fake_plugin(module="other")])
    with pytest.raises(PluginError, match="two packages register the problem"):
        problems(pm)


def test_duplicate_rebuilder_names_are_an_error():
    pm = get_plugin_manager(load_entry_points=False, plugins=[_fake_plugin(), _fake_plugin(module="other")])
    with pytest.raises(PluginError, match="two packages register the rebuilder 'fake.orbit'"):
        rebuilders(pm)


def test_unknown_problem_lists_known_ones():
    pm = get_plugin_manager(load_entry_points=False, plugins=[_fake_plugin()])
    with pytest.raises(PluginError, match="fake-problem"):
        problem(pm, "nope")


def test_managers_are_independent():
    a = get_plugin_manager(load_entry_points=False, plugins=[_fake_plugin("a")])
    b = get_plugin_manager(load_entry_points=False)
    assert problems(b) == {} and list(problems(a)) == ["a-problem"]


def _with_broken_entry_point(monkeypatch):
    from importlib import metadata

    import contcore.plugin_manager as manager

    real = metadata.entry_points(group="contcore")
    broken = metadata.EntryPoint(name="broken", value="contcore_no_such_package.plugin", group="contcore")
    monkeypatch.setattr(manager.metadata, "entry_points", lambda group: [*real, broken])


def test_a_broken_plugin_is_skipped_and_named(monkeypatch):
    from contcore.plugin_manager import skipped_plugins

    _with_broken_entry_point(monkeypatch)
    pm = get_plugin_manager()
    assert "two-dof" in problems(pm)
    (name, reason), = skipped_plugins(pm)
    assert name == "broken" and "contcore_no_such_package" in reason and "ModuleNotFoundError" in reason


def test_the_command_line_reports_a_broken_plugin_once_and_works(monkeypatch, capsys):
    from contcore.cli import main

    _with_broken_entry_point(monkeypatch)
    assert main(["list"]) == 0
    captured = capsys.readouterr()
    assert captured.err.count("plugin 'broken' skipped") == 1 and "two-dof" in captured.out
