"""The shell's recipes, registered by contcore_recipes for the defaults the shell declares
(``contcore_problem_defaults``).

The registered ``frc-po`` runs on a coarse mesh at small forcing, below resonance, where the
response at the loaded point is linear to within ``(eps F)^2`` effects: its ``amp.z_out1``
column at the ends of the window must match the linear forced response
``|(K - Omega^2 M + i Omega C)^{-1} eps F|`` of the full model (a sparse direct solve,
independent of the SSM pipeline; measured 1.1e-5 relative at 144 rad/s).  ``z_out2`` (panel
centre, a node of mode 1) is not checked this way: there the 2 Omega response driven
quadratically through the 1:2 resonance exceeds the linear one even at ``eps = 1e-4``.
"""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve

from contcore import plugin_manager
from contcore.study import Study
import contcore_recipes.plugin
from contcore_shell import plugin
from contcore_shell.shell_model import shell

COARSE = {"n_width": 4, "n_length": 8}


def _recipes():
    pm = plugin_manager.get_plugin_manager(load_entry_points=False, plugins=[plugin, contcore_recipes.plugin])
    return plugin_manager.recipes(pm)


def test_declared_defaults_give_the_shell_the_frc_recipes():
    recipes = _recipes()
    assert {("shell", "frc-po"), ("shell", "frc-qo")} <= set(recipes)
    assert {problem for problem, _ in recipes} == {"shell"}


def test_recipe_settings_reject_unknown_names(tmp_path):
    with pytest.raises(ValueError, match="unknown setting"):
        _recipes()[("shell", "frc-po")].run(Study(tmp_path), thickness_mm=10)


def _linear_amplitude(system, Omega):
    dynamic = sp.csc_matrix(system.K - Omega**2 * system.M + 1j * Omega * system.C)
    x = spsolve(dynamic, system.eps * system.forcing.complex_amplitude())
    return abs(x[system.outputs["z_out1"]])


def test_frc_po_recipe_matches_the_linear_response_at_small_forcing(tmp_path):
    study = Study(tmp_path)
    settings = {**COARSE, "eps": 1e-4, "order": 3, "Omega": (144.0, 145.0)}
    assert _recipes()[("shell", "frc-po")].run(study, **settings) == ["frc_po"]
    branch = study.load("frc_po")
    system = shell(**COARSE, eps=1e-4)
    omega = branch.column("Omega")
    assert omega[0] == pytest.approx(144.0) and omega[-1] == pytest.approx(145.0)
    for k in (0, -1):
        linear = _linear_amplitude(system, omega[k])
        assert branch.column("amp.z_out1")[k] == pytest.approx(linear, rel=1e-4)
