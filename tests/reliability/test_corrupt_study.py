"""Corrupt or foreign files in a study folder: a StorageError naming the file and why.

Nothing in a study folder is ever executed: pickles (raw, or inside an ``.npz``) and rebuild
specifications naming foreign modules are refused, which the tests check with payloads that
would leave a marker file behind if they ran.
"""

import json
import pickle
import shutil

import numpy as np
import pytest

from contcore import Settings, StorageError, Study

from tests.reliability.models import fold_problem


@pytest.fixture(scope="module")
def pristine(tmp_path_factory):
    folder = tmp_path_factory.mktemp("pristine") / "s"
    Study(folder).run("a", fold_problem(), ("p",), bounds={"p": (0.5, 2.0)}, uz={"p": [1.5]},
                      settings=Settings(h0=0.1, hmax=0.2))
    return folder


@pytest.fixture
def study(pristine, tmp_path):
    """A fresh copy of one saved study (each test damages its own)."""
    shutil.copytree(pristine, tmp_path / "s")
    return Study(tmp_path / "s")


class _Payload:
    """Unpickling this object creates ``marker`` (it would prove that a pickle was executed)."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (open, (self.marker, "w"))


def _edit_manifest(run, change):
    path = run / "run.json"
    manifest = json.loads(path.read_text())
    change(manifest)
    path.write_text(json.dumps(manifest))


def _data(study):
    """The data folder of run ``a`` (named in its manifest)."""
    run = study.folder / "a"
    return run / json.loads((run / "run.json").read_text())["data"]


def _set(key, value):
    return lambda m: m.__setitem__(key, value)


def _first_special(key, value):
    return lambda m: m["special_points"][0].__setitem__(key, value)


MANIFEST_EDITS = {
    "n_points": (_set("n_points", 3), r"run\.json: says n_points = 3 but the chunks of data-[0-9a-f]+ hold \d+ solutions"),
    "index": (_first_special("index", 10_000), r"run\.json: special point .* has index 10000 outside"),
    "missing-status": (lambda m: m.pop("status"), r"run\.json: missing field 'status'"),
    "active-type": (_set("active", "p"), r"run\.json: field 'active' = 'p' is not a list"),
    "label-type": (_first_special("label", "one"), r"run\.json: malformed special point"),
    "newer-schema": (_set("schema", 99), r"run\.json: written with schema version 99, this contcore reads up to 2"),
    "foreign-json": (lambda m: m.pop("schema"), r"run\.json: no integer 'schema' field; not a contcore file"),
}


@pytest.mark.parametrize("edit", sorted(MANIFEST_EDITS))
def test_edited_manifest_is_refused(study, edit):
    change, pattern = MANIFEST_EDITS[edit]
    _edit_manifest(study.folder / "a", change)
    with pytest.raises(StorageError, match=pattern):
        Study(study.folder).load("a")


@pytest.mark.parametrize("target", ["chunk-000001.npz", "points/2.npz"])
def test_truncated_npz_is_refused(study, target):
    path = _data(study) / target
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.raises(StorageError, match=rf"{target}: corrupt or not an npz archive"):
        Study(study.folder).load("a")


def test_truncated_manifest_is_refused(study):
    path = study.folder / "a" / "run.json"
    path.write_text(path.read_text()[:-40])
    with pytest.raises(StorageError, match=r"run\.json: not valid JSON .*edited or truncated"):
        Study(study.folder).load("a")


def test_missing_point_file_is_named(study):
    (_data(study) / "points" / "2.npz").unlink()
    with pytest.raises(StorageError, match=r"points/2\.npz: file is missing"):
        Study(study.folder).load("a")


def test_column_of_wrong_length_is_refused(study):
    path = _data(study) / "chunk-000001.npz"
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    arrays["col:p"] = arrays["col:p"][:-1]
    np.savez(path, **arrays)
    with pytest.raises(StorageError, match=r"chunk-000001\.npz: column 'p' has \(\d+,\) rows for \d+ points"):
        Study(study.folder).load("a")


def test_newer_study_schema_is_refused(study):
    path = study.folder / "study.json"
    path.write_text(json.dumps({"schema": 3, "runs": ["a"]}))
    with pytest.raises(StorageError, match=r"study\.json: written with schema version 3"):
        Study(study.folder)


def test_foreign_graph_is_refused(study):
    (study.folder / "graph.json").write_text(json.dumps({"schema": 1, "nodes": "x"}))
    with pytest.raises(StorageError, match=r"graph\.json: not a branch graph"):
        Study(study.folder)


def test_raw_pickle_is_refused_and_not_executed(study, tmp_path):
    marker = tmp_path / "executed"
    (_data(study) / "chunk-000001.npz").write_bytes(pickle.dumps(_Payload(marker)))
    with pytest.raises(StorageError, match=r"chunk-000001\.npz: corrupt or not an npz archive"):
        Study(study.folder).load("a")
    assert not marker.exists()


def test_pickle_inside_npz_is_refused_and_not_executed(study, tmp_path):
    marker = tmp_path / "executed"
    payload = np.empty(1, dtype=object)
    payload[0] = _Payload(marker)
    np.savez(_data(study) / "points" / "2.npz", u=payload, tangent=np.zeros(2))
    with pytest.raises(StorageError, match=r"2\.npz: corrupt or not an npz archive .*allow_pickle"):
        Study(study.folder).load("a")
    assert not marker.exists()


@pytest.mark.parametrize("function", ["os:system", "evil_module:build", "contcore_x/../os:f", 42])
def test_rebuild_spec_naming_a_foreign_module_is_not_imported(study, tmp_path, monkeypatch, function):
    marker = tmp_path / "imported"
    (tmp_path / "evil_module.py").write_text(f"open({str(marker)!r}, 'w').close()\ndef build(**kw): pass\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    _edit_manifest(study.folder / "a", _set("rebuild", {"function": function, "kwargs": {}}))
    with pytest.raises(StorageError, match=r"run\.json: rebuild function .* is not a 'contcore\.\.\.:name' function"):
        Study(study.folder).resume("a", 2)
    assert not marker.exists()
