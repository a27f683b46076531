"""Shell figures of the paper's Sect. 5.3-5.4 and Appendix C: each runs with ``quick=True``.

Every test asserts a number of the example against something the example did not compute
itself: the published mesh of the paper, a Floquet multiplier from the variational equation
integrated along a stored cycle, the period of the parent PD point, the maxima of a continued
cycle integrated over its period, the paper's Lyapunov exponent, the full system's forward run.
The shell's reduced model (O(5), 1320 DOF) costs 10-20 s and its FRC-QO 30 s, so all but the
mesh test are ``slow`` (durations measured on the shared 2-core machine).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def run(name: str, folder: Path) -> dict:
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    result = module.main(folder, quick=True)
    for path in result["figures"]:
        assert Path(path).is_file() and Path(path).stat().st_size > 1000, path
    return result


def test_shell_schematic_is_the_papers_mesh(tmp_path):
    """Paper Sect. 5.1: 400 elements, n = 1320 DOF; outputs at (0.25 L, 0.5 H) and (0.5 L, 0.5 H)."""
    result = run("fig_system3", tmp_path)
    assert (result["n_elements"], result["n_dof"]) == (400, 1320)
    # 10 x 20 cells: 11 x 21 nodes, the 2 x 11 on the short ends carry the supports
    assert (result["n_nodes"], result["n_supported_nodes"]) == (231, 22)
    length, width = 2.0, 1.0
    assert result["marked"]["z_out1"][:2] == pytest.approx((0.5 * width, 0.25 * length), abs=1e-12)
    assert result["marked"]["z_out2"][:2] == pytest.approx((0.5 * width, 0.5 * length), abs=1e-12)
    assert result["marked"]["load"] == result["marked"]["z_out1"]  # the load acts at z_out1
