import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from contcore import ContcoreError, Settings, StorageError, Study
from contcore.errors import StudyLockedError
from contcore.study import convert_study

SETTINGS = Settings(h0=0.1, hmax=0.2)

def _sigint_as_in_a_terminal():
    """Ctrl-C reaches the child as in a terminal: pytest started in the background of a
    non-interactive shell inherits SIGINT ignored (POSIX), which the child would inherit and
    a run rightly keeps ignored."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)



def test_saved_run_reloads_identically(tmp_path, fold):
    study = Study(tmp_path / "s")
    br = study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, uz={"p": [0.5]}, settings=SETTINGS)
    again = Study(tmp_path / "s").load("a")
    assert again.labels == br.labels
    assert [s.kind for s in again.special_points] == [s.kind for s in br.special_points]
    for name, col in br.columns.items():
        np.testing.assert_array_equal(again.columns[name], col)
    for s1, s2 in zip(br.solutions, again.solutions):
        np.testing.assert_array_equal(s1, s2)
    np.testing.assert_array_equal(again.point(3).u, br.point(3).u)


def test_manifest_lists_special_points(tmp_path, fold):
    study = Study(tmp_path / "s")
    study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    manifest = json.loads((tmp_path / "s" / "a" / "run.json").read_text())
    assert manifest["schema"] == 2 and manifest["status"] == "ok" and manifest["ends"] == ["bound", "bound"]
    kinds = [(s["label"], s["type"]) for s in manifest["special_points"]]
    assert (3, "SN") in kinds or any(k == "SN" for _, k in kinds)
    assert all("p" in s["params"] for s in manifest["special_points"])


def test_resume_from_label_reproduces_the_following_points(tmp_path, fold):
    study = Study(tmp_path / "s")
    br = study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, uz={"p": [0.5]}, settings=SETTINGS)
    uz = [s for s in br.special("UZ") if s.u[0] > 0][0]
    resumed = study.resume("a", uz.label, problem=fold)
    assert resumed.parent == ("a", uz.label)
    sn_a, sn_b = br.special("SN")[0], resumed.special("SN")[0]
    np.testing.assert_allclose(sn_b.u, sn_a.u, atol=1e-9)
    x, p = np.array(resumed.solutions).T
    np.testing.assert_allclose(p, x ** 2, atol=1e-9)
    assert ("a", resumed.name) in study.graph.edges
    assert study.graph.edges["a", resumed.name]["kind"] == "UZ"


def test_graph_is_saved_and_reloaded(tmp_path, fold):
    study = Study(tmp_path / "s")
    study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    study.run("b", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS, parent=("a", 2))
    graph = Study(tmp_path / "s").graph
    assert list(graph.edges(data=True)) == [("a", "b", {"label": 2, "kind": "EP"})]


def test_existing_run_name_is_refused(tmp_path, fold):
    study = Study(tmp_path / "s")
    study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    with pytest.raises(ValueError, match="already has a run 'a'"):
        study.run("a", fold, ["p"], settings=SETTINGS)


def test_adopted_run_is_the_run_written_here(tmp_path, fold):
    # a run written by another Study (a worker's scratch study) and moved in: graph edge and data
    here, there = Study(tmp_path / "here"), Study(tmp_path / "there")
    here.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    written = there.run("b", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS, parent=("a", 2))
    adopted = here.adopt(tmp_path / "there", "b")
    assert not (tmp_path / "there" / "b").exists()
    reopened = Study(tmp_path / "here")
    assert list(reopened.graph.edges(data=True)) == [("a", "b", {"label": 2, "kind": "EP"})]
    assert reopened.graph.nodes["b"] == {"problem": fold.name, "status": "ok"}
    for s1, s2 in zip(adopted.solutions, written.solutions):
        np.testing.assert_array_equal(s1, s2)
    with pytest.raises(StorageError, match="no run to adopt"):
        here.adopt(tmp_path / "there", "b")
    (tmp_path / "there" / "a").mkdir()
    (tmp_path / "there" / "a" / "run.json").write_text("{}")
    with pytest.raises(ValueError, match="already has 'a'"):
        here.adopt(tmp_path / "there", "a")


@pytest.mark.parametrize("damage", ["truncate-npz", "edit-json", "newer-schema", "missing-point"])
def test_corrupt_files_raise_storage_error_naming_the_file(tmp_path, fold, damage):
    study = Study(tmp_path / "s")
    study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    run = tmp_path / "s" / "a"
    data = run / json.loads((run / "run.json").read_text())["data"]
    if damage == "truncate-npz":
        target = data / "chunk-000001.npz"
        target.write_bytes(target.read_bytes()[:100])
    elif damage == "edit-json":
        target = run / "run.json"
        target.write_text(target.read_text()[:-20])
    elif damage == "newer-schema":
        target = run / "run.json"
        manifest = json.loads(target.read_text())
        manifest["schema"] = 99
        target.write_text(json.dumps(manifest))
    else:
        target = data / "points" / "2.npz"
        target.unlink()
    with pytest.raises(StorageError, match=str(target.name)):
        Study(tmp_path / "s").load("a")


def test_pickled_array_is_refused(tmp_path, fold):
    study = Study(tmp_path / "s")
    study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    run = tmp_path / "s" / "a"
    chunk = run / json.loads((run / "run.json").read_text())["data"] / "chunk-000001.npz"
    np.savez(chunk, offsets=np.array([0]), order=np.array([0]),
             solutions=np.array([object()], dtype=object))
    with pytest.raises(StorageError, match="chunk-000001.npz"):
        Study(tmp_path / "s").load("a")


SLOW_RUN = textwrap.dedent("""
    import sys, time
    import numpy as np
    sys.path[:0] = {paths!r}
    from contcore import Settings, Study
    from contcore.problem import ProblemBuilder

    def f(v, d):
        time.sleep(0.01)
        return [v[1] - v[0] ** 2]

    b = ProblemBuilder("slow")
    ix = b.add_unknowns("x", [1.0]); ip = b.add_unknowns("p", [1.0])
    b.add_zero("f", f, np.r_[ix, ip], dim=1, jac=lambda v, d: np.array([[-2 * v[0], 1.0]]))
    b.add_parameters(["p"], ip)
    study = Study(sys.argv[1], save_every=1)
    print("started", flush=True)
    study.run("slow", b.build(), ["p"], settings=Settings(h0=1e-3, hmax=1e-3, max_steps=100000, directions=(1,)))
