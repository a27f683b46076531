"""Every recipe of every problem, run from the command line, against its stored golden summary;
``contcore resume`` from a middle label of one of its runs, and (slow) from every label of every run.

The stored values are in ``golden.json`` (regenerate deliberately: ``python -m
tests.golden.regenerate``, see README.md); tolerances per quantity are
:data:`tests.golden.cases.TOLERANCES`.  A case also fails when the recipe does not run with
the problem's defaults plus the case's CI-sized settings.
"""

import networkx as nx
import pytest

from contcore.cli import main
from contcore.plugin_manager import get_plugin_manager, recipes
from contcore.restart import resumed_direction
from contcore.run_spec import on_bound
from contcore.study import Study

from tests.golden.cases import CASES, SLOW, TOLERANCES, compare, load_golden, run_case

GOLDEN = load_golden()


@pytest.fixture(scope="module", params=[pytest.param(c, marks=pytest.mark.slow) if c in SLOW else c
                                        for c in sorted(CASES)])
def ran(request, tmp_path_factory):
    """``(case, study folder, summary)`` of one case, run once for both tests."""
    folder = tmp_path_factory.mktemp(request.param.replace("/", "_")) / "study"
    return request.param, folder, run_case(request.param, folder)


def test_every_registered_recipe_has_a_golden_case():
    registered = {f"{problem}/{recipe}" for problem, recipe in recipes(get_plugin_manager())}
    assert registered == set(CASES)


def test_every_default_case_has_a_stored_summary():
    missing = sorted(set(CASES) - SLOW - set(GOLDEN))
    assert not missing, f"run `python -m tests.golden.regenerate {' '.join(missing)}`"
    assert set(GOLDEN) <= set(CASES)


def test_recipe_matches_its_golden_summary(ran):
    case, _, summary = ran
    assert summary["runs"], f"{case} wrote no run"
    assert case in GOLDEN, f"{case} has no stored summary: run `python -m tests.golden.regenerate {case}`"
    differences = compare(summary, GOLDEN[case])
    assert not differences, "\n".join(differences)


def _at_bound(branch, point) -> bool:
    bounds = branch.settings.get("bounds", {})
    tol = branch.settings.get("event_tol", 1e-9)
    return any(on_bound(point.params[k], lo, tol) or on_bound(point.params[k], hi, tol) for k, (lo, hi) in bounds.items())


def _ahead(label, sweep) -> bool:
    """Whether ``label`` lies on ``sweep`` beyond its start.  A sweep that leaves the bounds at
    the start point ends with the start labelled EP again, saved as the start is (direction
    +1, step 0): that label ends the other sweep and is ahead of no point."""
    return label.direction == sweep and label.step != 0.0


def _newest_first(study) -> list:
    """The study's runs, deepest in the branch graph first (a run started from another's label
    is its child)."""
    graph = study.graph
    depth = {name: max((len(nx.shortest_path(graph, root, name)) for root in graph.nodes
                        if graph.in_degree(root) == 0 and nx.has_path(graph, root, name)), default=1)
             for name in graph.nodes}
    return sorted(graph.nodes, key=lambda name: (-depth[name], name))


def _middle_label(study):
    """``(run, point, next point)``: a labelled bifurcation followed on the same sweep by another
    one or by the end at a parameter bound (an end by the step count moves when resumed), else a
    run's start label followed by such an end.  The runs are tried newest first, so that a recipe
    is resumed on its own runs (the FRC-QO, the curves, the cascade's doubled cycles) and not on
    the FRC-PO it starts from."""
    for name in _newest_first(study):
        branch = study.load(name)
        labels = branch.special_points
        for i, point in enumerate(labels):
            if point.kind in ("EP", "MX"):
                continue
            later = [q for q in labels[i + 1:] if _ahead(q, point.direction)]
            if later and (later[0].kind not in ("EP", "MX") or _at_bound(branch, later[0])):
                return name, point, later[0]
    # no bifurcation at this size (the full system's short FRC-PO runs): the start label, followed
    # by the end at a bound on the sweep a resumed run follows (backward, for a backward run)
    for name in _newest_first(study):
        branch = study.load(name)
        start = branch.special_points[0]
        later = _next_label(branch, start) if start.step == 0.0 else None
        if later is not None:
            return name, start, later
    return None


