"""Independent runs (and simulations) of a recipe through an executor store the study of the serial order."""

import shutil

import attrs
import numpy as np
import pytest

from contcore import Settings, Study
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore_dynamics.executors import process_pool
from contcore_recipes.concurrent_runs import RunJob, executor_for, run_jobs
from tests.contcore.conftest import fold_problem
from contcore_recipes.curves import CURVE_SETTINGS, sn_curves

SHORT = attrs.evolve(CURVE_SETTINGS, h0=1e-2, hmax=0.5, max_steps=4)


def _copy(study, folder):
    shutil.copytree(study.folder, folder, ignore=shutil.ignore_patterns("study.lock"))
    return Study(folder, save_every=study.save_every)


def _assert_same_study(a, b):
    assert a.runs == b.runs
    assert dict(a.graph.nodes(data=True)) == dict(b.graph.nodes(data=True))
    assert sorted(a.graph.edges(data=True)) == sorted(b.graph.edges(data=True))
    for name in a.runs:
        x, y = a.load(name), b.load(name)
        assert (x.status, x.ends, x.message, x.parent, x.n_points) == (y.status, y.ends, y.message, y.parent, y.n_points)
        assert x.columns.keys() == y.columns.keys()
        for key in x.columns:
            assert np.array_equal(np.asarray(x.columns[key]), np.asarray(y.columns[key]), equal_nan=True), (name, key)
        assert all(np.array_equal(s, t) for s, t in zip(x.solutions, y.solutions))
        assert [(p.kind, p.label, p.index) for p in x.special_points] == \
               [(p.kind, p.label, p.index) for p in y.special_points]
        assert all(np.array_equal(p.u, q.u) for p, q in zip(x.special_points, y.special_points))


@pytest.mark.slow
def test_fold_curves_on_two_workers_store_the_serial_study(qo_study, rom3, tmp_path):
    serial, pooled = _copy(qo_study, tmp_path / "serial"), _copy(qo_study, tmp_path / "pooled")
    names = sn_curves(serial, rom3, "frc_qo", settings=SHORT)
    with process_pool(2) as pool:
        assert sn_curves(pooled, rom3, "frc_qo", settings=SHORT, executor=pool) == names
    assert len(names) == 2  # the SN labels 2 and 3, computed side by side
    assert [e for e in pooled.graph.in_edges(names[0], data=True)] == [("frc_qo", names[0], {"label": 2, "kind": "SN"})]
    _assert_same_study(serial, pooled)
    assert not [p for p in pooled.folder.iterdir() if p.name.startswith(".jobs-")]  # scratch removed


def test_one_worker_runs_here_and_unknown_executors_are_named():
    assert executor_for(1) is None
    for workers in (1, 2):
        with pytest.raises(ProblemSpecError, match="not a registered executor"):
            executor_for(workers, "threads")
    with pytest.raises(ProblemSpecError, match="must be >= 1"):
        executor_for(0)


@pytest.mark.slow
def test_isola_simulations_on_two_workers_store_the_serial_study(qo_study, rom3, tmp_path):
    from contcore_recipes.isolas import ISOLA_SETTINGS, isolas

    po = qo_study.load("frc_po")
    k = np.flatnonzero(po.column("n_unstable") > 0)
    k = k[np.argmin(np.abs(po.column("Omega")[k] - 0.9884))]
    omega, x = po.column("Omega")[k], po.solutions[k][:4]
    settings = attrs.evolve(ISOLA_SETTINGS, max_steps=10)
    serial, pooled = _copy(qo_study, tmp_path / "serial"), _copy(qo_study, tmp_path / "pooled")
    starts = [1.01 * x, 0.99 * x]  # two simulations; the second cycle lies on the first branch
    first = isolas(serial, rom3, [omega], starts, reference="frc_qo", settings=settings)
    with process_pool(2) as pool:
        second = isolas(pooled, rom3, [omega], starts, reference="frc_qo", settings=settings, executor=pool)
    assert [attrs.astuple(r) for r in first] == [attrs.astuple(r) for r in second]
    _assert_same_study(serial, pooled)


def _fold_run(x0):
    return fold_problem(x0), {"active": ["p"], "bounds": {"p": (-1.0, 2.0)},
                              "settings": Settings(h0=0.1, hmax=0.2, max_steps=5)}


def _failing_run(x0):
    raise ConvergenceError(f"no start at x0 = {x0}")


@pytest.mark.slow  # a process pool's start: ~1 s on the shared machine
def test_a_failing_job_stops_the_batch_as_the_serial_loop_does(tmp_path):
    jobs = [RunJob(name="a", build=_fold_run, args=(1.0,)), RunJob(name="b", build=_failing_run, args=(2.0,)),
            RunJob(name="c", build=_fold_run, args=(1.5,))]
    studies = []
    for folder, executor in (("serial", None), ("pooled", process_pool(2))):
        study = Study(tmp_path / folder)
        with pytest.raises(ConvergenceError, match="no start at x0 = 2.0"):
            run_jobs(study, jobs, executor)
        if executor is not None:
            executor.shutdown()
        studies.append(study)
    assert studies[0].runs == studies[1].runs == ["a"]  # c, after the failure, is not stored
    _assert_same_study(*studies)
    assert [p.name for p in (tmp_path / "pooled").iterdir() if p.name.startswith(".jobs-")] == []