""")


def _wait_for_saved_points(root, name, count, timeout=60.0):
    """Until the run ``name`` has ``count`` points on disk (a fixed sleep is too short under load)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if Study(root).load(name).n_points >= count:
                return
        except ContcoreError:
            pass  # the run's first save has not landed yet
        time.sleep(0.05)
    raise AssertionError(f"run {name!r} saved fewer than {count} points in {timeout} s")


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_killed_run_leaves_a_consistent_resumable_study(tmp_path, sig, fold):
    script = tmp_path / "slow.py"
    root = Path(__file__).resolve().parents[2]
    script.write_text(SLOW_RUN.format(paths=[str(root), str(root / "plugins")]))
    # stderr is not piped: an undrained pipe that fills blocks the child's final save
    proc = subprocess.Popen([sys.executable, str(script), str(tmp_path / "s")],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                            preexec_fn=_sigint_as_in_a_terminal)
    try:
        assert proc.stdout.readline().strip() == "started"
        _wait_for_saved_points(tmp_path / "s", "slow", 12)
        proc.send_signal(sig)
        proc.wait(timeout=60)
    finally:
        proc.kill()  # never leave the child running when the test fails
        proc.wait(timeout=30)
    study = Study(tmp_path / "s")
    br = study.load("slow")
    assert br.status == "stopped" and br.ends[-1] == sig.name
    assert br.n_points > 10
    x, p = np.array(br.solutions).T
    np.testing.assert_allclose(p, x ** 2, atol=1e-9)
    resumed = study.resume("slow", br.special_points[0].label, problem=fold, max_steps=3)
    assert resumed.n_points == 4


def test_overwrite_removes_the_old_runs_files(tmp_path, fold):
    study = Study(tmp_path / "s")
    first = study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, uz={"p": [0.25, 0.5, 1.5]}, settings=SETTINGS)
    second = study.run("a", fold, ["p"], bounds={"p": (0.5, 2)}, settings=SETTINGS, overwrite=True)
    assert len(first.special_points) > len(second.special_points)
    run = tmp_path / "s" / "a"
    data = json.loads((run / "run.json").read_text())["data"]
    assert sorted(p.name for p in run.iterdir()) == sorted([data, "run.json"])
    labels = sorted(int(p.stem) for p in (run / data / "points").iterdir())
    assert labels == list(second.labels)
    again = Study(tmp_path / "s").load("a")
    assert again.n_points == second.n_points and again.labels == second.labels


