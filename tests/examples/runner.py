"""Load an example script by file name and run it in quick mode (examples are not a package)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def load(name: str):
    """The module ``examples/<name>.py``."""
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run(name: str, folder: Path) -> dict:
    """``main(folder, quick=True)`` of the example; every figure it returns is a real PNG."""
    result = load(name).main(folder, quick=True)
    for path in result["figures"]:
        assert Path(path).is_file() and Path(path).stat().st_size > 1000, path
    return result