def _close(new, old):
    rtol, atol = TOLERANCES["param"]
    return abs(new - old) <= atol + rtol * abs(old)


def test_resume_from_a_middle_label_continues_with_the_same_problem(ran, capsys):
    """``contcore resume STUDY/RUN --label N``: same columns and rebuild specs (tests, outputs),
    the start not labelled again, and the same next special point."""
    case, folder, _ = ran
    study = Study(folder)
    found = _middle_label(study)
    if found is None:
        pytest.skip(f"{case}: no run has two labelled bifurcations on one sweep at this CI size")
    run, point, later = found
    original = study.load(run)
    steps = abs(later.index - point.index) + 10
    assert main(["resume", f"{folder}/{run}", "--label", str(point.label), "--name", "resumed",
                 "--set", f"max_steps={steps}"]) == 0
    resumed = Study(folder).load("resumed")
    assert set(resumed.columns) == set(original.columns)
    assert study.manifest("resumed")["rebuild"] == study.manifest(run)["rebuild"]
    first, following = resumed.special_points[0], resumed.special_points[1]
    assert first.kind == "EP" and all(_close(first.params[k], v) for k, v in point.params.items())
    assert following.kind == later.kind, (resumed.special_points, later)
    for key, value in later.params.items():
        assert _close(following.params[key], value), (key, following.params[key], value)


def _sweep(branch, point) -> int:
    """The sweep a resumed run from ``point`` follows: the point's own, or -1 from the start of
    a run that went backward only (:func:`contcore.restart.resumed_direction`)."""
    return resumed_direction(point, branch.settings.get("directions")) * point.direction


def _next_label(branch, point):
    """The label after ``point`` on the sweep a resumed run follows, if it is a bifurcation or the
    end at a parameter bound (an end by the step count or the collapse test moves when resumed)."""
    sweep = _sweep(branch, point)
    later = [q for q in branch.special_points if q.label > point.label and _ahead(q, sweep)]
    if later and (later[0].kind not in ("EP", "MX") or _at_bound(branch, later[0])):
        return later[0]
    return None


@pytest.mark.slow
def test_every_label_of_every_run_of_the_recipe_resumes_from_the_command_line(ran):
    """``contcore resume STUDY/RUN --label N`` for every label of every run the recipe wrote
    (orbits, tori, curves, harmonic balance, shooting; the start label of a backward run
    included): rebuilt with the same rebuild specs and the same columns, never failed, moving
    on from every label but an end at a bound, and reaching the same next special point."""
    case, folder, _ = ran
    study = Study(folder)
    for run in [r for r in study.runs if r != "resumed" and "-resumed" not in r]:
        original = study.load(run)
        for point in original.special_points:
            later = _next_label(original, point)
            steps = abs(later.index - point.index) + 10 if later is not None else 3
            name = f"{run}-resumed{point.label}"
            assert main(["resume", f"{folder}/{run}", "--label", str(point.label), "--name", name,
                         "--set", f"max_steps={steps}"]) == 0, (case, run, point.label)
            resumed = Study(folder).load(name)
            where = (case, run, point.label, point.kind)
            assert study.manifest(name)["rebuild"] == study.manifest(run)["rebuild"], where
            assert set(resumed.columns) == set(original.columns), where
            assert resumed.status != "failed", (*where, resumed.message)
            if not (point.kind == "EP" and point.step != 0.0 and _at_bound(original, point)):
                assert resumed.n_points >= 2, (*where, resumed.message)
            if later is not None:
                assert len(resumed.special_points) >= 2, (*where, resumed.message)
                following = resumed.special_points[1]
                assert following.kind == later.kind, (*where, resumed.special_points, later)
                for key, value in later.params.items():
                    assert _close(following.params[key], value), (*where, key, following.params[key], value)
