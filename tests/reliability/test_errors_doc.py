"""docs/errors.md names a test for every row: each named test must exist."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_every_test_named_in_the_error_table_exists():
    doc = (ROOT / "docs" / "errors.md").read_text()
    modules = {path.stem for path in (ROOT / "tests").rglob("test_*.py")}
    named = set(re.findall(r"\b(test_[a-z0-9_]+)\b", doc)) - modules
    defined = set()
    for path in (ROOT / "tests").rglob("test_*.py"):
        defined.update(re.findall(r"^def (test_[a-z0-9_]+)\(", path.read_text(), flags=re.M))
    assert len(named) >= 30
    assert sorted(named - defined) == []
