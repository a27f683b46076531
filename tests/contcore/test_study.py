import json
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from contcore import Settings, StorageError, Study

SETTINGS = Settings(h0=0.1, hmax=0.2)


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


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_killed_run_leaves_a_consistent_resumable_study(tmp_path, sig, fold):
    script = tmp_path / "slow.py"
    root = Path(__file__).resolve().parents[2]
    script.write_text(SLOW_RUN.format(paths=[str(root), str(root / "plugins")]))
    proc = subprocess.Popen([sys.executable, str(script), str(tmp_path / "s")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "started"
    time.sleep(1.5)
    proc.send_signal(sig)
    proc.wait(timeout=30)
    study = Study(tmp_path / "s")
    br = study.load("slow")
    assert br.status == "stopped" and br.ends[-1] == sig.name
    assert br.n_points > 10
    x, p = np.array(br.solutions).T
    np.testing.assert_allclose(p, x ** 2, atol=1e-9)
    resumed = study.resume("slow", br.special_points[0].label, problem=fold, max_steps=3)
    assert resumed.n_points == 4
