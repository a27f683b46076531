"""A study survives SIGKILL, signals during its final save, a second writer, links out of
the folder and a full disk: every run loads and says truthfully whether it completed.

The writing processes are forked from the test process (the kernel is imported once, so a
run starts in milliseconds) and run ``Study.run`` exactly as the CLI does; the continuation
is the fold ``p = x^2`` slowed down by a sleep in its residual, so that a kill lands at a
random instant of the run: at start-up, between steps, inside a save or after the end.
"""

import json
import os
import random
import re
import resource
import signal
import time

import numpy as np
import pytest

from contcore import Settings, StorageError, Study
from contcore.errors import StudyLockedError
from contcore.problem import ProblemBuilder

SETTINGS = Settings(h0=0.25, hmax=0.25, directions=(1,))
BOUNDS = {"p": (0.5, 3.0)}


def slow_fold(delay=0.002, size=0):
    """``p - x^2 = 0`` with a sleep per residual; ``size`` idle unknowns ``y = 0`` make each
    point ``8 (size + 2)`` bytes (for the disk-full test)."""
    b = ProblemBuilder("slow-fold")
    ix = b.add_unknowns("x", [1.0])
    ip = b.add_unknowns("p", [1.0])

    def f(v, d):
        time.sleep(delay)
        return [v[1] - v[0] ** 2]

    b.add_zero("f", f, np.r_[ix, ip], dim=1, jac=lambda v, d: np.array([[-2 * v[0], 1.0]]))
    if size:
        iy = b.add_unknowns("y", np.zeros(size))
        b.add_zero("g", lambda v, d: v, iy, dim=size, jac=lambda v, d: np.eye(size))
    b.add_parameters(["p"], ip)
    return b.build()


def _fork(target):
    """Run ``target()`` in a child process; exit code 0 if it returned, 3 if it raised."""
    pid = os.fork()
    if pid == 0:  # the child never returns into pytest
        # Ctrl-C as in a terminal: pytest started in the background of a non-interactive shell
        # inherits SIGINT ignored (POSIX), and a run rightly keeps an ignored SIGINT ignored
        signal.signal(signal.SIGINT, signal.default_int_handler)
        code = 0
        try:
            target()
        except BaseException:  # noqa: BLE001 - the parent reads the outcome from the study
            code = 3
        os._exit(code)
    return pid


def _wait(pid, timeout=60.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            return status
        time.sleep(0.01)
    os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)
    raise AssertionError(f"child {pid} did not end within {timeout} s")


def _points_on_disk(folder, run):
    try:
        return json.loads((folder / run / "run.json").read_text())["n_points"]
    except (OSError, ValueError, KeyError):
        return 0


def _check_on_the_curve(branch):
    x, p = np.array(branch.solutions)[:, :2].T
    np.testing.assert_allclose(p, x ** 2, atol=1e-9)


@pytest.fixture(scope="module")
def complete(tmp_path_factory):
    """The uninterrupted run: what a run marked ``ok`` must hold."""
    study = Study(tmp_path_factory.mktemp("complete") / "s")
    return study.run("ref", slow_fold(delay=0.0), ("p",), bounds=BOUNDS, settings=SETTINGS)


def test_sigkill_at_random_instants_never_leaves_a_cut_run_marked_ok(tmp_path, complete):
    folder = tmp_path / "s"
    Study(folder)

    def run(name):
        return lambda: Study(folder, save_every=1).run(name, slow_fold(), ("p",), bounds=BOUNDS, settings=SETTINGS)

    start = time.monotonic()
    assert _wait(_fork(run("timed"))) == 0
    duration = time.monotonic() - start
    print(f"a complete run takes {duration:.2f} s")
    rng = random.Random(15)
    # 17 instants within the run's duration, 3 after it (those runs complete)
    instants = [rng.uniform(0.0, duration) for _ in range(17)] + [2 * duration] * 3
    assert len(instants) == 20
    for k, instant in enumerate(instants):
        pid = _fork(run(f"r{k}"))
        time.sleep(instant)
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
    study = Study(folder)
    assert len(study.runs) >= 4  # "timed", the 3 late runs; a kill during start-up may come before registration
    statuses = {}
    for name in study.runs:
        branch = study.load(name)
        statuses[name] = branch.status
        assert branch.status in ("running", "ok")
        if branch.status == "ok":
            assert branch.n_points == complete.n_points and branch.ends == ("bound",)
            assert branch.labels == complete.labels
        else:
            assert "cut short" in study.status_text(name)
        if branch.n_points:
            _check_on_the_curve(branch)
    # the killed runs cover both outcomes: cut short and completed before the kill
    assert {"running", "ok"} <= {status for name, status in statuses.items() if name != "timed"}


@pytest.mark.parametrize("first, second", [(signal.SIGINT, signal.SIGINT), (signal.SIGTERM, signal.SIGTERM),
                                            (signal.SIGINT, signal.SIGTERM)],
                         ids=["SIGINT-SIGINT", "SIGTERM-SIGTERM", "SIGINT-SIGTERM"])
