"""The code example of docs/problems/shell.md runs and gives the numbers it states."""

import re
from pathlib import Path

import numpy as np
import pytest

DOC = Path(__file__).resolve().parents[3] / "docs" / "problems" / "shell.md"


def test_documentation_example_runs_and_its_comments_hold():
    (code,) = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)
    namespace = {}
    exec(compile(code, str(DOC), "exec"), namespace)
    assert np.allclose(namespace["omega"], [149.2239, 298.7812], rtol=1e-6)
    assert namespace["coarse"].n == 240
    assert namespace["rise"] == pytest.approx(0.0408257, rel=1e-6)
    x, f = namespace["x"], namespace["f"]
    t2, t3 = namespace["t2"], namespace["t3"]
    assert np.linalg.norm(t2.evaluate(x) + t3.evaluate(x) - f) <= 1e-12 * np.linalg.norm(f)
