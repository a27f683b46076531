"""The example of docs/ssm.md runs and reproduces the closed form it prints."""

import contextlib
import io
import re
from pathlib import Path

DOC = Path(__file__).resolve().parents[3] / "docs" / "ssm.md"


def test_documented_example_matches_closed_form():
    code = re.search(r"```python\n(.*?)```", DOC.read_text(), re.S).group(1)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(DOC), "exec"), {})
    assert float(out.getvalue()) < 1e-12