def test_resuming_one_label_twice_keeps_only_the_second_resume(tmp_path, fold):
    study = Study(tmp_path / "s")
    br = study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, uz={"p": [0.5]}, settings=SETTINGS)
    label = br.special("UZ")[0].label
    study.resume("a", label, problem=fold, max_steps=8)
    short = study.resume("a", label, problem=fold, max_steps=2)
    loaded = Study(tmp_path / "s").load(short.name)
    assert loaded.n_points == short.n_points == 3
    assert len(list((tmp_path / "s" / short.name).glob("data-*"))) == 1


@pytest.mark.parametrize("name", ["study.json", "graph.json", "study.lock", "figures", "Study.JSON",
                                  "a\n", "a/b", "..", ".hidden", "", "x" * 101, 3])
def test_reserved_and_unsafe_run_names_are_refused(tmp_path, fold, name):
    study = Study(tmp_path / "s")
    with pytest.raises(ValueError, match=r"run name .* (is reserved for the study's own files|must start with a letter)"):
        study.run(name, fold, ["p"], settings=SETTINGS)
    assert sorted(p.name for p in (tmp_path / "s").iterdir()) == ["graph.json", "study.json", "study.lock"]
    assert Study(tmp_path / "s").runs == []


def test_a_folder_that_is_not_a_run_is_not_taken_over(tmp_path, fold):
    study = Study(tmp_path / "s")
    (tmp_path / "s" / "attractors").mkdir()
    with pytest.raises(ValueError, match=r"holds 'attractors', which is not a run"):
        study.run("attractors", fold, ["p"], settings=SETTINGS)


def test_files_are_created_with_the_users_umask(tmp_path, fold):
    previous = os.umask(0o022)
    try:
        study = Study(tmp_path / "s")
        study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    finally:
        os.umask(previous)
    files = [p for p in (tmp_path / "s").rglob("*") if p.is_file()]
    assert len(files) >= 6
    assert {oct(p.stat().st_mode & 0o777) for p in files} == {oct(0o644)}


def test_running_status_is_written_before_the_first_point(tmp_path, fold):
    seen = []
    study = Study(tmp_path / "s")

    def progress(run, point):
        seen.append(json.loads((tmp_path / "s" / "a" / "run.json").read_text())["status"])

    br = study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS, progress=progress)
    assert len(seen) == br.n_points - 2  # the two bound points are recorded, not yielded
    assert set(seen) == {"running"} and study.manifest("a")["status"] == "ok"


def test_error_in_a_test_function_ends_the_run_failed_with_its_points(tmp_path):
    """Issue #18 bug 1: an exception escaping a test function left the run ``ok``."""
    from contcore.atlas import Continuation
    from contcore.problem import ProblemBuilder

    b = ProblemBuilder("breaks")
    ix = b.add_unknowns("x", [1.0])
    ip = b.add_unknowns("p", [1.0])
    b.add_zero("f", lambda v, d: [v[1] - v[0] ** 2], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[-2 * v[0], 1.0]]))
    b.add_parameters(["p"], ip)

    def test(v, d):
        if v[0] > 1.3:
            raise np.linalg.LinAlgError("Array must not contain infs or NaNs")
        return [v[0]]

    b.add_test("t", test, ix, events=["SN"])
    run = Continuation(b.build(), ["p"], settings=Settings(h0=0.1, hmax=0.1, directions=(1,)))
    with pytest.raises(np.linalg.LinAlgError):
        for _ in run:
            pass
    br = run.branch()
    assert br.status == "failed" and br.ends == ("error",)
    assert br.message == "stopped by LinAlgError: Array must not contain infs or NaNs"
    assert br.n_points >= 3 and br.special_points[-1].kind == "MX"
    assert br.special_points[-1].index == br.n_points - 1
    x, p = np.array(br.solutions).T
    np.testing.assert_allclose(p, x ** 2, atol=1e-9)
    assert np.max(x) <= 1.3


def test_error_in_the_progress_callback_ends_the_saved_run_failed(tmp_path, fold):
    study = Study(tmp_path / "s")

    def progress(run, point):
        if point.index == 3:
            raise RuntimeError("display went away")

    with pytest.raises(RuntimeError, match="display went away"):
        study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS, progress=progress)
    loaded = Study(tmp_path / "s").load("a")
    assert loaded.status == "failed" and loaded.ends == ("error",) and loaded.n_points == 4
    assert loaded.message == "stopped by RuntimeError: display went away"


