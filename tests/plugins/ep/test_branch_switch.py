"""contcore_ep's branch switches through Study.continue_from (hook contcore_branch_switch), each
new branch checked against a closed form: BP -> the crossing branch, SN -> the fold curve,
HB -> the Hopf curve.  The fields carry rebuild specifications, so one call does it all."""

import attrs
import numpy as np
import pytest

from contcore import ProblemSpecError, Settings, Study, hookimpl
from contcore.plugin_manager import get_plugin_manager
from contcore.rebuild import RebuildSpec
from contcore.registry import RebuilderEntry
from contcore_ep import equilibrium_problem
from contcore_model import VectorField
from tests.plugins.ep.models import TRANSCRITICAL, brusselator


def _cusp():
    """``x' = a + b x - x^3``: folds on ``4 b^3 = 27 a^2``."""
    return VectorField(dim=1, parameters=("a", "b"), f=lambda x, p: np.array([p[0] + p[1] * x[0] - x[0] ** 3]),
                       dfdx=lambda x, p: np.array([[p[1] - 3 * x[0] ** 2]]), name="cusp")


MODELS = {"transcritical": lambda: TRANSCRITICAL, "cusp": _cusp, "brusselator": brusselator}


def _model(name):
    return attrs.evolve(MODELS[name](), rebuild=RebuildSpec(name="tests.model", kwargs={"which": name}))


class Models:
    @hookimpl
    def contcore_register_rebuilders(self):
        return [RebuilderEntry(name="tests.model", build=lambda point, base, plugins, which: _model(which))]


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    return Study(tmp_path_factory.mktemp("switch") / "s"), get_plugin_manager(plugins=[Models()])


def test_bp_continues_on_the_crossing_branch(study):
    """x' = p x - x^2: from the BP at p = 0 of x = 0 onto x = p; its tangent is the other one."""
    study, pm = study
    first = study.run("zero", equilibrium_problem(_model("transcritical"), [0.0], [-0.5]), ["p"],
                      bounds={"p": (-0.5, 0.5)}, settings=Settings(h0=0.1, hmax=0.2, directions=(1,)))
    (bp,) = first.special("BP")
    other = study.continue_from("zero", bp.label, plugins=pm)
    x, p = np.array([u[0] for u in other.solutions]), other.columns["p"]
    assert other.name == f"zero-bp{bp.label}" and other.status == "ok"
    assert np.max(np.abs(x - p)) < 1e-10 and min(p) == pytest.approx(-0.5) and max(p) == pytest.approx(0.5)
    # tangents over (x, p, p_active): the old branch's is (0, 1, 1) / sqrt 2, the new one's (1, 1, 1) / sqrt 3
    t_new = other.special_points[0].tangent
    assert abs(bp.tangent[0]) < 1e-9 and np.allclose(np.abs(t_new), 1 / np.sqrt(3), atol=1e-6)
    assert study.graph.edges["zero", other.name]["kind"] == "BP"


def test_sn_with_two_parameters_continues_the_fold_curve(study):
    study, pm = study
    run = study.run("cusp", equilibrium_problem(_model("cusp"), [1.5], [1.875, 1.0]), ["a"],
                    bounds={"a": (-1.0, 2.0)}, settings=Settings(h0=0.1, hmax=0.2, directions=(-1,)))
    sn = run.special("SN")[0]
    curve = study.continue_from("cusp", sn.label, active=("a", "b"), bounds={"b": (0.3, 2.0)}, plugins=pm,
                                directions=(1, -1), max_steps=40)
    a, b = curve.columns["a"], curve.columns["b"]
    assert curve.active == ("a", "b") and np.ptp(b) > 1.0
    assert np.max(np.abs(4 * b ** 3 - 27 * a ** 2)) < 1e-8


def test_hb_with_two_parameters_continues_the_hopf_curve(study):
    """Brusselator: Hopf points on B = 1 + A^2 with frequency A."""
    study, pm = study
    run = study.run("bru", equilibrium_problem(_model("brusselator"), [1.0, 1.5], [1.0, 1.5]), ["B"],
                    bounds={"B": (1.5, 2.5)}, settings=Settings(h0=0.1, hmax=0.2, directions=(1,)))
    (hb,) = run.special("HB")
    curve = study.continue_from("bru", hb.label, active=("A", "B"), bounds={"A": (0.5, 1.5)}, plugins=pm,
                                directions=(1, -1), max_steps=30)
    A, B = curve.columns["A"], curve.columns["B"]
    assert np.ptp(A) > 0.5 and np.max(np.abs(B - 1 - A ** 2)) < 1e-9
    assert np.max(np.abs(curve.columns["omega"] - A)) < 1e-8


def test_an_unknown_switch_option_is_refused_by_name(study):
    study, pm = study
    run = study.run("zero2", equilibrium_problem(_model("transcritical"), [0.0], [-0.5]), ["p"],
                    bounds={"p": (-0.5, 0.5)}, settings=Settings(h0=0.1, hmax=0.2, directions=(1,)))
    (bp,) = run.special("BP")
    with pytest.raises(ProblemSpecError, match=r"unknown switch option\(s\) \['stepp'\]; did you mean 'step'\? it takes \['field', 'step'\]"):
        study.continue_from("zero2", bp.label, options={"stepp": 1e-3}, plugins=pm)


@pytest.mark.parametrize("kind", ["SN", "HB"])
def test_a_fold_or_hopf_curve_resumes_from_a_label_with_its_rebuilder(study, kind):
    """The curves save their rebuilders (``ep.fold-curve``, ``ep.hopf-curve``): resumed from the
    last label of a short run they go on along 4 b^3 = 27 a^2 (cusp) and B = 1 + A^2 with frequency A
    (Brusselator), with the same columns."""
    study, pm = study
    field, x0, p0, first, active, closed = {
        "SN": ("cusp", [1.5], [1.875, 1.0], "a", ("a", "b"), lambda c: 4 * c["b"] ** 3 - 27 * c["a"] ** 2),
        "HB": ("brusselator", [1.0, 1.5], [1.0, 1.5], "B", ("A", "B"), lambda c: c["B"] - 1 - c["A"] ** 2),
    }[kind]
    name = f"{field}-{kind}"
    run = study.run(name, equilibrium_problem(_model(field), x0, p0), [first], bounds={first: (-1.0, 2.5)},
                    settings=Settings(h0=0.1, hmax=0.2, directions=(-1,) if kind == "SN" else (1,)))
    curve = study.continue_from(name, run.special(kind)[0].label, name=f"{name}-curve", active=active,
                                bounds={a: (-10.0, 10.0) for a in active}, plugins=pm, directions=(1,), max_steps=5)
    manifest = study.manifest(curve.name)
    assert manifest["rebuild"][0]["name"] == {"SN": "ep.fold-curve", "HB": "ep.hopf-curve"}[kind]
    end = curve.special_points[-1]
    resumed = study.resume(curve.name, end.label, plugins=pm, max_steps=5)
    assert resumed.n_points == 6 and set(resumed.columns) == set(curve.columns)
    assert study.manifest(resumed.name)["rebuild"] == manifest["rebuild"]
    np.testing.assert_allclose(resumed.solutions[0], end.u, atol=1e-12)
    assert resumed.columns[active[0]][-1] != pytest.approx(end.params[active[0]], abs=1e-3)  # it moved on
    assert np.max(np.abs(closed(resumed.columns))) < 1e-8
    if kind == "HB":
        assert np.max(np.abs(resumed.columns["omega"] - resumed.columns["A"])) < 1e-8
