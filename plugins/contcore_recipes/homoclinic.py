r"""Homoclinic bifurcations of quasi-periodic orbits: cycles of a fixed large period.

Where a family of ROM limit cycles (tori of the full system) ends in a homoclinic orbit of
a saddle fixed point (a periodic orbit of the full system), its period ``T_s`` grows without
bound (paper Sect. 3.3, Fig. homo_x1, point A).  The curve of homoclinic bifurcations in
``(Omega, eps)`` is approximated by the cycles of one large fixed period (paper: ``T_s =
5000``; spec ssm.md §7.3 Fig. 8):

1. cycles are continued from an HB point of an FRC-PO run in ``Omega`` (period free) up to
   ``T = period``, where the run ends on the bound of ``T`` (an ``EP`` label at exactly that
   period; a ``Tinf`` label marks the same crossing);
2. from there :func:`contcore_po.fixed_period_family` frees ``(Omega, eps)`` with ``T``
   fixed.  An ``EX`` point of ``eps`` along the family is the critical forcing amplitude
   below which no homoclinic bifurcation exists (paper: ``eps_crit = 0.0232``).
"""

from __future__ import annotations

import logging

import attrs
import numpy as np

from contcore.errors import ProblemSpecError
from contcore.settings import Settings
from contcore.study import Study
from contcore_po.collocation.mesh_adaptation import MeshAdaptation
from contcore_ep import equilibrium_problem
from contcore_model import hopf_data
from contcore_po import fixed_period_family
from contcore_recipes.outputs import add_orbit_outputs, add_torus_outputs
from contcore_recipes.collapse import add_collapse_test, hopf_points
from contcore_recipes.frc import PO_SETTINGS
from contcore_recipes.rebuilders import resumable

log = logging.getLogger(__name__)

APPROACH_SETTINGS = Settings(h0=1e-2, hmin=1e-9, hmax=50.0, max_steps=4000, directions=(1,), event_tol=1e-7)
FAMILY_SETTINGS = Settings(h0=1e-3, hmin=1e-9, hmax=0.1, max_steps=400, directions=(1, -1))
#: mesh adaptation that keeps the collocation error below 1e-5 up to T_s = 5000 (two-dof, O(3));
#: a uniform 80-interval mesh there has an error of 3e-3 and spurious eps extrema
TINF_ADAPTATION = MeshAdaptation(tol=1e-6, ntst_min=10, ntst_max=300, every=5)


