"""The example package of docs/writing_plugins.md is extracted, registered and run."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest

import contcore
from contcore.plugin_manager import problems, recipes

DOC = Path(__file__).resolve().parents[2] / "docs" / "writing_plugins.md"


def extract_files(text: str) -> dict:
    """``{file name: source}`` of the fenced python blocks starting with ``# file: NAME``."""
    blocks = re.findall(r"```python\n# file: (\S+)\n(.*?)```", text, flags=re.S)
    return {name: source for name, source in blocks}


@pytest.fixture(scope="module")
def package(tmp_path_factory):
    files = extract_files(DOC.read_text())
    assert list(files) == ["contcore_cubic.py"]
    path = tmp_path_factory.mktemp("doc_package") / "contcore_cubic.py"
    path.write_text(files["contcore_cubic.py"])
    spec = importlib.util.spec_from_file_location("contcore_cubic", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def study(package, tmp_path_factory):
    pm = contcore.get_plugin_manager(load_entry_points=False, plugins=[package])
    study = contcore.Study(tmp_path_factory.mktemp("duffing"))
    assert recipes(pm)[("duffing", "frc-level")].run(study, level=0.3) == ["frc_level"]
    return study


def test_the_problem_is_registered_with_its_defaults(package):
    pm = contcore.get_plugin_manager(load_entry_points=False, plugins=[package])
    entry = problems(pm)["duffing"]
    assert entry.outputs == ("x",) and entry.parameters["gamma"] == 0.4
    assert entry.build().n == 1


def test_bad_parameter_names_the_argument(package):
    with pytest.raises(contcore.ProblemSpecError, match="zeta"):
        package.duffing(zeta=0.0)


def test_peak_amplitude_matches_first_order_averaging(study):
    # averaging of x'' + 2 zeta x' + x + gamma x^3 = eps F cos: the peak response is
    # a = eps F / (2 zeta) = 0.5 at Omega = 1 + 3 gamma a^2 / 8 = 1.0375 (error O(a^2 gamma))
    branch = study.load("frc_level")
    k = int(np.argmax(branch.columns["amp.x"]))
    assert branch.columns["amp.x"][k] == pytest.approx(0.5, rel=0.03)
    assert branch.columns["Omega"][k] == pytest.approx(1.0 + 3 * 0.4 * 0.25 / 8, abs=3e-3)
    assert len(branch.special("SN")) == 2  # the hardening fold pair


def test_level_crossings_are_labelled_where_the_modal_amplitude_crosses(study):
    branch = study.load("frc_level")
    labelled = {p.index for p in branch.special_points}
    radius = np.array([np.hypot(u[0], u[1]) for k, u in enumerate(branch.solutions) if k not in labelled])
    crossings = int(np.sum(np.diff(np.sign(radius - 0.3)) != 0))  # recounted on the plain points
    uz = branch.special("UZ")
    assert len(uz) == crossings >= 2
    for point in uz:
        assert np.hypot(point.u[0], point.u[1]) == pytest.approx(0.3, abs=1e-7)
