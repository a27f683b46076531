"""Entries that plugins and problem packages register through the hooks."""

from __future__ import annotations

from typing import Any, Callable

from attrs import field, frozen


@frozen(kw_only=True)
class ToolboxEntry:
    """A plugin that composes kernel pieces.

    Parameters
    ----------
    name : str
        Short name, e.g. ``"ep"`` or ``"po"``.
    description : str
        One line shown by ``contcore list``.
    special_points : tuple of str
        Special-point codes the toolbox can detect.
    """

    name: str
    description: str
    special_points: tuple[str, ...] = ()


@frozen(kw_only=True)
class ProblemEntry:
    """A problem package's system factory.

    Parameters
    ----------
    name : str
        The problem's name on the command line (``two-dof``).
    build : callable
        ``build(**params)`` returns the problem's system definition.
    description : str
        One line shown by ``contcore list``.
    parameters : dict
        Default values of every parameter ``build`` accepts.
    outputs : tuple of str
        Named outputs (e.g. ``("x1", "x2")``).
    units : dict
        Units of parameters and outputs shown on figure axes (``{"w": "m"}``); names
        without an entry are dimensionless or in the problem's own scaling.
    figure : (str, str) or ()
        Default ``(x, y)`` columns of ``contcore plot`` for this problem's studies (e.g.
        ``("Omega", "amp.x1")``); without them ``x`` is the first active parameter and ``y``
        must be given.
    demo : str
        The recipe ``contcore demo`` runs for this problem ("" for none).
    """

    name: str
    build: Callable[..., Any]
    description: str = ""
    parameters: dict[str, Any] = field(factory=dict)
    outputs: tuple[str, ...] = ()
    units: dict[str, str] = field(factory=dict)
    figure: tuple = field(default=(), converter=tuple)
    demo: str = ""


@frozen(kw_only=True)
class RecipeEntry:
    """A named analysis of one problem.

    ``run(study, **settings)`` writes its runs into ``study`` and returns them.
    ``check(settings)`` (if given) returns the settings converted to their declared types, or raises
    :class:`~contcore.errors.ProblemSpecError` naming the bad one, without computing
    anything (the command line calls it before it creates a study folder); ``help`` lists
    the problem's parameters and the recipe's options for ``run PROBLEM RECIPE --help``.
    """

    problem: str
    name: str
    run: Callable[..., Any]
    description: str = ""
    check: Callable[[dict], dict] | None = None
    help: str = ""


@frozen(kw_only=True)
class ExecutorEntry:
    """A factory ``make(workers)`` returning a ``concurrent.futures.Executor``."""

    name: str
    make: Callable[[int], Any]
    description: str = ""


@frozen(kw_only=True)
class RebuilderEntry:
    """A rebuilder a plugin registers through ``contcore_register_rebuilders``.

    Parameters
    ----------
    name : str
        Its name in rebuild specifications (``po.orbit``, ``recipes.collapse``).
    build : callable
        ``build(point, base, plugins, **kwargs)``: ``point`` is the labelled
        :class:`~contcore.branch.SpecialPoint` to start from, ``base`` the problem rebuilt so
        far (``None`` for the base problem, which must start at ``point.u``; a rebuilder of
        an added function returns ``base`` with the function added), ``plugins`` the plugin
        manager (to resolve nested specs, such as a vector field's, with
        :func:`contcore.rebuild.resolve`).
    description : str
        One line for ``contcore list``.
    """

    name: str
    build: Callable[..., Any]
    description: str = ""
