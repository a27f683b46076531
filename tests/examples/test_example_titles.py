"""The example scripts title their figures in the figure style of the CLI (contcore.plotting):
symbols in mathtext, as ``$\\epsilon$``, never the plain name ``eps = ``."""

import ast
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.py"))


def _title_texts(path: Path) -> list:
    """The string constants (f-string parts included) passed to ``set_title`` / ``suptitle``."""
    texts = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Call) and getattr(node.func, "attr", None) in ("set_title", "suptitle"):
            for arg in node.args:
                texts += [c.value for c in ast.walk(arg) if isinstance(c, ast.Constant) and isinstance(c.value, str)]
    return texts


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_titles_write_symbols_in_mathtext(path):
    plain = [t for t in _title_texts(path) if "eps =" in t or "Omega =" in t]
    assert not plain, f"{path.name}: titles with plain symbol names {plain}; write $\\epsilon$, $\\Omega$"
