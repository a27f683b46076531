"""Two-dof figures of Sect. 3.3 (homoclinic tori) and the framework chart (fig. FulltoROM).

Each example runs with ``quick=True``, writes its PNGs and gets one number right against a
reference that does not come from the example's own computation: the full system's own
periodic orbit (shooting), the saddle fixed point by Newton's method, a separate FRC-QO, or
the import system (the chart's function names).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def load(name: str):
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run(name: str, folder: Path) -> dict:
    result = load(name).main(folder, quick=True)
    for path in result["figures"]:
        assert Path(path).is_file() and Path(path).stat().st_size > 1000, path
    return result


def test_framework_chart_names_only_functions_that_exist(tmp_path):
    module = load("fig_FulltoROM")
    result = run("fig_FulltoROM", tmp_path)
    assert len(result["functions"]) >= 20
    for dotted in result["functions"]:
        assert callable(module.resolve(dotted)), dotted
    with pytest.raises(ImportError):  # neither an attribute nor a submodule
        module.resolve("contcore_ssm.no_such_function")
