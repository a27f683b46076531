"""The one-writer lock of a study folder.

A process that writes a study holds an exclusive ``flock`` on ``<study>/study.lock`` and
records its pid, host and start time in it; a second writer is refused with
:class:`contcore.errors.StudyLockedError` naming the holder.  The kernel drops the lock when
the holder exits, however it exits (SIGKILL included), so a stale lock file never blocks
anyone.  Readers take no lock: they see the last committed manifest of every run.
"""

from __future__ import annotations

import datetime as _dt
import fcntl
import json
import os
import socket
from pathlib import Path

from contcore.errors import StudyLockedError
from contcore.storage import write_error

LOCK_NAME = "study.lock"


class StudyLock:
    """The writer lock of one study; re-entrant within its owner (nested writes)."""

    def __init__(self, folder: Path):
        self.folder = Path(folder)
        self.path = self.folder / LOCK_NAME
        self._fd = None
        self._depth = 0

    @property
    def held(self) -> bool:
        """Whether this object holds the lock now."""
        return self._fd is not None

    def acquire(self) -> None:
        """Take the lock or raise :class:`StudyLockedError` naming its holder."""
        if self._fd is not None:
            self._depth += 1
            return
        try:
            # O_NOFOLLOW: a planted link must not make the lock create a file elsewhere;
            # 0o666 is narrowed by the umask like every other study file
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o666)
        except OSError as exc:
            raise write_error(self.path, exc) from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _describe(fd)
            os.close(fd)
            raise StudyLockedError(
                f"study {self.folder} is being written by {holder}; wait until that run ends "
                "(or stop it), or write to another folder"
            ) from None
        record = {"pid": os.getpid(), "host": socket.gethostname(),
                  "since": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")}
        try:
            os.ftruncate(fd, 0)
            os.pwrite(fd, (json.dumps(record) + "\n").encode(), 0)
        except OSError as exc:
            os.close(fd)
            raise write_error(self.path, exc) from None
        self._fd, self._depth = fd, 1

    def release(self) -> None:
        """Give the lock back once every nested :meth:`acquire` was released."""
        if self._fd is None:
            return
        self._depth -= 1
        if self._depth:
            return
        fd, self._fd = self._fd, None
        try:
            os.ftruncate(fd, 0)
        except OSError:
            pass  # the holder record is only informative; the flock is what excludes
        fcntl.flock(fd, fcntl.LOCK_UN)
        os.close(fd)

    def holder(self) -> str | None:
        """Who writes the study now (``"pid P on host H since T"``), or ``None``."""
        if self._fd is not None:
            return f"this process (pid {os.getpid()})"
        try:
            fd = os.open(self.path, os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC)
        except OSError:
            return None
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
            except BlockingIOError:
                return _describe(fd)
            fcntl.flock(fd, fcntl.LOCK_UN)
            return None
        finally:
            os.close(fd)

    def __del__(self):
        if self._fd is not None:
            os.close(self._fd)


def _describe(fd: int) -> str:
    try:
        record = json.loads(os.pread(fd, 4096, 0).decode() or "{}")
        return f"pid {int(record['pid'])} on host {record['host']} since {record['since']}"
    except (OSError, ValueError, KeyError, TypeError):
        return "another process (it has not written its pid yet)"

