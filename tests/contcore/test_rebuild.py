"""Problems rebuilt at a saved point by registered rebuilders, outputs, and extensions."""

import numpy as np
import pytest

from contcore import ProblemBuilder, ProblemSpecError, Settings, Study, continuation, hookimpl
from contcore.problem import TestResult as Result
from contcore.plugin_manager import get_plugin_manager
from contcore.rebuild import RebuildSpec
from contcore.registry import RebuilderEntry


def _fold(x0):
    """``p - x^2 = 0`` (rebuilder ``fake.fold``) with the output ``x2 = x^2``."""
    b = ProblemBuilder("fold")
    ix = b.add_unknowns("x", [x0])
    ip = b.add_unknowns("p", [x0 * x0])
    b.add_zero("f", lambda v, d: [v[1] - v[0] ** 2], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    b.add_output("x2", lambda v, d: [v[0] ** 2], ix, ["x2"])
    b.set_rebuild("fake.fold")
    return b.build()


def _with_level(problem, level):
    """A user test ``x - level`` (UZ), rebuilt by ``fake.level``."""
    b = ProblemBuilder.extend(problem)
    b.add_test("level", lambda v, d: Result(values=[v[0] - level], columns={"gap": v[0] - level}),
               problem.slices["x"], events=("UZ",), rebuild=RebuildSpec(name="fake.level", kwargs={"level": level}))
    return b.build()


class FakePlugin:
    @hookimpl
    def contcore_register_rebuilders(self):
        return [RebuilderEntry(name="fake.fold", build=lambda point, base, plugins: _fold(point.u[0])),
                RebuilderEntry(name="fake.level", build=lambda point, base, plugins, level: _with_level(base, level))]


def test_output_is_recorded_and_locates_a_user_value():
    """``uz`` on the output ``x2 = x^2 = 0.5`` along ``p = x^2``: p = 0.5 exactly there."""
    branch = continuation(_fold(1.0), ["p"], bounds={"p": (0.2, 2.0)}, uz={"x2": [0.5]},
                          settings=Settings(h0=0.1, hmax=0.2, directions=(-1,)))
    (uz,) = branch.special("UZ")
    assert uz.params["p"] == pytest.approx(0.5, abs=1e-9)
    assert np.allclose(branch.columns["x2"], branch.columns["p"], rtol=0, atol=1e-9)


def test_output_names_cannot_repeat_a_parameter():
    b = ProblemBuilder("p")
    ix = b.add_unknowns("x", [1.0])
    b.add_parameters(["p"], ix)
    with pytest.raises(ProblemSpecError, match="defined twice"):
        b.add_output("o", lambda v, d: v, ix, ["p"])


def test_rebuild_spec_refuses_what_json_cannot_hold():
    with pytest.raises(ProblemSpecError, match="JSON data"):
        RebuildSpec(name="fake.fold", kwargs={"f": np.sin})
    with pytest.raises(ProblemSpecError, match="dotted lower-case"):
        RebuildSpec(name="module:function")


def test_resume_rebuilds_the_base_and_every_extension_by_registered_name(tmp_path):
    """The resumed run has the user test (its column, its next UZ) without being passed a problem."""
    study = Study(tmp_path / "s")
    problem = _with_level(_fold(1.0), 0.8)
    assert [s.as_json() for s in problem.rebuild_specs()] == [
        {"name": "fake.fold", "kwargs": {}}, {"name": "fake.level", "kwargs": {"level": 0.8}}]
    study.run("a", problem, ["p"], bounds={"p": (0.2, 2.0)}, uz={"p": [0.9]},
              settings=Settings(h0=0.1, hmax=0.1, directions=(-1,)))
    original = study.load("a")
    assert [s.kind for s in original.special_points] == ["EP", "UZ", "UZ", "EP"]  # p = 0.9, x = 0.8
    resumed = study.resume("a", 2, plugins=get_plugin_manager(load_entry_points=False, plugins=[FakePlugin()]))
    assert set(resumed.columns) == set(original.columns)
    assert [s.kind for s in resumed.special_points] == ["EP", "UZ", "EP"]  # the start is not a new UZ
    assert resumed.special_points[1].params["p"] == pytest.approx(0.64, abs=1e-9)


def test_problem_with_an_unrebuildable_extension_saves_no_spec(tmp_path):
    b = ProblemBuilder.extend(_fold(1.0))
    b.add_test("t", lambda v, d: Result(values=[v[0]]), [0], events=("UZ",))
    assert b.build().rebuild_specs() is None
