"""Progress lines for logs: one every N seconds with run, step, parameters, step size, points."""

import io
import types

from contcore.progress import Progress


class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def fake_run(name="frc_po", specials=(), bounds=None):
    return types.SimpleNamespace(name=name, active=("Omega",), bounds=bounds or {"Omega": (0.7, 1.1)},
                                 special_points=[types.SimpleNamespace(kind=k) for k in specials])


def point(omega, step=0.05):
    return types.SimpleNamespace(params={"Omega": omega, "eps": 0.01}, step=step)


def test_a_log_gets_one_line_every_period_with_the_state_of_the_run():
    stream, clock = io.StringIO(), Clock()
    progress = Progress(stream, every=10.0, clock=clock)
    run = fake_run(specials=("EP", "SN"))
    for k in range(100):  # 100 points over 49.5 s
        clock.now = 0.5 * k
        progress(run, point(0.7 + 0.002 * k))
    lines = stream.getvalue().splitlines()
    assert len(lines) == 5  # at 0, 10, 20, 30, 40 s
    assert lines[1].startswith("frc_po: step 21  Omega=0.74  ds=0.05  special points [EP 1, SN 1]")


def test_a_run_sweeping_a_known_window_gets_an_estimate_of_the_time_left():
    stream, clock = io.StringIO(), Clock()
    progress = Progress(stream, every=10.0, clock=clock)
    run = fake_run()
    progress(run, point(0.7))
    clock.now = 10.0
    progress(run, point(0.8))  # a quarter of the window in 10 s: 30 s left
    assert stream.getvalue().splitlines()[-1].endswith("ETA 30 s to Omega=1.1")


def test_a_run_started_inside_its_window_gets_no_estimate():
    stream, clock = io.StringIO(), Clock()
    progress = Progress(stream, every=1.0, clock=clock)
    run = fake_run("frc_qo")
    progress(run, point(0.98))
    clock.now = 5.0
    progress(run, point(1.0))
    assert "ETA" not in stream.getvalue()


def test_a_terminal_gets_one_redrawn_line():
    class Tty(io.StringIO):
        def isatty(self):
            return True

    stream = Tty()
    progress = Progress(stream, every=10.0, clock=Clock())
    for k in range(3):
        progress(fake_run(), point(0.7 + 0.01 * k))
    progress.done()
    assert stream.getvalue().count("\r") == 3 and stream.getvalue().endswith("\n")
