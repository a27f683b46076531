r"""Forced-response curves of periodic (FRC-PO) and quasi-periodic (FRC-QO) orbits.

FRC-PO: fixed points of the reduced model ``rom.cartesian`` (paper eq. red-nonauto-th in
Cartesian form) continued in ``Omega``; they are periodic orbits of the full system, their
SN points folds and their HB points Neimark-Sacker bifurcations of the full system.

FRC-QO: limit cycles of the reduced model born at an HB point, continued in ``Omega`` with
the period free; each is an invariant 2-torus of the full system.  The run ends where the
cycles collapse onto a fixed point again (typically the other HB point): the last cycles are
those whose peak-to-peak size falls below ``collapse`` (or ``collapse_fraction`` of the
largest), and the collapse point is extrapolated from them and matched with the FRC-PO's HB
points (:mod:`contcore_recipes.collapse`).
"""

from __future__ import annotations

import logging

from contcore.errors import ProblemSpecError
from contcore.settings import Settings
from contcore.study import Study
from contcore_ep import equilibrium_problem
from contcore_recipes.collapse import add_collapse_test, collapse_of, hopf_points
from contcore_recipes.options import QO_MAX_STEPS
from contcore_recipes.outputs import add_orbit_outputs, add_torus_outputs
from contcore_recipes.rebuilders import resumable

log = logging.getLogger(__name__)

PO_SETTINGS = Settings(h0=1e-2, hmin=1e-9, hmax=5e-2, max_steps=3000, directions=(1,), chord_probes=1)
QO_SETTINGS = Settings(h0=1e-2, hmin=1e-9, hmax=5.0, max_steps=QO_MAX_STEPS, directions=(1,), event_tol=1e-7)


def frc_po(study: Study, rom, omega_range, eps=None, name: str = "frc_po",
           settings: Settings | None = None, outputs=None, parent=None, uz=None, stop=None):
    """Continue ROM fixed points over ``Omega in omega_range`` at forcing ``eps``.

    ``uz`` (``{name: values}`` of a parameter or an output such as ``amp.x1``) labels UZ
    points, ``stop`` (parameters) ends the run there.  Returns the
    :class:`~contcore.branch.Branch`, with ``amp.<output>`` columns of the full system's
    periodic orbits.
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    lo, hi = map(float, omega_range)
    if not lo < hi:
        raise ProblemSpecError(f"`omega_range` must be increasing, got {omega_range}")
    eps = rom.eps if eps is None else float(eps)
    x0 = rom.initial_fixed_point(lo, eps)
    problem = equilibrium_problem(rom.cartesian, x0, [lo, eps], name=f"{rom.system.name}:rom-ep")
    return study.run(name, add_orbit_outputs(problem, rom, outputs, omega_range=(lo, hi)), ("Omega",), bounds={"Omega": (lo, hi)},
                     settings=settings or PO_SETTINGS, parent=parent, uz=uz, stop=stop)


def frc_qo(study: Study, rom, po_run: str, hb: int = 0, omega_range=None, name: str = "frc_qo",
           settings: Settings | None = None, ntst: int = 60, amplitude: float = 1e-3,
           collapse: float | None = None, collapse_fraction: float = 0.05, outputs=None, uz=None, stop=None):
    """Continue the ROM limit cycles born at HB point number ``hb`` of run ``po_run``.

    Parameters
    ----------
    hb : int
        Which HB point of ``po_run`` (0 = the first in label order, HB1).
    omega_range : (float, float) or None
        ``Omega`` bounds (default: those of ``po_run``).
    amplitude : float
        Size of the first cycle.
    collapse : float or None
        End the run (EP) where the cycle's peak-to-peak size drops below this (default
        ``amplitude / 2``): the cycles have shrunk back onto a fixed point.
    collapse_fraction : float
        Also end it where the size falls below this fraction of the largest size so far.
        Where the run ends there, the collapse point (the ``Omega`` of zero size, extrapolated
        from the last cycles) is recorded in the EP's columns and matched with the HB points
        of ``po_run`` (:func:`contcore_recipes.collapse.collapse_of` reads it; logged).
    uz, stop : dict or None
        User values (parameters or outputs such as ``amp.x1``) labelled UZ; parameter values
        that end the run.
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    po = study.load(po_run)
    hbs = po.special("HB")
    if hb >= len(hbs):
        raise ProblemSpecError(f"run {po_run!r} has {len(hbs)} HB points; `hb` = {hb} does not exist")
    point = hbs[hb]
    field = rom.cartesian
    bounds = omega_range or tuple(po.settings["bounds"]["Omega"])

    hopf = hopf_points(po)

    def extend(problem):
        return add_torus_outputs(add_collapse_test(problem, field.dim, collapse or amplitude / 2,
                                                   collapse_fraction, hopf=hopf), rom, outputs, omega_range=bounds)

    branch = study.continue_from(po_run, point.label, name=name, active=("Omega", "T"), extend=extend,
                                 options={"field": field, "amplitude": amplitude, "ntst": ntst},
                                 bounds={"Omega": tuple(bounds)}, uz=uz or {}, stop=stop or {},
                                 settings=settings or QO_SETTINGS)
    end = collapse_of(branch)  # None where the run ended otherwise (bound, step count): its message says how
    if end is not None:
        (log.info if end.hopf is not None else log.warning)("run %s: %s", name, end.describe())
    return branch