def frc_po_from_above(study: Study, rom, omega_range, *, eps=None, name: str = "frc_po",
                      settings: Settings | None = None, outputs=None):
    """FRC-PO like :func:`contcore_recipes.frc_po`, but started at the upper end of the window.

    At large ``eps`` the branch started at the lower end can fold back to it before the
    resonance (two-dof, ``eps = 0.03``: a fold at ``Omega = 0.9248`` and back to 0.7), so
    the run that passes the HB points starts above the resonance and decreases ``Omega``.
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    lo, hi = map(float, omega_range)
    if not lo < hi:
        raise ProblemSpecError(f"`omega_range` must be increasing, got {omega_range}")
    eps = rom.eps if eps is None else float(eps)
    problem = equilibrium_problem(rom.cartesian, rom.initial_fixed_point(hi, eps), [hi, eps],
                                  name=f"{rom.system.name}:rom-ep")
    return study.run(name, add_orbit_outputs(problem, rom, outputs, omega_range=(lo, hi)), ("Omega",),
                     bounds={"Omega": (lo, hi)},
                     settings=settings or attrs.evolve(PO_SETTINGS, directions=(-1,)))


def large_period_cycles(study: Study, rom, po_run: str, *, hb: int = 0, period: float = 5000.0,
                        omega_range=None, ntst: int = 80, amplitude: float = 1e-3,
                        name: str = "tinf_approach", settings: Settings | None = None, adaptation=None,
                        outputs=None):
    """ROM cycles from HB point ``hb`` of ``po_run`` until their period reaches ``period``.

    Returns the :class:`~contcore.branch.Branch`; its last point (an ``EP`` on the bound
    ``T = period``) is the start of :func:`tinf_curve`.  Near a homoclinic orbit the cycle
    spends most of its period near the saddle: pass a
    :class:`~contcore_po.collocation.mesh_adaptation.MeshAdaptation` as ``adaptation`` to
    equidistribute the collocation error.  ``outputs``: the ``amp.<output>`` torus columns.
    Below the critical forcing no cycle of the family reaches ``period``: the cycles return to
    the other HB point and shrink onto it, so the FRC-QO's collapse test (size below
    ``amplitude / 2`` or 5 % of the largest) ends the run there with an ``EP``.
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    po = study.load(po_run)
    hbs = po.special("HB")
    if hb >= len(hbs):
        raise ProblemSpecError(f"run {po_run!r} has {len(hbs)} HB points; `hb` = {hb} does not exist")
    point = hbs[hb]
    field = rom.cartesian
    x, p = point.u[: field.dim], np.array([point.params["Omega"], point.params["eps"]])
    data = hopf_data(field, x, p)
    if not period > 2 * np.pi / data.omega:
        raise ProblemSpecError(
            f"`period` = {period} must exceed the period {2 * np.pi / data.omega:.6g} of the cycles "
            "born at the HB point"
        )
    bounds = {"Omega": tuple(omega_range or po.settings["bounds"]["Omega"]), "T": (0.0, float(period))}
    return study.continue_from(
        po_run, point.label, name=name, active=("Omega", "T"),
        extend=lambda problem: add_torus_outputs(add_collapse_test(problem, field.dim, amplitude / 2, 0.05,
                                                                   hopf=hopf_points(po)),
                                                 rom, outputs, omega_range=bounds["Omega"]),
        options={"field": field, "amplitude": amplitude, "ntst": ntst, "period_threshold": 0.999 * period,
                 "adaptation": adaptation},
        bounds=bounds, uz={}, stop={}, settings=settings or APPROACH_SETTINGS)


def tinf_curve(study: Study, rom, run: str, *, eps_range=(1e-4, 0.05), omega_range=None,
               name: str = "tinf", settings: Settings | None = None, outputs=None, adaptation=None):
    """The fixed-period family in ``(Omega, eps)`` from the last labelled point of ``run``.

    That point must be the end of :func:`large_period_cycles` at ``T = period``;
    ``adaptation`` as there.  Returns
    the :class:`~contcore.branch.Branch` with ``amp.<output>`` torus columns (recorded during
    the run, on the mesh of each point); its ``EX`` points in ``eps`` are the critical
    amplitudes.
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    branch = study.load(run)
    point = branch.special_points[-1]
    period = float(branch.settings["bounds"]["T"][1])
    if not abs(point.params["T"] - period) <= 1e-6 * period:
        raise ProblemSpecError(
            f"run {run!r} ends at T = {point.params['T']:.6g} ({point.kind} at Omega = "
            f"{point.params['Omega']:.6g}: {branch.message}), not on its bound T = {period:g}: its "
            "cycles never reach the fixed period, so no homoclinic orbit is approached at this eps "
            "(below the critical eps the cycles collapse at the other HB point); raise `eps` (the "
            "paper's Tinf analysis: eps = 0.03) or lower `period`")
    lo, hi = map(float, eps_range)
    if not 0 < lo < hi:
        raise ProblemSpecError(f"`eps_range` = {eps_range} must satisfy 0 < lo < hi")
    omega = tuple(omega_range or branch.settings["bounds"]["Omega"])

    def family(at):
        # the cycle at T = period with (Omega, eps) freed, T fixed, and its torus outputs
        start = fixed_period_family(rom.cartesian, at, ("Omega", "eps"), adaptation=adaptation)
        return add_torus_outputs(start.problem, rom, outputs, omega_range=omega)

    return study.continue_from(run, point.label, name=name, switch=False, active=("Omega", "eps"), problem=family,
                               extrema=("Omega", "eps"), bounds={"Omega": omega, "eps": (lo, hi)}, uz={},
                               stop={}, settings=settings or FAMILY_SETTINGS)


def critical_eps(branch) -> list:
    """``eps`` at the ``EX`` points of a fixed-period family (minima: below them no such cycle)."""
    return sorted(p.params["eps"] for p in branch.special("EX"))
