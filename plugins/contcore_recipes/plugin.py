"""Registration of the recipes with the contcore plugin manager (entry point ``contcore``).

The recipes are an analyses layer: they register themselves, all ten, for every problem
that declares its :class:`contcore_model.ProblemDefaults` through the hook
``contcore_problem_defaults`` (:func:`contcore_recipes.registry.recipe_entries`); no
problem imports this package.  The rebuilders registered here are shared by all of them:
the field sources of the reduced and the full models, and the functions the recipes add to
toolbox problems, so that ``contcore resume`` rebuilds every run they write.
"""

from contcore import hookimpl
from contcore.registry import RebuilderEntry


@hookimpl
def contcore_register_recipes(problem_defaults):
    """The ten recipes of each problem whose declared defaults are a ``ProblemDefaults``.

    Defaults of another type (declared for other analyses packages) are not ours and are
    passed over.
    """
    from contcore_model import ProblemDefaults
    from contcore_recipes.registry import recipe_entries

    return [entry for defaults in problem_defaults if isinstance(defaults, ProblemDefaults)
            for entry in recipe_entries(defaults)]


@hookimpl
def contcore_register_rebuilders():
    """Field sources, the collapse test and the amplitude outputs of the recipes."""
    from contcore_recipes.collapse import rebuild_collapse_test
    from contcore_recipes.outputs import rebuild_full_orbit_outputs, rebuild_orbit_outputs, rebuild_torus_outputs
    from contcore_recipes.rebuilders import rebuild_full_field, rebuild_full_system, rebuild_rom

    return [
        RebuilderEntry(name="recipes.rom", build=rebuild_rom,
                       description="Cartesian field of a registered problem's SSM-reduced model"),
        RebuilderEntry(name="recipes.full-field", build=rebuild_full_field,
                       description="first-order field of a registered problem's full model"),
        RebuilderEntry(name="recipes.full-system", build=rebuild_full_system,
                       description="a registered problem's full model (harmonic balance, shooting)"),
        RebuilderEntry(name="recipes.collapse", build=rebuild_collapse_test,
                       description="FRC-QO end where the cycles collapse onto a fixed point"),
        RebuilderEntry(name="recipes.orbit-amplitudes", build=rebuild_orbit_outputs,
                       description="amp.<output> of the full system's periodic orbits from ROM fixed points"),
        RebuilderEntry(name="recipes.torus-amplitudes", build=rebuild_torus_outputs,
                       description="amp.<output> of the full system's tori from ROM cycles"),
        RebuilderEntry(name="recipes.full-orbit-amplitudes", build=rebuild_full_orbit_outputs,
                       description="amp.<output> of forced collocation orbits of the full system"),
    ]
