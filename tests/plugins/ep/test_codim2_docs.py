"""The example of docs/two_parameter.md runs and its assertions hold."""

import re
from pathlib import Path

DOC = Path(__file__).resolve().parents[3] / "docs" / "two_parameter.md"


def test_two_parameter_doc_example_runs():
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)
    assert len(blocks) == 1
    exec(compile(blocks[0], str(DOC), "exec"), {})