def test_second_signal_during_the_final_save_does_not_corrupt_the_run(tmp_path, monkeypatch, first, second):
    import contcore.study as study_module

    folder = tmp_path / "s"
    Study(folder)
    read_end, write_end = os.pipe()
    write_json = study_module.write_json

    def slow_final_write(path, obj):
        # the commit after the first signal: tell the parent, then take long enough for the
        # second signal to arrive in the middle of it
        if path.name == "run.json" and getattr(slow_final_write, "stopping", False):
            os.write(write_end, b"saving\n")
            time.sleep(0.5)
        write_json(path, obj)

    def child():
        monkeypatch.setattr(study_module, "write_json", slow_final_write)
        study = Study(folder, save_every=1)
        run_interrupted = study_module.Continuation.interrupted

        def interrupted(self, *args):
            slow_final_write.stopping = True
            run_interrupted(self, *args)

        monkeypatch.setattr(study_module.Continuation, "interrupted", interrupted)
        study.run("r", slow_fold(delay=0.01), ("p",), bounds={"p": (0.5, 1e3)},
                  settings=Settings(h0=1e-3, hmax=1e-3, max_steps=100_000, directions=(1,)))

    pid = _fork(child)
    deadline = time.monotonic() + 30
    while _points_on_disk(folder, "r") < 5 and time.monotonic() < deadline:
        time.sleep(0.02)
    os.kill(pid, first)
    os.close(write_end)
    with os.fdopen(read_end) as pipe:
        assert pipe.readline() == "saving\n"
        os.kill(pid, second)
    status = _wait(pid)
    assert os.WIFEXITED(status) and os.WEXITSTATUS(status) == 3  # the first signal's exception
    branch = Study(folder).load("r")
    assert branch.status == "stopped" and branch.ends == (first.name,)
    assert branch.n_points >= 5 and branch.special_points[-1].kind == "EP"
    _check_on_the_curve(branch)


def test_a_second_writer_is_refused_naming_the_holder(tmp_path):
    folder = tmp_path / "s"
    Study(folder)
    pid = _fork(lambda: Study(folder, save_every=1).run(
        "a", slow_fold(delay=0.01), ("p",), bounds=BOUNDS, settings=SETTINGS))
    try:
        deadline = time.monotonic() + 30
        while _points_on_disk(folder, "a") < 2 and time.monotonic() < deadline:
            time.sleep(0.02)
        with pytest.raises(StudyLockedError, match=rf"is being written by pid {pid} on host \S+ since"):
            Study(folder).run("b", slow_fold(delay=0.0), ("p",), bounds=BOUNDS, settings=SETTINGS)
        # meanwhile readers see a consistent snapshot of the run being written
        seen = [Study(folder).load("a").n_points for _ in range(10)]
        assert len(seen) == 10 and seen == sorted(seen) and seen[0] >= 2
        assert re.fullmatch(rf"running \(written by pid {pid} on host \S+ since \S+\)", Study(folder).status_text("a"))
    finally:
        status = _wait(pid)
    assert os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0
    second = Study(folder).run("b", slow_fold(delay=0.0), ("p",), bounds=BOUNDS, settings=SETTINGS)
    study = Study(folder)
    assert study.runs == ["a", "b"] and second.status == "ok"
    assert study.load("a").status == "ok" and study.load("a").n_points == second.n_points


@pytest.fixture
def saved(tmp_path):
    study = Study(tmp_path / "s")
    study.run("a", slow_fold(delay=0.0), ("p",), bounds=BOUNDS, uz={"p": [2.0]}, settings=SETTINGS)
    return study


def _move_out(path, outside):
    """Replace ``path`` by a link to a copy of it in ``outside``."""
    target = outside / path.name
    os.rename(path, target)
    os.symlink(target, path)
    return target


@pytest.mark.parametrize("what", ["run-folder", "data-folder", "point-file", "manifest"])
def test_a_link_out_of_the_study_is_refused_on_load(saved, tmp_path, what):
    outside = tmp_path / "outside"
    outside.mkdir()
    run = saved.folder / "a"
    data = run / saved.manifest("a")["data"]
    path = {"run-folder": run, "data-folder": data, "point-file": data / "points" / "2.npz",
            "manifest": run / "run.json"}[what]
    _move_out(path, outside)
    with pytest.raises(StorageError, match=r"resolves to .*outside the study folder .*follows no link out of a study"):
        Study(saved.folder).load("a")


def test_a_run_folder_linked_out_of_the_study_is_not_written(saved, tmp_path):
    outside = tmp_path / "outside"
    outside.mkdir()
    target = _move_out(saved.folder / "a", outside)
    before = sorted(p.name for p in target.rglob("*"))
    with pytest.raises(StorageError, match=r"outside the study folder"):
        Study(saved.folder).run("a", slow_fold(delay=0.0), ("p",), overwrite=True, bounds=BOUNDS, settings=SETTINGS)
    assert sorted(p.name for p in target.rglob("*")) == before


def test_full_disk_leaves_a_loadable_run_marked_failed(tmp_path):
    folder = tmp_path / "s"
    Study(folder)
    size = 2000  # 16 kB per point: the points after the first label exceed the 80 kB limit

    def child():
        resource.setrlimit(resource.RLIMIT_FSIZE, (80_000, 80_000))
        Study(folder, save_every=1000).run("r", slow_fold(delay=0.0, size=size), ("p",), bounds=BOUNDS,
                                         settings=SETTINGS)

    status = _wait(_fork(child))
    assert os.WIFEXITED(status) and os.WEXITSTATUS(status) == 3  # the StorageError was raised
    study = Study(folder)
    branch = study.load("r")
    assert branch.status == "failed" and branch.ends[-1] == "error"
    assert "cannot be written (File too large)" in branch.message and "free space" in branch.message
    assert branch.n_points >= 1 and all(u.size == size + 2 for u in branch.solutions)
    assert study.graph.nodes["r"]["status"] == "failed"
