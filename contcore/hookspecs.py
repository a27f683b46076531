"""Every pluggy hook of contcore, declared once.

Plugins and problem packages implement any subset of these with
``@contcore.hookimpl``; an implementation may accept fewer arguments than the spec.
Packages are found through the entry-point group ``contcore``.
"""

from __future__ import annotations

import pluggy

PROJECT = "contcore"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


@hookspec
def contcore_register_toolboxes():
    """Return a list of :class:`contcore.registry.ToolboxEntry`.

    Called when the plugin manager lists what is installed. A toolbox is a plugin that
    composes kernel pieces (equilibria, collocation, periodic orbits, ...). All results
    are collected.
    """


@hookspec
def contcore_register_problems():
    """Return a list of :class:`contcore.registry.ProblemEntry`.

    Each entry names a problem (``two-dof``, ``beam``, ...) and a factory building it
    from keyword parameters. All results are collected; duplicate names are an error.
    """


@hookspec
def contcore_problem_defaults():
    """Return a list of a problem package's declared analysis defaults (``ProblemDefaults``).

    A problem declares here what it fixes for the analyses run on it (for a mechanical
    problem :class:`contcore_model.ProblemDefaults`: master modes, resonance, window,
    outputs), one object per problem with a ``problem`` attribute naming its
    :class:`~contcore.registry.ProblemEntry`.  The kernel reads nothing else of them: it
    passes them all to :func:`contcore_register_recipes`, so an analyses package registers
    its recipes for every problem that declares defaults and no problem imports an
    analyses package.  All results are collected; two declarations for one problem are an
    error.
    """


@hookspec
def contcore_register_recipes(problem_defaults):
    """Return a list of :class:`contcore.registry.RecipeEntry`.

    A recipe is a named analysis of one problem (``frc-po``, ``frc-qo``, ...) that writes
    a set of runs into a study. ``problem_defaults`` is the tuple of every object returned
    by :func:`contcore_problem_defaults`; an implementation that registers recipes for
    given problems only may leave the argument out. All results are collected.
    """


@hookspec
def contcore_register_executors():
    """Return a list of :class:`contcore.registry.ExecutorEntry`.

    An executor factory returns an object with the ``concurrent.futures.Executor``
    interface. All results are collected.
    """


@hookspec
def contcore_register_rebuilders():
    """Return a list of :class:`contcore.registry.RebuilderEntry`.

    A rebuilder re-creates a problem (or one function added to it) from a labelled point and
    the JSON keyword arguments its run saved (:mod:`contcore.rebuild`); ``Study.resume``
    looks rebuilders up by name and never imports anything a study file names.  All results
    are collected; duplicate names are an error.
    """


@hookspec(firstresult=True)
def contcore_branch_switch(point, rebuild, active, run_active, plugins, options):
    """Return a :class:`contcore.restart.BranchSwitch` for the branch leaving ``point``, or ``None``.

    Called by :func:`contcore.restart.continue_from` (``Study.continue_from``).  ``point`` is
    the labelled :class:`~contcore.branch.SpecialPoint`, ``rebuild`` the run's tuple of
    :class:`~contcore.rebuild.RebuildSpec` (base problem first; ``None`` if it saved none),
    ``active`` the parameters the caller asks for (the run's by default), ``run_active`` the
    run's, ``plugins`` the plugin manager (for :func:`contcore.rebuild.resolve`), ``options``
    the caller's switch options (``amplitude``, ``ntst``, ``field``, ...: from the command line,
    every ``contcore continue --set`` name that is not a setting), which a switch checks with
    :func:`contcore.restart.switch_options` (an unknown name is refused).  A plugin answers
    only for runs its own toolbox built (its rebuilder names ``rebuild[0]``) and point kinds
    it switches at; the first non-None result wins, and ``None`` from every plugin means a
    plain continuation of the run's problem.  An impossible request (a BP with a different
    number of active parameters) raises :class:`~contcore.errors.ProblemSpecError`.
    """
