"""The two-dof recipes as the problem registers them reduce in the paper's gauge (issue #14).

``contcore run two-dof frc-po`` (and ``frc-qo``, ``pd-curves``, ``sn-curves``, ``tinf``) must
build SSMTool's reduced model (``gauge="ssmtool"``) unless ``--set gauge=normal-form`` says
otherwise: the paper's Omega_homo and eps_crit are reproduced in that gauge only
(docs/fidelity.md).  The entries are the ones the installed plugins register for the problem's
own declared defaults (``contcore_problem_defaults``), so a default changed in the problem, in
its per-analysis overrides or in the recipes is caught; the spy stops each run at its
reduction, so no continuation is run.
"""

import pytest

import contcore_recipes.registry as registry
from contcore import Study, plugin_manager

RECIPES = ("frc-po", "frc-qo", "pd-curves", "sn-curves", "tinf")


class _Reduced(Exception):
    """Raised by the spy with the gauge of the model ``reduce`` returned."""


@pytest.fixture
def registered(monkeypatch):
    real = registry.reduce

    def spy(*args, **kwargs):
        raise _Reduced(real(*args, **kwargs).ssm.gauge)

    monkeypatch.setattr(registry, "reduce", spy)
    return plugin_manager.recipes(plugin_manager.get_plugin_manager())


@pytest.mark.parametrize("recipe", RECIPES)
def test_registered_recipe_reduces_in_the_papers_gauge_by_default(registered, recipe, tmp_path):
    with pytest.raises(_Reduced, match="^ssmtool$"):
        registered[("two-dof", recipe)].run(Study(tmp_path))


@pytest.mark.parametrize("recipe", RECIPES)
def test_registered_recipe_takes_the_other_gauge_when_set(registered, recipe, tmp_path):
    with pytest.raises(_Reduced, match="^normal-form$"):
        registered[("two-dof", recipe)].run(Study(tmp_path), gauge="normal-form")
