"""Atomic, pickle-free reading and writing of study files.

Layout of a study folder (schema version :data:`SCHEMA`)::

    study.json            list of runs, schema version
    graph.json            branch graph (networkx node-link data)
    <run>/run.json        manifest: name, problem, parameters, status, message, special points
    <run>/branch.npz      columns ("col:<name>") and all solutions ("solutions", "offsets")
    <run>/points/<label>.npz   one labelled point: u, tangent, "col:*", "meta:*"
"""

from __future__ import annotations

import json
import os
import tempfile
import zipfile
from pathlib import Path

import numpy as np

from contcore.errors import StorageError

SCHEMA = 1


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and ``os.replace``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_json(path: Path, obj) -> None:
    """Atomically write ``obj`` as indented JSON."""
    atomic_write_bytes(path, (json.dumps(obj, indent=2, sort_keys=False, allow_nan=True) + "\n").encode())


def read_json(path: Path, schema: bool = True) -> dict:
    """Read a JSON manifest; a :class:`StorageError` says which file and why."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise StorageError(f"{path}: file is missing; the study folder is incomplete") from None
    except OSError as exc:
        raise StorageError(f"{path}: cannot be read ({exc})") from None
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as exc:
        raise StorageError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno}); "
                           "the file was edited or truncated") from None
    if not isinstance(obj, dict):
        raise StorageError(f"{path}: expected a JSON object, found {type(obj).__name__}")
    if schema:
        version = obj.get("schema")
        if not isinstance(version, int):
            raise StorageError(f"{path}: no integer 'schema' field; not a contcore file")
        if version > SCHEMA:
            raise StorageError(
                f"{path}: written with schema version {version}, this contcore reads up to "
                f"{SCHEMA}; upgrade contcore to read it"
            )
    return obj


def write_npz(path: Path, arrays: dict) -> None:
    """Atomically write arrays to an ``.npz`` file (no object arrays)."""
    import io

    buf = io.BytesIO()
    clean = {}
    for key, value in arrays.items():
        arr = np.asarray(value)
        if arr.dtype == object:
            raise StorageError(f"refusing to store object array {key!r} (pickles are not used)")
        clean[key] = arr
    np.savez(buf, **clean)
    atomic_write_bytes(path, buf.getvalue())


def read_npz(path: Path, required=()) -> dict:
    """Read every array of an ``.npz`` without pickles; check ``required`` keys."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except FileNotFoundError:
        raise StorageError(f"{path}: file is missing; the study folder is incomplete") from None
    except (zipfile.BadZipFile, ValueError, EOFError, OSError, KeyError) as exc:
        raise StorageError(f"{path}: corrupt or not an npz archive ({exc}); "
                           "restore it or rerun the run") from None
    missing = [k for k in required if k not in arrays]
    if missing:
        raise StorageError(f"{path}: missing arrays {missing}; the file is not a contcore {path.name}")
    return arrays
