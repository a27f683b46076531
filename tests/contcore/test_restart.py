"""The restart idiom of the kernel: Study.continue_from dispatches through contcore_branch_switch,
and without a switch continues the run's own problem, rebuilt by the registered rebuilders."""

import numpy as np
import pytest

from contcore import ProblemBuilder, ProblemSpecError, Settings, Study, hookimpl
from contcore.plugin_manager import get_plugin_manager
from contcore.registry import RebuilderEntry
from contcore.restart import BranchSwitch


def _circle(x0, y0, r=1.0):
    """``x^2 + y^2 = r^2`` with the parameter ``y`` (rebuilder ``fake.circle``)."""
    b = ProblemBuilder("circle")
    ix = b.add_unknowns("x", [x0])
    iy = b.add_unknowns("y", [y0])
    ir = b.add_unknowns("r", [r])
    b.add_zero("f", lambda v, d: [v[0] ** 2 + v[1] ** 2 - v[2] ** 2], np.r_[ix, iy, ir], dim=1)
    b.add_parameters(["y", "r"], np.r_[iy, ir])
    b.set_rebuild("fake.circle")
    return b.build()


def _line(x0):
    """``y = 2`` crossing the circle problem's unknowns: the 'other branch' of the fake switch."""
    b = ProblemBuilder("line")
    ix = b.add_unknowns("x", [x0])
    iy = b.add_unknowns("y", [2.0])
    b.add_zero("f", lambda v, d: [v[1] - 2.0], np.r_[ix, iy], dim=1)
    b.add_parameters(["x"], ix)
    return b.build()


class Fake:
    def __init__(self):
        self.asked = []

    @hookimpl
    def contcore_register_rebuilders(self):
        return [RebuilderEntry(name="fake.circle", build=lambda point, base, plugins: _circle(*point.u))]

    @hookimpl
    def contcore_branch_switch(self, point, rebuild, active, run_active, plugins, options):
        self.asked.append((point.kind, tuple(active), tuple(run_active), rebuild[0].name))
        if point.kind != "UZ" or tuple(active) != ("x",):
            return None
        return BranchSwitch(problem=_line(point.u[0]), active=("x",), directions=(1,), kind="a line")


@pytest.fixture(scope="module")
def circle(tmp_path_factory):
    fake = Fake()
    study = Study(tmp_path_factory.mktemp("restart") / "s")
    study.run("circle", _circle(1.7, -1.0, 2.0), ["y"], uz={"y": [1.0]}, bounds={"y": (-1.5, 1.9)},
              settings=Settings(h0=0.1, hmax=0.2, directions=(1,)))
    return study, get_plugin_manager(load_entry_points=False, plugins=[fake]), fake


def test_a_plain_continuation_from_a_label_frees_other_parameters(circle):
    """From the UZ at y = 1 on x^2 + y^2 = 4 (x = sqrt 3) with ``r`` free instead: x = sqrt(r^2 - 1)."""
    study, pm, fake = circle
    (uz,) = study.load("circle").special("UZ")
    fake.asked.clear()
    new = study.continue_from("circle", uz.label, active=["r"], bounds={"r": (1.5, 3.0)}, plugins=pm,
                              directions=(1, -1))
    assert fake.asked == [("UZ", ("r",), ("y",), "fake.circle")]  # asked first, declined
    assert new.name == f"circle-from{uz.label}" and new.parent == ("circle", uz.label)
    x, r = np.array([u[0] for u in new.solutions]), new.columns["r"]
    assert np.max(np.abs(x - np.sqrt(r ** 2 - 1.0))) < 1e-9
    assert min(r) == pytest.approx(1.5) and max(r) == pytest.approx(3.0)  # both directions
    assert study.graph.edges["circle", new.name]["kind"] == "UZ"


def test_a_plugin_switch_starts_its_branch(circle):
    study, pm, fake = circle
    (uz,) = study.load("circle").special("UZ")
    new = study.continue_from("circle", uz.label, name="line", active=["x"], bounds={"x": (0.0, 3.0)},
                              plugins=pm)
    assert new.problem == "line" and new.active == ("x",) and {u[1] for u in new.solutions} == {2.0}
    assert new.columns["x"][-1] == pytest.approx(3.0) and new.parent == ("circle", uz.label)


def test_options_no_plugin_uses_are_refused(circle):
    study, pm, _ = circle
    with pytest.raises(ProblemSpecError, match="no installed plugin switches branches at label 1 .EP."):
        study.continue_from("circle", 1, options={"amplitude": 0.1}, plugins=pm)


def test_a_switch_that_is_not_a_branch_switch_is_named(circle):
    study, _, _ = circle

    class Wrong:
        @hookimpl
        def contcore_branch_switch(self, point):
            return "cycles"

    pm = get_plugin_manager(load_entry_points=False, plugins=[Wrong()])
    with pytest.raises(ProblemSpecError, match="returned str, not a contcore.restart.BranchSwitch"):
        study.continue_from("circle", 1, plugins=pm)


def test_unknown_settings_are_refused(circle):
    study, pm, _ = circle
    with pytest.raises(ProblemSpecError, match=r"unknown setting\(s\) \['hmaxx'\]"):
        study.continue_from("circle", 1, hmaxx=0.1, plugins=pm)


@pytest.mark.parametrize("how", ["continue_from", "resume"])
def test_the_start_of_a_backward_run_continues_backward(tmp_path, how):
    """A run in direction -1 only saves its start with the forward tangent: continued (or resumed)
    from that label it goes the way the run went, to the same end (y = -1.5 on x^2 + y^2 = 4)."""
    pm = get_plugin_manager(load_entry_points=False, plugins=[Fake()])
    study = Study(tmp_path / "s")
    run = study.run("down", _circle(np.sqrt(4 - 1.5 ** 2), 1.5, 2.0), ["y"], bounds={"y": (-1.5, 1.9)},
                    settings=Settings(h0=0.1, hmax=0.2, directions=(-1,)))
    start, end = run.special_points
    assert start.params["y"] == 1.5 and end.params["y"] == pytest.approx(-1.5)
    if how == "resume":
        new = study.resume("down", start.label, plugins=pm)
    else:
        new = study.continue_from("down", start.label, switch=False, plugins=pm)
    assert new.n_points == run.n_points
    np.testing.assert_allclose(new.columns["y"], run.columns["y"], atol=1e-12)


@pytest.mark.parametrize("direction", [1, -1])
def test_a_start_outside_its_bound_by_rounding_is_on_it(direction):
    """A run's end located on a bound lies within the event tolerance of it, possibly outside
    (T = 220.00000000000003 on T <= 220, Omega = 39.19999999993646 on Omega >= 39.2); resumed from
    there, it leaves the window at once (+1) or runs inside it with no second EP at its start (-1)."""
    from contcore import continuation

    y0 = 1.9 + 0.5e-9 * 1.9  # outside by half the event tolerance (1e-9, relative)
    run = continuation(_circle(np.sqrt(4 - y0 ** 2), y0, 2.0), ["y"], bounds={"y": (-1.5, 1.9)},
                       settings=Settings(h0=0.1, hmax=0.2, directions=(direction,)))
    kinds = [p.kind for p in run.special_points]
    if direction == 1:
        assert run.n_points == 1 and run.ends == ("bound",) and "leaves the parameter bounds" in run.message
    else:
        assert kinds == ["EP", "EP"] and run.special_points[-1].params["y"] == pytest.approx(-1.5)
