"""The periodic-orbit interface example of docs/periodic_orbits.md runs, and each method's
orbit agrees with the closed form it prints the errors to."""

import contextlib
import io
import re
from pathlib import Path

DOC = Path(__file__).resolve().parents[3] / "docs" / "periodic_orbits.md"


def test_every_method_gives_the_closed_form_orbit_through_the_interface():
    code = re.search(r"```python\n# the periodic-orbit interface\n(.*?)```", DOC.read_text(), re.S).group(1)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(DOC), "exec"), {})
    errors = {line.split()[0]: [float(e) for e in line.split()[1:]] for line in out.getvalue().splitlines()}
    assert list(errors) == ["collocation", "shooting", "krylov-shooting", "harmonic-balance"]
    # period, initial state, multipliers: collocation, shooting and harmonic balance to rounding; 200 Newmark
    # steps per period to their O(h^2) error (measured 1.1e-4 and 1.8e-4)
    assert max(errors["collocation"] + errors["shooting"] + errors["harmonic-balance"]) < 1e-10
    assert max(errors["krylov-shooting"]) < 5e-4
