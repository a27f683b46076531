r"""Tori near a homoclinic orbit: sampled ROM cycles, their sections and the saddle.

Near point A of the FRC-QO of the two-dof system (paper Sect. 3.3, Figs. homo_saddle,
saddle&period, poTinf_x2) the ROM's limit cycles ``zeta(s)`` (tori of the full system)
approach a homoclinic orbit of a saddle fixed point ``zeta^*`` (the unstable periodic orbit B
of the full system) and their period ``T_s`` grows without bound.  On the section
``t = 0 mod 2 pi / Omega`` (spec ssm.md §5.3) the torus is the closed curve

.. math:: s \mapsto W(\zeta(s)) + \epsilon X_0(0),\qquad s \in [0, T_s),

and the saddle is the fixed point ``W(zeta^*) + eps X_0(0)`` of the period-``2 pi / Omega``
map: as ``T_s -> infinity`` the curves pass ever closer to it and the homoclinic one has a
kink there.

:func:`homoclinic_approach` continues the cycles from the first HB point up to one large
period with an adapted mesh (a uniform mesh of 80 intervals has a collocation error of
``3e-3`` at ``T_s = 5000`` and its ``Omega`` wanders by ``2e-3``), labelling ``UZ`` points at
chosen periods; :func:`cycle_nodes`, :func:`section_curve` and :func:`saddle_fixed_point`
read the labelled cycles and the saddle.
"""

from __future__ import annotations

import attrs
import numpy as np

from contcore.branch import Branch
from contcore.errors import ProblemSpecError
from contcore.settings import Settings
from contcore.study import Study
from contcore_po.collocation.mesh_adaptation import MeshAdaptation
from contcore_po import segment_of
from contcore_recipes.homoclinic import APPROACH_SETTINGS, TINF_ADAPTATION, frc_po_from_above
from contcore_recipes.rebuilders import resumable

ADAPTATION = TINF_ADAPTATION


@attrs.frozen
class HomoclinicApproach:
    """FRC-PO and the cycles from its first HB point up to ``T_s = period``.

    Attributes
    ----------
    po : Branch
        Fixed points of the ROM (periodic orbits of the full system), ``Omega`` decreasing.
    cycles : Branch
        ROM cycles from the chosen HB point; ``UZ`` points at the requested
        periods, the last point (``EP``) at ``T = period``.
    samples : tuple of SpecialPoint
        The ``UZ`` points of the final approach (``T`` above the largest period met before)
        and the end point, by increasing ``T``.
    """

    po: Branch
    cycles: Branch
    samples: tuple


