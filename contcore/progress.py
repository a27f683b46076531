"""Progress of continuation runs for the command line: a status line or periodic log lines.

On an interactive terminal one line is redrawn after every accepted point; otherwise (a
log file, a pipe, a batch job) one line is written every ``every`` seconds, so a long run
shows it is alive.  Each line names the run, the step, the active parameters, the step size
``ds`` and the special points found so far; when the first active parameter has a bound it
is heading for (a run started at one end of its window, such as the ``Omega`` window of an
FRC-PO), the line adds an estimate of the time left to reach the other end, extrapolated
linearly from the parameter's progress so far.
"""

from __future__ import annotations

import sys
import time
from collections import Counter


class Progress:
    """The ``progress(run, point)`` callback of :class:`contcore.study.Study`.

    Parameters
    ----------
    stream : file
        Where to write (default ``sys.stderr``).
    every : float
        Seconds between lines when ``stream`` is not a terminal.
    clock : callable
        Monotonic time in seconds (tests pass a fake).
    """

    def __init__(self, stream=None, every: float = 10.0, clock=time.monotonic):
        self.stream = stream or sys.stderr
        self.every = float(every)
        self.clock = clock
        self.interactive = bool(getattr(self.stream, "isatty", lambda: False)())
        self._run = None
        self._start = {}
        self._last = None
        self._steps = 0
        self._open = False

    def __call__(self, run, point) -> None:
        now = self.clock()
        if run.name != self._run:
            self.done()
            self._run, self._steps, self._start = run.name, 0, {"time": now, "params": dict(point.params)}
            self._last = now - self.every if not self.interactive else now
        self._steps += 1
        if self.interactive:
            self.stream.write(f"\r{self.line(run, point, now)}\x1b[K")
            self._open = True
        elif now - self._last >= self.every:
            self.stream.write(self.line(run, point, now) + "\n")
            self._last = now
        else:
            return
        self.stream.flush()

    def line(self, run, point, now: float) -> str:
        """``frc_po: step 120  Omega=0.9312  ds=0.05  [SN 2, HB 1]  ETA 40 s to Omega=1.1``."""
        active = getattr(run, "active", ()) or tuple(point.params)
        params = "  ".join(f"{k}={point.params[k]:.6g}" for k in active if k in point.params)
        found = Counter(s.kind for s in getattr(run, "special_points", ()))
        specials = ", ".join(f"{k} {n}" for k, n in found.items()) or "none"
        text = f"{run.name}: step {self._steps}  {params}  ds={point.step:.3g}  special points [{specials}]"
        eta = self._eta(run, point, now)
        return text + (f"  {eta}" if eta else "")

    def _eta(self, run, point, now: float) -> str:
        """Time left until the first active parameter reaches the bound it moves towards."""
        active = getattr(run, "active", ())
        bounds = getattr(run, "bounds", {})
        if not active or active[0] not in bounds or active[0] not in self._start["params"]:
            return ""
        name = active[0]
        start, value = self._start["params"][name], point.params[name]
        lo, hi = bounds[name]
        # a known window: the run starts at one end and ends at the other (an FRC-PO); a run
        # started inside (an FRC-QO from HB1) ends where it ends, so no estimate is given
        tol = 1e-9 * max(abs(hi - lo), 1e-300)
        target = hi if abs(start - lo) <= tol else lo if abs(start - hi) <= tol else None
        if target is None or target == start:
            return ""
        fraction = (value - start) / (target - start)
        elapsed = now - self._start["time"]
        if not 0.02 <= fraction < 1.0 or elapsed <= 0:
            return ""
        left = elapsed * (1.0 - fraction) / fraction
        return f"ETA {_duration(left)} to {name}={target:g}"

    def done(self) -> None:
        """End the redrawn line of the current run (terminal only)."""
        if self._open:
            self.stream.write("\n")
            self.stream.flush()
            self._open = False


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"
