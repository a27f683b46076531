"""Atomic, pickle-free reading and writing of study files.

Layout of a study folder (schema version :data:`SCHEMA`, see ``docs/storage.md``)::

    study.json                       schema version, list of runs
    graph.json                       branch graph (networkx node-link data)
    study.lock                       the writer's lock (pid, host) while a process writes
    <run>/run.json                   manifest, the commit point of every save
    <run>/<data>/chunk-<k>.npz       the points of save k: "solutions", "offsets", "order", "col:*"
    <run>/<data>/points/<label>.npz  one labelled point: u, tangent, "col:*", "meta:*"

Every file is written to a temporary file in its folder, flushed, ``fsync``ed, given the
permissions of the user's umask and moved into place with ``os.replace``; chunks and point
files are never rewritten, so a save costs the new points only and the manifest written last
is the one commit point.  ``OSError`` from the file system (full disk, file-size limit,
read-only folder) is raised as :class:`contcore.errors.StorageError` naming the file.
"""

from __future__ import annotations

import errno
import io
import json
import os
import tempfile
import zipfile
from pathlib import Path

import numpy as np

from contcore.errors import StorageError

#: format written by this contcore; schema 1 (one ``branch.npz`` per run) is read, not written
SCHEMA = 2
OLDEST_READABLE = 1

_FULL = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT}
_DENIED = {errno.EACCES, errno.EPERM, errno.EROFS}


def file_mode() -> int:
    """Permissions of a new file under the process umask (``0o666 & ~umask``)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def write_error(path: Path, exc: OSError) -> StorageError:
    """A :class:`StorageError` that says why ``path`` could not be written and what to do."""
    if exc.errno in _FULL:
        hint = "the disk is full or a file-size limit or quota was reached; free space, then resume the run"
    elif exc.errno in _DENIED:
        hint = "the folder is not writable; fix its permissions or write the study elsewhere"
    else:
        hint = "check the folder"
    return StorageError(f"{path}: cannot be written ({exc.strerror or exc}); {hint}")


def inside(root: Path, path: Path) -> Path:
    """``path`` with links resolved; a :class:`StorageError` if it leads out of ``root``.

    Run folders and files are reached through the study folder only: a symbolic link inside
    a study that points elsewhere is never followed, for reading or for writing.
    """
    real_root = os.path.realpath(root)
    real = os.path.realpath(path)
    if real != real_root and not real.startswith(real_root.rstrip(os.sep) + os.sep):
        raise StorageError(
            f"{path}: resolves to {real}, outside the study folder {real_root}; contcore follows "
            "no link out of a study: replace the link by the folder itself"
        )
    return Path(real)


def fsync_folder(folder: Path) -> None:
    """Make a rename in ``folder`` durable (the directory entry itself is flushed)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass  # some file systems refuse fsync on directories; the rename is still atomic
    finally:
        os.close(fd)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and ``os.replace``."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise write_error(path, exc) from None
    try:
        # mkstemp creates 0600: a shared study must be readable as the umask allows
        os.fchmod(fd, file_mode())
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(exc, OSError):
            raise write_error(path, exc) from None
        raise
    fsync_folder(path.parent)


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
    except (OSError, UnicodeDecodeError) as exc:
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
        if not isinstance(version, int) or isinstance(version, bool):
            raise StorageError(f"{path}: no integer 'schema' field; not a contcore file")
        if version > SCHEMA:
            raise StorageError(
                f"{path}: written with schema version {version}, this contcore reads up to "
                f"{SCHEMA}; upgrade contcore to read it"
            )
        if version < OLDEST_READABLE:
            raise StorageError(f"{path}: schema version {version} is not a contcore format")
    return obj


def write_npz(path: Path, arrays: dict) -> None:
    """Atomically write arrays to an ``.npz`` file (no object arrays)."""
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
