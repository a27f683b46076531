"""What a mechanical problem fixes for the paper's analyses: :class:`ProblemDefaults`.

A problem package declares one through the hook ``contcore_problem_defaults`` (declared in
:mod:`contcore.hookspecs`); any analyses package (the recipes of :mod:`contcore_recipes`)
then registers its analyses for that problem without the problem importing it.  The
defaults are a property of the model (its master modes, internal resonance, forcing window
and outputs), which is why they live in the model layer and not with the analyses.
"""

from __future__ import annotations

from typing import Callable

import attrs
from attrs import field, frozen

from contcore.errors import ProblemSpecError


#: The full-system simulators of :attr:`ProblemDefaults.integrator`.
INTEGRATORS = ("dop853", "newmark")


def _known_integrator(instance, attribute, value) -> None:
    if value not in INTEGRATORS:
        raise ProblemSpecError(f"ProblemDefaults of {instance.problem!r}: `integrator` = {value!r} is not known; "
                               f"use one of {', '.join(INTEGRATORS)}")


def _omega_values(value) -> tuple:
    """``at`` as a tuple of floats: one value or several."""
    return tuple(float(w) for w in (value if isinstance(value, (tuple, list)) else (value,)))


@frozen(kw_only=True)
class ProblemDefaults:
    """The defaults of a forced :class:`~contcore_model.MechanicalSystem` for its analyses.

    Parameters
    ----------
    problem : str
        Name of the registered :class:`~contcore.registry.ProblemEntry` these defaults belong to.
    build : callable
        ``build(**params) -> MechanicalSystem``, eq. (eom-second-full) of the paper.
    parameters : dict
        Default problem parameters (the keys ``contcore run --set`` may override).
    master, resonance : tuple of int
        Master modes of the spectral submanifold and their internal resonance
        (``omega_2 ≈ 2 omega_1`` for ``(1, 2)``).
    order : int
        Default expansion order of the SSM.
    omega_range : (float, float)
        Default forcing-frequency window ``Omega`` of the FRC, with a unique fixed point at
        its lower end (the FRC starts there from the linear response).
    outputs : tuple of str
        Outputs whose amplitudes ``amp.<output>`` every run records.
    full_frc : callable or None
        ``full_frc(study, system, omega_range, *, source, max_steps) -> run names``: how the
        full system's periodic orbits are computed (``None``: the analyses' default, forced
        collocation; a finite-element model passes its shooting).  ``source`` is the
        :class:`~contcore.rebuild.RebuildSpec` that re-creates ``system``: set it on the
        problems (their rebuild spec) so that every run can be resumed from a label;
        ``max_steps`` (``None``: the method's own) bounds the steps of each run.
    full_hb : callable or None
        ``full_hb(study, system, omega_range, *, source, harmonics, max_steps) -> run names``:
        the full system's periodic orbits by harmonic balance (``frc-po-full`` and ``validate``
        with ``method=hb``) in the problem's own setting: its number of harmonics when
        ``harmonics`` is ``None``, its steps, ends of the window and linear algebra (``None``:
        :func:`contcore_hb.frc_po_hb` with its defaults, both ends and ``H = 7``, which suits
        small models).
    gauge : str
        Default parametrisation gauge of the SSM: ``"ssmtool"`` (the paper's) or ``"normal-form"``.
    integrator : str
        How the analyses simulate the full system (the torus check of ``validate``):
        ``"dop853"``, adaptive Runge-Kutta on the first-order field (small, non-stiff models),
        or ``"newmark"``, the average-acceleration rule with a fixed number of steps per
        forcing period, the scheme of the shell's shooting (finite-element models, whose stiff
        high modes would hold an explicit method to steps far below the forcing period's).
    at : float or tuple of float
        ``Omega`` value(s) between the two HB points where simulating the reduced model
        reaches a stable cycle (a torus); the isola search starts there.
    per_analysis : dict
        ``{analysis: {"parameters": {...}, "omega_range": (lo, hi)}}``: where the paper runs one
        analysis away from the problem's defaults (two-dof: the homoclinic analysis ``tinf`` at
        ``eps = 0.03`` over ``0.8 <= Omega <= 1.3``, paper Sect. 3.3); see :meth:`for_analysis`.
    """

    problem: str
    build: Callable
    parameters: dict = field(factory=dict)
    master: tuple = (0, 1)
    resonance: tuple = (1, 2)
    order: int = 3
    omega_range: tuple = (0.7, 1.1)
    outputs: tuple = ()
    full_frc: Callable | None = None
    full_hb: Callable | None = None
    gauge: str = "ssmtool"
    integrator: str = field(default="dop853", validator=_known_integrator)
    at: tuple = field(default=(), converter=_omega_values)
    per_analysis: dict = field(factory=dict)

    def for_analysis(self, name: str) -> "ProblemDefaults":
        """These defaults with analysis ``name``'s own parameter values and ``Omega`` window."""
        own = self.per_analysis.get(name, {})
        return attrs.evolve(self, parameters={**self.parameters, **own.get("parameters", {})},
                            omega_range=tuple(own.get("omega_range", self.omega_range)), per_analysis={})
