"""SIGINT / SIGTERM during a real periodic-orbit run (a subprocess) leave a resumable study.

The run continues the cycles ``|z| = sqrt(mu)`` of the Hopf normal form (collocation,
``ntst = 20``) with a UZ label every 0.001 in ``mu``.  The process is signalled once several
points are on disk; the folder must then load, hold only exact cycles, say why it stopped,
and resume from its last labelled point onto the same family.
"""

import json
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from contcore import Study
from contcore_po import periodic_orbit_at

from tests.reliability.models import HOPF, cycle_radius_error

ROOT = Path(__file__).resolve().parents[2]

RUN = textwrap.dedent("""
    import sys
    import numpy as np
    sys.path[:0] = {paths!r}
    from contcore import Settings, Study
    from tests.reliability.models import hopf_cycles

    study = Study(sys.argv[1], save_every=1)
    print("started", flush=True)
    study.run("cycles", hopf_cycles(), ("mu", "T"), bounds={{"mu": (0.01, 4.0)}},
              uz={{"mu": np.round(np.arange(0.041, 4.0, 0.001), 3)}},
              settings=Settings(h0=5e-3, hmax=5e-3, max_steps=100000, directions=(1,)))
""")

def _sigint_as_in_a_terminal():
    """Ctrl-C reaches the child as in a terminal: pytest started in the background of a
    non-interactive shell inherits SIGINT ignored (POSIX), which the child would inherit and
    a run rightly keeps ignored."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)



def _points_on_disk(folder: Path) -> int:
    try:
        return json.loads((folder / "cycles" / "run.json").read_text())["n_points"]
    except (FileNotFoundError, json.JSONDecodeError, KeyError):
        return 0


def _interrupted_study(tmp_path, sig) -> Study:
    script = tmp_path / "run.py"
    script.write_text(RUN.format(paths=[str(ROOT), str(ROOT / "plugins"), str(ROOT / "problems")]))
    folder = tmp_path / "s"
    proc = subprocess.Popen([sys.executable, str(script), str(folder)], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_sigint_as_in_a_terminal)
    try:
        assert proc.stdout.readline().strip() == "started", proc.stderr.read()
        deadline = time.monotonic() + 60
        while _points_on_disk(folder) < 25 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.05)
        assert proc.poll() is None, proc.stderr.read()
        proc.send_signal(sig)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    return Study(folder)


@pytest.fixture(scope="module", params=[signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def interrupted(request, tmp_path_factory):
    study = _interrupted_study(tmp_path_factory.mktemp(request.param.name), request.param)
    return request.param, study, study.load("cycles")


def test_signal_is_recorded_as_the_reason(interrupted):
    sig, study, branch = interrupted
    reason = "terminated by SIGTERM" if sig == signal.SIGTERM else "interrupted by the user (Ctrl-C)"
    assert branch.status == "stopped" and branch.ends == (sig.name,)
    assert branch.message.endswith(reason)
    assert study.graph.nodes["cycles"]["status"] == "stopped"
    assert study.status_text("cycles") == f"stopped ({sig.name})"


def test_saved_points_are_the_exact_cycles(interrupted):
    _, _, branch = interrupted
    assert branch.n_points >= 25
    assert cycle_radius_error(branch) < 1e-9
    np.testing.assert_allclose(branch.columns["T"], 2 * np.pi, atol=1e-9)
    assert np.all(np.diff(branch.columns["mu"]) > 0)


def test_labelled_points_have_their_files(interrupted):
    _, study, branch = interrupted
    kinds = [s.kind for s in branch.special_points]
    assert kinds[0] == "EP" and kinds.count("UZ") >= 1
    data = study.folder / "cycles" / study.manifest("cycles")["data"]
    assert len(branch.special_points) >= 2
    for s in branch.special_points:
        assert (data / "points" / f"{s.label}.npz").exists()
        np.testing.assert_array_equal(s.u, branch.solutions[s.index])


def test_resume_from_the_last_label_continues_the_family(interrupted):
    _, study, branch = interrupted
    last = branch.special_points[-1]
    resumed = study.resume("cycles", last.label, problem=lambda pt: periodic_orbit_at(HOPF, pt), max_steps=5)
    assert resumed.status == "stopped" and resumed.ends == ("max-steps",) and resumed.parent == ("cycles", last.label)
    # the start point and 5 steps, plus the UZ points located on the way
    assert resumed.n_points == 6 + len(resumed.special("UZ"))
    mu = resumed.columns["mu"]
    assert mu[0] == pytest.approx(last.params["mu"], abs=1e-12) and np.all(np.diff(mu) > 0)
    assert cycle_radius_error(resumed) < 1e-9
