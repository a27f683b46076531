"""contcore_po's switches at the codimension-two points of a Hopf curve of equilibria, through
Study.continue_from (hook contcore_branch_switch): GH -> the fold curve of cycles, ZH -> the torus
curve, HH -> one of the two torus curves.  The Hopf-curve run is recognised by the rebuilder name
it saved (``ep.hopf-curve``), its field rebuilt from it.  Each switched run is compared with the
function called directly (the same points; GH and HH) and with the closed forms of the normal-form fields
of tests/plugins/po/test_codim2_from_equilibria.py (the slow checks of the functions themselves).
"""

import attrs
import numpy as np
import pytest

from contcore import ProblemSpecError, Settings, Study, continuation, hookimpl
from contcore.plugin_manager import get_plugin_manager
from contcore.rebuild import RebuildSpec
from contcore.registry import RebuilderEntry
from contcore_ep import equilibrium_problem
from contcore_po.codim2.from_equilibria import lpc_curve_from_bautin, ns_curves_from_hopf_hopf
from tests.plugins.po.test_codim2_from_equilibria import BAUTIN, HOPF_HOPF, ZERO_HOPF

FIELDS = {"bautin": BAUTIN, "zero-hopf": ZERO_HOPF, "hopf-hopf": HOPF_HOPF}
CURVE = Settings(h0=0.01, hmax=0.1, max_steps=3, directions=(1,))


def _field(which):
    return attrs.evolve(FIELDS[which], rebuild=RebuildSpec(name="tests.codim2-field", kwargs={"which": which}))


class Fields:
    @hookimpl
    def contcore_register_rebuilders(self):
        return [RebuilderEntry(name="tests.codim2-field", build=lambda point, base, plugins, which: _field(which))]


@pytest.fixture
def study(tmp_path):
    return Study(tmp_path / "s"), get_plugin_manager(plugins=[Fields()])


def _codim2_label(study, pm, which, x0, p0, first, window, params, bounds, directions, kind):
    """A Hopf-curve run of ``which`` (from the HB of an equilibrium run in ``first``) and its ``kind`` label."""
    ep = study.run(which, equilibrium_problem(_field(which), x0, p0), (first,), bounds={first: window},
                   settings=Settings(h0=0.01, hmax=0.05))
    hopf = study.continue_from(which, ep.special("HB")[0].label, name="hopf", active=params, bounds=bounds,
                               plugins=pm, settings=Settings(h0=0.01, hmax=0.05, directions=directions))
    assert study.manifest("hopf")["rebuild"][0]["name"] == "ep.hopf-curve"
    return hopf.special(kind)[0]


def _direct(start, bounds):
    """The curve run by the directly called function's start, with the switched run's settings."""
    run = start.continuation(bounds=bounds, settings=CURVE, name="direct")
    for _ in run:
        pass
    return run.branch()


def _same_points(switched, direct):
    assert switched.n_points == direct.n_points == CURVE.max_steps + 1
    np.testing.assert_allclose(np.array(switched.solutions), np.array(direct.solutions), rtol=0, atol=1e-10)


def test_gh_of_a_hopf_curve_continues_the_fold_curve_of_cycles(study):
    """Bautin: the LPC curve b1 = -b2^2 / 4 from the GH at the origin."""
    study, pm = study
    gh = _codim2_label(study, pm, "bautin", [0.0, 0.0], [-0.1, -0.3], "b1", (-0.2, 0.1), ("b2", "b1"), {"b2": (-0.5, 0.05)},
                       (1,), "GH")
    curve = study.continue_from("hopf", gh.label, plugins=pm, bounds={"b2": (0.005, 0.4)}, settings=CURVE)
    assert curve.name == f"hopf-gh{gh.label}" and curve.active == ("b2", "b1", "T")
    assert study.graph.edges["hopf", curve.name]["kind"] == "GH"
    _same_points(curve, _direct(lpc_curve_from_bautin(BAUTIN, gh, ("b2", "b1")), {"b2": (0.005, 0.4)}))
    b1, b2 = curve.columns["b1"], curve.columns["b2"]
    assert np.ptp(b2) > 1e-3
    np.testing.assert_allclose(b1, -b2 ** 2 / 4, atol=1e-10)


