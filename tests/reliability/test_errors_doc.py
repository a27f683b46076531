"""docs/errors.md names a test for every row: each named test must exist."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_every_test_named_in_the_error_table_exists():
    doc = (ROOT / "docs" / "errors.md").read_text()
    modules = {path.stem for path in (ROOT / "tests").rglob("test_*.py")}
    named = set(re.findall(r"\b(test_[a-z0-9_]+)\b", doc)) - modules
    defined = set()
    for path in (ROOT / "tests").rglob("test_*.py"):
        defined.update(re.findall(r"^def (test_[a-z0-9_]+)\(", path.read_text(), flags=re.M))
    assert len(named) >= 30
    assert sorted(named - defined) == []


def _study_table():
    """Rows of the doc's "Study folders" table: (first test named, documented messages)."""
    doc = (ROOT / "docs" / "errors.md").read_text()
    table = doc.split("## Study folders", 1)[1].split("\n## ", 1)[0]
    rows = []
    for line in table.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        if len(cells) != 4 or cells[0] in ("trigger", "---|---|---|---"):
            continue
        # ``a `b` c`` spans first (messages that contain backticks), then `a`
        messages = [m1 or m2 for m1, m2 in re.findall(r"``(.+?)``|`([^`]+)`", cells[1])]
        key = re.findall(r"`([^`]+)`", cells[3])[0]
        rows.append((key, messages))
    return rows


def _pattern(message: str) -> str:
    """A documented message as a regex: ``<...>`` placeholders and ``...`` match anything."""
    parts = re.split(r"(<[a-z ]+>|\.\.\.)", message.strip())
    return "".join(".+?" if p.startswith("<") or p == "..." else re.escape(p) for p in parts)


def _error(call) -> str:
    from contcore.errors import ContcoreError

    try:
        call()
    except ContcoreError as exc:
        return str(exc)
    raise AssertionError(f"{call} raised nothing")