def _write_schema_1(folder, fold):
    """A study in the format of schema 1 (one branch.npz per run), as contcore 0.1 wrote it."""
    from contcore.atlas import continuation

    br = continuation(fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS, name="a")
    run = folder / "a"
    (run / "points").mkdir(parents=True)
    sols = list(br.solutions)
    np.savez(run / "branch.npz", offsets=np.cumsum([0] + [s.size for s in sols]),
             solutions=np.concatenate(sols), **{f"col:{k}": v for k, v in br.columns.items()})
    for s in br.special_points:
        np.savez(run / "points" / f"{s.label}.npz", u=s.u, tangent=s.tangent)
    (run / "run.json").write_text(json.dumps({
        "schema": 1, "name": "a", "problem": "fold", "active": ["p"], "parameters": ["p"],
        "status": "interrupted", "message": "interrupted by the user (Ctrl-C)", "parent": None,
        "n_points": br.n_points, "settings": {}, "rebuild": None,
        "special_points": [s.summary() for s in br.special_points]}))
    (folder / "study.json").write_text(json.dumps({"schema": 1, "runs": ["a"]}))
    (folder / "graph.json").write_text(json.dumps(
        {"schema": 1, "directed": True, "multigraph": False, "graph": {},
         "nodes": [{"id": "a", "problem": "fold", "status": "interrupted"}], "edges": []}))
    return br


def test_schema_1_study_is_read_but_not_written(tmp_path, fold):
    br = _write_schema_1(tmp_path / "old", fold)
    old = Study(tmp_path / "old")
    loaded = old.load("a")
    assert loaded.status == "stopped" and loaded.ends == ("SIGINT",)
    np.testing.assert_array_equal(np.array(loaded.solutions), np.array(br.solutions))
    with pytest.raises(StorageError, match=r"in the format of schema 1 .* convert it with contcore\.study\.convert_study"):
        old.run("b", fold, ["p"], settings=SETTINGS)
    assert sorted(p.name for p in (tmp_path / "old").iterdir()) == ["a", "graph.json", "study.json"]


def test_convert_study_copies_every_run_into_the_current_format(tmp_path, fold):
    br = _write_schema_1(tmp_path / "old", fold)
    new = convert_study(tmp_path / "old", tmp_path / "new")
    loaded = Study(tmp_path / "new").load("a")
    assert new.manifest("a")["schema"] == 2 and loaded.labels == br.labels
    np.testing.assert_array_equal(np.array(loaded.solutions), np.array(br.solutions))
    for name, col in br.columns.items():
        np.testing.assert_array_equal(loaded.columns[name], col)
    new.run("b", fold, ["p"], bounds={"p": (0.5, 2)}, settings=SETTINGS)
    assert Study(tmp_path / "new").runs == ["a", "b"]


def test_two_studies_in_one_process_do_not_write_at_once(tmp_path, fold):
    first, second = Study(tmp_path / "s"), Study(tmp_path / "s")
    with first.writing():
        with pytest.raises(StudyLockedError, match=rf"is being written by pid {os.getpid()} on host"):
            second.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
        first.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    second.run("b", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    assert Study(tmp_path / "s").runs == ["a", "b"]


def test_a_save_costs_the_new_points_only(tmp_path, fold):
    study = Study(tmp_path / "s", save_every=5)
    br = study.run("a", fold, ["p"], bounds={"p": (-1, 4)}, settings=Settings(h0=0.02, hmax=0.02))
    manifest = study.manifest("a")
    chunks = manifest["chunks"]
    assert len(chunks) >= 10 and sum(n for _, n in chunks) == br.n_points
    assert max(n for _, n in chunks) <= 5


def test_the_recipe_is_recorded_with_each_run_and_kept_by_a_resume(tmp_path, fold):
    study = Study(tmp_path / "s", recipe="frc-po")
    first = study.run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    assert Study(tmp_path / "s").load("a").recipe == "frc-po"
    # a resume from a study opened without a recipe (contcore resume) keeps the run's
    resumed = Study(tmp_path / "s").resume("a", first.special_points[0].label, problem=fold, max_steps=2)
    assert Study(tmp_path / "s").load(resumed.name).recipe == "frc-po"
    # a run of a study opened by hand names none
    Study(tmp_path / "s").run("b", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    assert Study(tmp_path / "s").load("b").recipe is None


def test_an_adopted_run_is_recorded_as_the_adopting_studys_recipe(tmp_path, fold):
    Study(tmp_path / "scratch").run("a", fold, ["p"], bounds={"p": (-1, 2)}, settings=SETTINGS)
    adopted = Study(tmp_path / "s", recipe="pd-curves").adopt(tmp_path / "scratch", "a")
    assert adopted.recipe == "pd-curves"