def homoclinic_approach(study: Study, rom, *, omega_range=(0.8, 1.3), period: float = 5000.0,
                        sample_periods=(350.0, 450.0, 600.0, 800.0, 1200.0), hb: int = 0, ntst: int = 60,
                        adaptation: MeshAdaptation | None = ADAPTATION, name: str = "homoclinic_approach",
                        settings: Settings | None = None) -> HomoclinicApproach:
    """FRC-PO from above, then ROM cycles from its HB point ``hb`` up to ``T = period``.

    ``hb`` counts the HB points by increasing ``Omega`` (0: HB1, the start of point A's
    family; 1: HB2, whose family ends at the second homoclinic point C at eps = 0.03).

    Like :func:`contcore_recipes.large_period_cycles` with ``uz = {"T": sample_periods}`` and
    an adapted mesh.  ``sample_periods`` must lie below ``period``; only ``UZ`` points past
    the last turning point of ``T`` are kept as samples (the branch meets small periods
    several times while it winds through the SN/PD points of the FRC-QO).  The FRC-PO is
    the study's run ``frc_po`` if it has one, so a second call (the other HB point) reuses it.
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    sample_periods = tuple(float(t) for t in sample_periods)
    if any(not 0 < t < period for t in sample_periods):
        raise ProblemSpecError(f"`sample_periods` {sample_periods} must lie in (0, period = {period})")
    po = study.load("frc_po") if "frc_po" in study.runs else frc_po_from_above(study, rom, omega_range)
    hbs = po.special("HB")
    if not hbs:
        raise ProblemSpecError(f"the FRC-PO over Omega in {omega_range} has no HB point; widen `omega_range`")
    if not 0 <= hb < len(hbs):
        raise ProblemSpecError(f"`hb` = {hb} but the FRC-PO has {len(hbs)} HB points")
    point = sorted(hbs, key=lambda p: p.params["Omega"])[hb]
    cycles = study.continue_from(
        "frc_po", point.label, name=name, active=("Omega", "T"),
        options={"field": rom.cartesian, "amplitude": 1e-3, "ntst": ntst, "period_threshold": 0.999 * period,
                 "adaptation": adaptation},
        bounds={"Omega": tuple(omega_range), "T": (0.0, float(period))}, uz={"T": sample_periods}, stop={},
        settings=settings or APPROACH_SETTINGS)
    T = cycles.column("T")
    turns = np.flatnonzero(np.diff(np.sign(np.diff(T))) < 0) + 1  # maxima of T along the run
    floor = T[turns].max() if turns.size else 0.0
    samples = [q for q in cycles.special("UZ") if q.params["T"] > floor]
    samples.append(cycles.special_points[-1])
    return HomoclinicApproach(po=po, cycles=cycles, samples=tuple(sorted(samples, key=lambda q: q.params["T"])))


def cycle_nodes(field, point, n_refine: int = 1):
    """``(times, states)`` of a labelled cycle, ``n_refine`` samples per collocation base-point gap.

    ``times`` (k,) increase over ``[0, T_s)`` (the closing point is left out), ``states`` is
    ``(dim, k)``, evaluated with the run's own piecewise polynomial
    (:meth:`contcore_po.collocation.Mesh.evaluate`), so the samples are as accurate as the collocation.
    An adapted mesh puts its intervals where the cycle moves fast, which resolves the kink
    of a near-homoclinic cycle better than uniform resampling would.
    """
    mesh = segment_of(field, point.metadata).mesh
    nodes = np.asarray(point.u[: mesh.npoints * field.dim]).reshape(mesh.npoints, field.dim)
    steps = mesh.ncol * int(n_refine)
    tau = (mesh.breaks[:-1, None] + mesh.h[:, None] * np.arange(steps)[None, :] / steps).reshape(-1)
    return tau * point.params["T"], mesh.evaluate(nodes, tau).T


def section_curve(rom, point, n_refine: int = 4) -> np.ndarray:
    """``(2n, k)``: the torus of a labelled ROM cycle on the section ``t = 0 mod 2 pi / Omega``.

    The cycle sampled by :func:`cycle_nodes` (``n_refine`` points per base-point gap) is
    mapped by :meth:`contcore_ssm.ReducedModel.poincare_points`.
    """
    _, states = cycle_nodes(rom.cartesian, point, n_refine)
    return rom.poincare_points(states, point.params["Omega"], point.params["eps"])


def saddle_fixed_point(rom, po: Branch, omega: float, eps: float | None = None) -> np.ndarray:
    """The ROM fixed point of the FRC-PO ``po`` at ``omega`` between its HB points, by Newton.

    The guess is the run's point nearest ``omega`` inside the unstable window
    ``(Omega_HB1, Omega_HB2)``; :meth:`~contcore_ssm.ReducedModel.initial_fixed_point`
    converges it to ``1e-12``.  Between the HB points this fixed point has two unstable and
    two stable eigenvalues: it is the saddle(-focus) whose homoclinic orbit ends the FRC-QO.
    """
    eps = rom.eps if eps is None else float(eps)
    hb = sorted(p.params["Omega"] for p in po.special("HB"))
    w = po.column("Omega")
    inside = np.flatnonzero((w > hb[0]) & (w < hb[-1])) if len(hb) >= 2 else np.arange(w.size)
    if not inside.size or not hb[0] < omega < hb[-1]:
        raise ProblemSpecError(f"`omega` = {omega} is not between the HB points {hb} of the FRC-PO")
    k = inside[np.argmin(np.abs(w[inside] - omega))]
    return rom.initial_fixed_point(omega, eps, guess=po.solutions[k][: rom.cartesian.dim])


def distance_to_curve(curve: np.ndarray, point: np.ndarray) -> float:
    """Euclidean distance from ``point`` (m,) to the closed polygon through the columns of ``curve`` (m, k).

    The distance to each segment ``a + t (b - a)``, ``t in [0, 1]``, the last one closing the
    curve; the polygon's own error is second order in the sample spacing (a nearest-sample
    distance would be first order).
    """
    a = np.asarray(curve, float)
    b = np.roll(a, -1, axis=1)
    p = np.asarray(point, float)[:, None]
    ab = b - a
    t = np.clip(np.sum((p - a) * ab, axis=0) / np.maximum(np.sum(ab * ab, axis=0), 1e-300), 0.0, 1.0)
    return float(np.min(np.linalg.norm(a + t * ab - p, axis=0)))


#: steps of the fixed-period family: small enough to follow its turns near the eps minimum
CURVE_SETTINGS = Settings(h0=1e-3, hmin=1e-9, hmax=0.1, max_steps=400, directions=(1, -1))


def homoclinic_curve(study: Study, rom, approach: HomoclinicApproach, *, eps_range=(1e-4, 0.05),
                     omega_range=(0.8, 1.3), adaptation: MeshAdaptation | None = ADAPTATION,
                     name: str = "tinf", settings: Settings | None = None) -> Branch:
    r"""Cycles of the fixed period ``T_s`` of the approach's end, with ``(Omega, eps)`` free.

    Like :func:`contcore_recipes.tinf_curve` (spec ssm.md §7.3) with an adapted mesh and
    without torus amplitudes (an adapted run stores the mesh of its labelled points only).
    The curve approximates the homoclinic bifurcations of tori: where ``T_s`` is large the
    cycle's ``Omega`` at given ``eps`` is within ``O(e^{-\lambda T_s})`` of the homoclinic one
    (two-dof, O(3): the curves for ``T_s = 2000`` and ``5000`` agree to ``1e-8``).  Its
    ``EX`` points of ``eps`` bound the amplitudes with a homoclinic bifurcation.
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    from contcore_po import fixed_period_family

    lo, hi = map(float, eps_range)
    if not 0 < lo < hi:
        raise ProblemSpecError(f"`eps_range` = {eps_range} must satisfy 0 < lo < hi")
    point = approach.samples[-1]
    return study.continue_from(
        approach.cycles.name, point.label, name=name, switch=False, active=("Omega", "eps"),
        problem=lambda at: fixed_period_family(rom.cartesian, at, ("Omega", "eps"), adaptation=adaptation).problem,
        extrema=("Omega", "eps"), bounds={"Omega": tuple(omega_range), "eps": (lo, hi)}, uz={}, stop={},
        settings=settings or CURVE_SETTINGS)