def _actual_messages(tmp_path):
    """The messages contcore raises for each row, keyed like the rows of the table."""
    import errno
    import json
    import os
    import shutil

    import numpy as np

    from contcore import Settings, Study
    from contcore.storage import write_error

    from tests.reliability.models import fold_problem

    pristine = tmp_path / "pristine"
    Study(pristine).run("a", fold_problem(), ("p",), bounds={"p": (0.5, 2.0)}, uz={"p": [1.5]},
                        settings=Settings(h0=0.1, hmax=0.2))
    copies = iter(range(1000))

    def copy():
        folder = tmp_path / f"s{next(copies)}"
        shutil.copytree(pristine, folder)
        return folder, folder / "a" / json.loads((folder / "a" / "run.json").read_text())["data"]

    def damaged(change):
        folder, data = copy()
        change(folder, data)
        return _error(lambda: Study(folder).load("a"))

    def edit(path, change):
        obj = json.loads(path.read_text())
        change(obj)
        path.write_text(json.dumps(obj))

    def truncate(path):
        path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])

    def short_column(data):
        path = data / "chunk-000001.npz"
        with np.load(path) as arrays:
            content = {k: arrays[k] for k in arrays.files}
        content["col:p"] = content["col:p"][:-1]
        np.savez(path, **content)

    def pickled(data):
        payload = np.empty(1, dtype=object)
        payload[0] = {"a": 1}
        np.savez(data / "points" / "2.npz", u=payload, tangent=np.zeros(2))

    def link_out(folder, data):
        os.rename(data, tmp_path / f"outside-{folder.name}")
        os.symlink(tmp_path / f"outside-{folder.name}", data)

    def writer_lock():
        folder, _ = copy()
        with Study(folder).writing():
            return _error(lambda: Study(folder).run("b", fold_problem(), ("p",)))

    def study_calls():
        folder, _ = copy()
        study = Study(folder)
        (folder / "attractors").mkdir()
        return [_error(lambda name=name: study.run(name, fold_problem(), ("p",)))
                for name in ("../escape", "study.json", "a", "attractors")]

    def schema_1():
        folder, _ = copy()
        edit(folder / "study.json", lambda m: m.__setitem__("schema", 1))
        return _error(lambda: Study(folder).run("b", fold_problem(), ("p",)))

    def folder_arguments():
        (tmp_path / "file.txt").write_text("x")
        return [_error(lambda: Study(tmp_path / "file.txt")), _error(lambda: Study(tmp_path / "n", save_every=0)),
                _error(lambda: Study(42))]

    manifest = lambda change: damaged(lambda f, d: edit(f / "a" / "run.json", change))  # noqa: E731
    return {
        "test_truncated_npz_is_refused[...]": [damaged(lambda f, d: truncate(d / "chunk-000001.npz"))],
        "test_truncated_manifest_is_refused": [damaged(lambda f, d: (f / "a" / "run.json").write_text("{\n"))],
        "test_missing_point_file_is_named": [damaged(lambda f, d: (d / "points" / "2.npz").unlink())],
        "test_edited_manifest_is_refused[...]": [
            manifest(lambda m: m.__setitem__("n_points", 3)),
            manifest(lambda m: m["special_points"][0].__setitem__("index", 10_000)),
            manifest(lambda m: m.pop("status")),
            manifest(lambda m: m.__setitem__("active", "p")),
            manifest(lambda m: m["special_points"][0].__setitem__("label", "one")),
        ],
        "test_column_of_wrong_length_is_refused": [damaged(lambda f, d: short_column(d))],
        "[newer-schema]": [manifest(lambda m: m.__setitem__("schema", 99))],
        "[foreign-json]": [
            manifest(lambda m: m.pop("schema")),
            _error(lambda: Study(damaged_folder(copy, lambda f: (f / "graph.json").write_text(
                json.dumps({"schema": 2, "nodes": "x"}))))),
            _error(lambda: Study(damaged_folder(copy, lambda f: edit(
                f / "graph.json", lambda g: g["nodes"][0].__setitem__("id", "../x"))))),
        ],
        "test_raw_pickle_is_refused_and_not_executed": [damaged(lambda f, d: pickled(d))],
        "test_study_rejects[run-name]": study_calls(),
        "test_a_second_writer_is_refused_naming_the_holder": [writer_lock()],
        "test_a_link_out_of_the_study_is_refused_on_load[...]": [damaged(link_out)],
        "test_full_disk_leaves_a_loadable_run_marked_failed": [
            str(write_error(tmp_path / "x.npz", OSError(errno.EFBIG, os.strerror(errno.EFBIG))))],
        "test_read_only_folders_are_a_named_error": [
            str(write_error(tmp_path / "x.npz", OSError(errno.EACCES, os.strerror(errno.EACCES))))],
        "test_study_folder_rejects[...]": folder_arguments(),
        "tests/contcore/test_study.py::test_schema_1_study_is_read_but_not_written": [schema_1()],
    }


def damaged_folder(copy, change):
    folder, _ = copy()
    change(folder)
    return folder


# rows whose messages belong to Study.resume and its rebuilders, checked by their own tests
NOT_CHECKED_HERE = {"test_rebuild_spec_naming_a_foreign_module_is_not_imported[...]", "test_study_rejects[...]"}


def test_study_folder_messages_are_the_documented_ones(tmp_path):
    rows = _study_table()
    actual = _actual_messages(tmp_path)
    assert len(rows) >= 17
    assert sorted(key for key, _ in rows if key not in NOT_CHECKED_HERE) == sorted(actual)
    for key, documented in rows:
        if key in NOT_CHECKED_HERE:
            continue
        assert len(documented) == len(actual[key]), (key, documented)
        for doc_message, message in zip(documented, actual[key]):
            assert re.search(_pattern(doc_message), message), (key, doc_message, message)