def test_zh_of_a_hopf_curve_continues_the_torus_curve(study):
    """Zero-Hopf: the NS curve b2 = 0 with rotation 2 pi sqrt(2) sqrt(-b1) from the ZH at the origin
    (against the closed form only: the function's search for the side of the torus curve takes
    three one-parameter runs, and a second call would double this test)."""
    study, pm = study
    zh = _codim2_label(study, pm, "zero-hopf", [0.0, 0.0, 0.2], [-0.04, 0.1], "b2", (0.0, 0.3), ("b1", "b2"),
                       {"b1": (-0.05, 0.01)}, (1,), "ZH")
    curve = study.continue_from("hopf", zh.label, plugins=pm, bounds={"b1": (-0.1, -0.001)}, settings=CURVE)
    assert curve.active == ("b1", "b2", "T") and curve.n_points == CURVE.max_steps + 1
    b1 = curve.columns["b1"]
    assert np.ptp(b1) > 2e-4 and np.max(np.abs(curve.columns["b2"])) < 1e-8
    np.testing.assert_allclose(curve.columns["ns.theta"], 2 * np.pi * np.sqrt(2) * np.sqrt(-b1), atol=1e-8)
    # the torus curve resumes from its start label with its rebuilder (po.ns-curve): the same points
    assert study.manifest(curve.name)["rebuild"][0]["name"] == "po.ns-curve"
    again = study.resume(curve.name, curve.special_points[0].label, plugins=pm)
    assert again.n_points == curve.n_points
    np.testing.assert_allclose(np.array(again.solutions), np.array(curve.solutions), rtol=0, atol=1e-8)


def test_hh_of_a_hopf_curve_continues_either_torus_curve(study):
    """Hopf-Hopf: ``curve = 0`` is the torus curve m2 = m1 / 2 of the cycles of frequency 1 (the
    smaller), as the first curve of the function; another ``curve`` is refused by name."""
    study, pm = study
    hh = _codim2_label(study, pm, "hopf-hopf", [0.0] * 4, [-0.1, 0.05], "m1", (-0.2, 0.1), ("m2", "m1"), {"m2": (-0.02, 0.2)},
                       (-1,), "HH")
    bounds = {"m1": (0.001, 0.05), "m2": (-0.5, 0.5)}
    curve = study.continue_from("hopf", hh.label, plugins=pm, bounds=bounds, settings=CURVE,
                                options={"ntst": 10, "curve": 0})
    first, _ = ns_curves_from_hopf_hopf(HOPF_HOPF, hh, ("m2", "m1"), ntst=10)
    _same_points(curve, _direct(first, bounds))
    m1, m2 = curve.columns["m1"], curve.columns["m2"]
    assert np.ptp(m1) > 1e-3
    np.testing.assert_allclose(m2, m1 / 2, atol=1e-9)
    with pytest.raises(ProblemSpecError, match="`curve` = 2"):
        study.continue_from("hopf", hh.label, name="bad", plugins=pm, options={"ntst": 10, "curve": 2})


def test_a_point_of_the_fold_curve_of_cycles_continues_the_cycles_through_it(study):
    """From the end of the LPC curve (a fold of the Bautin cycles r^4 - b2 r^2 = b1 at fixed b2, b1 smallest there)
    with b1 alone free: the family through that cycle, on both sides of its fold, with the
    period 2 pi of theta' = 1 (the start hyperplane b1 = b1_0 is tangent to the family there)."""
    study, pm = study
    gh = _codim2_label(study, pm, "bautin", [0.0, 0.0], [-0.1, -0.3], "b1", (-0.2, 0.1), ("b2", "b1"), {"b2": (-0.5, 0.05)},
                       (1,), "GH")
    lpc = study.continue_from("hopf", gh.label, name="lpc", plugins=pm, bounds={"b2": (0.005, 0.4)}, settings=CURVE)
    fold = lpc.special_points[-1]
    b2 = fold.params["b2"]
    cycles = study.continue_from("lpc", fold.label, name="cycles", active=("b1",), plugins=pm,
                                 bounds={"b1": (-1.0, 1.0)}, settings=Settings(h0=0.01, hmax=0.01, max_steps=4))
    assert cycles.active == ("b1", "T") and cycles.parent == ("lpc", fold.label)
    radius2 = np.array([np.max(np.sum(u[:-3].reshape(-1, 2) ** 2, axis=1)) for u in cycles.solutions])
    b1 = cycles.columns["b1"]
    np.testing.assert_allclose(b1 + b2 * radius2 - radius2 ** 2, 0.0, atol=1e-8)
    np.testing.assert_allclose(cycles.columns["T"], 2 * np.pi, atol=1e-8)
    assert np.all(b1 >= -b2 ** 2 / 4 - 1e-12) and radius2.min() < b2 / 2 < radius2.max()