def eps_level_crossings(branch: Branch, eps: float) -> np.ndarray:
    """``Omega`` where ``branch`` crosses the level ``eps``, per continuation direction, in run order.

    Linear interpolation between neighbouring points of the same direction (the two
    directions of a run are stored one after the other and their junction is no crossing).
    """
    w, e = branch.column("Omega"), branch.column("eps") - float(eps)
    d = branch.column("direction")
    found = []
    for direction in np.unique(d):
        k = np.flatnonzero(d == direction)
        wd, ed = w[k], e[k]
        i = np.flatnonzero(np.sign(ed[:-1]) * np.sign(ed[1:]) < 0)
        found.extend(wd[i] + (wd[i + 1] - wd[i]) * ed[i] / (ed[i] - ed[i + 1]))
    return np.asarray(found)


def smallest_eps(branch: Branch) -> float:
    """The smallest ``eps`` among the ``EX`` points of a fixed-period family (its minimum of ``eps``).

    ``EX`` points mark extrema of either free parameter; without any, the smallest ``eps`` met.
    """
    ex = [p.params["eps"] for p in branch.special("EX")]
    return float(min(ex)) if ex else float(branch.column("eps").min())


def eps_minimum_before_return(branch: Branch, eps: float) -> float:
    """Smallest ``eps`` on the arc of a curve from its start to its first return to the level ``eps``.

    The Tinf curve from A (at ``eps``) dips below ``eps`` and comes back to it at C: this is
    the minimum on the arc A -> C (per direction, the arcs that do return; ``nan`` if none).
    The curve may go on past C and reach lower ``eps`` elsewhere (see :func:`smallest_eps`).
    """
    e, d = branch.column("eps") - float(eps), branch.column("direction")
    lows = []
    for direction in np.unique(d):
        ed = e[d == direction]
        below = np.flatnonzero(ed < 0)
        if not below.size:
            continue
        back = np.flatnonzero(ed[below[0]:] > 0)
        if back.size:
            lows.append(ed[: below[0] + back[0]].min())
    return float(min(lows) + eps) if lows else float("nan")


def full_system_circle(rom, point, *, n_modes: int = 40, **options):
    r"""The full system's invariant circle of the period-``2 pi / Omega`` map near a ROM cycle's section.

    The guess is the section curve at ``2m + 1`` uniform times ``s_k = k T_s / (2m + 1)`` of
    the labelled cycle (uniform angles ``theta = 2 pi s / T_s``), and the rotation number
    ``rho = 2 pi (2 pi / Omega) / T_s`` (the period map advances ``s`` by one forcing period);
    :func:`contcore_dynamics.invariant_circle.invariant_circle` then solves
    ``P(u(theta)) = u(theta + rho)`` for the full system by Fourier collocation and Newton,
    independently of the SSM.  ``options`` go to that function (``tol``, ``max_iter``).

    Returns ``(circle, rho_rom)``.
    """
    from contcore_dynamics.invariant_circle import StroboscopicMap, invariant_circle

    field = rom.cartesian
    mesh = segment_of(field, point.metadata).mesh
    nodes = np.asarray(point.u[: mesh.npoints * field.dim]).reshape(mesh.npoints, field.dim)
    k = 2 * int(n_modes) + 1
    states = mesh.evaluate(nodes, np.arange(k) / k).T
    omega, eps, period = point.params["Omega"], point.params["eps"], point.params["T"]
    guess = rom.poincare_points(states, omega, eps)
    rho = 2 * np.pi * (2 * np.pi / omega) / period
    strobe = StroboscopicMap(field=rom.system.first_order_field(), p=np.array([omega, eps]))
    return invariant_circle(strobe, guess, rho, n_modes=n_modes, **options), float(rho)
