r"""Branches of quasi-periodic orbits started from simulated attractors (isolas).

A stable torus of the full system that lies on no computed branch shows up in simulation
only: the reduced model ``rom.cartesian`` is integrated at a given ``Omega`` from given
initial states; after the transient the maxima of ``Re z_1`` (the paper's section) are
classified (:func:`contcore_dynamics.classify_steady_state`); a periodic verdict with ``k``
points per period gives the cycle's period ``T = t_k - t_0`` between returns, one period
is sampled by integration and becomes a periodic-orbit problem
(:func:`contcore_po.periodic_orbit`), continued in ``Omega`` with ``T`` free in both
directions (paper Sect. 4: Isola1/2 from the attractors E, F; spec ssm.md §7.3).

The run is an *isola* when the atlas closes the loop (``closed loop`` in its message); it
*connects* to a reference run (FRC-QO) when one of its cycles coincides with one of that
run's cycles, measured in ``(Omega, T, peak-to-peak size)``.
"""

from __future__ import annotations

import logging

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly_float
from contcore.errors import ConvergenceError, ProblemSpecError
from contcore.settings import Settings
from contcore.study import Study
from contcore_dynamics import Observable, classify_steady_state, event_section, integrate, run_batch
from contcore_po import periodic_orbit
from contcore_recipes.collapse import add_collapse_test
from contcore_recipes.outputs import add_torus_outputs
from contcore_recipes.rebuilders import resumable

log = logging.getLogger(__name__)

ISOLA_SETTINGS = Settings(h0=1e-2, hmin=1e-9, hmax=5.0, max_steps=2000, directions=(1, -1), event_tol=1e-7)


@frozen(kw_only=True, eq=False)
class SimulatedCycle:
    """One period of a stable limit cycle of the reduced model found by simulation.

    Parameters
    ----------
    omega, eps : float
        Parameters.
    t : (m,) array
        Times ``0 .. T``.
    x : (dim, m) array
        States along one period (``x[:, -1]`` returns to ``x[:, 0]``).
    period_multiple : int
        Section points (maxima of ``Re z_1``) per period.
    """

    omega: float
    eps: float
    t: np.ndarray = field(converter=readonly_float)
    x: np.ndarray = field(converter=readonly_float)
    period_multiple: int

    @property
    def period(self) -> float:
        """``T``."""
        return float(self.t[-1])


def simulated_cycle(rom, omega: float, x0, *, eps=None, t_transient: float = 4000.0,
                    t_record: float = 4000.0, n_samples: int = 400, rtol: float = 1e-5,
                    min_size: float = 1e-3):
    """The stable ROM cycle reached from ``x0`` at ``omega``, or None if the attractor is not a cycle.

    None is returned for aperiodic verdicts and for a fixed point (whose decaying
    oscillations also have returning maxima): a "cycle" whose peak-to-peak size over its
    period is below ``min_size`` times its size.

    Parameters
    ----------
    rom : ReducedModel
        The reduced model.
    omega : float
        Forcing frequency.
    x0 : (2M,) array
        Initial state of the ROM.
    eps : float or None
        Forcing amplitude (default ``rom.eps``).
    t_transient, t_record : float
        Discarded and classified integration times (ROM time units).
    n_samples : int
        Samples of the period handed to :func:`contcore_po.periodic_orbit`.
    rtol : float
        Return tolerance of the classifier (relative to the section points' size).
    min_size : float
        Smallest relative peak-to-peak size of a cycle (smaller ones, e.g. within
        ``min_size`` of a Hopf point, are taken for a fixed point's decaying transient).
    """
    eps = float(rom.eps if eps is None else eps)
    p = np.array([float(omega), eps])
    field_ = rom.cartesian
    section = event_section(field_, x0, p, Observable.component(0, field_.dim), t_record=t_record,
                            t_transient=t_transient)
    verdict = classify_steady_state(section, rtol=rtol)
    log.info("attractor at Omega = %g from %s: %s", omega, np.asarray(x0), verdict.kind)
    if verdict.kind != "periodic":
        return None
    k = int(verdict.period_multiple)
    period = float(section.t[k] - section.t[0])
    t = np.linspace(0.0, period, int(n_samples) + 1)
    traj = integrate(field_, section.states[:, 0], p, (0.0, period), t_eval=t)
    if np.max(np.ptp(traj.state, axis=1)) <= min_size * np.max(np.abs(traj.state)):
        # maxima of a trajectory spiralling into a stable fixed point return too: not a cycle
        log.info("attractor at Omega = %g is a fixed point of the ROM", omega)
        return None
    return SimulatedCycle(omega=float(omega), eps=eps, t=t, x=traj.state, period_multiple=k)


def cycle_distance(branch_a, branch_b, state_names) -> float:
    """Smallest distance between the cycles of two runs in ``(Omega, T, ptp.<state>)``.

    Each coordinate is scaled by its range over both runs, so the distance is a fraction
    of the window the runs cover.
    """
    cols = ["Omega", "T"] + [f"ptp.{s}" for s in state_names]
    a = np.column_stack([branch_a.column(c) for c in cols])
    b = np.column_stack([branch_b.column(c) for c in cols])
    both = np.vstack([a, b])
    scale = np.maximum(np.ptp(both, axis=0), np.finfo(float).tiny)
    d = (a[:, None, :] - b[None, :, :]) / scale
    return float(np.min(np.linalg.norm(d, axis=2)))


@frozen(kw_only=True)
class IsolaReport:
    """What a branch started from a simulated cycle turned out to be.

    Parameters
    ----------
    run : str
        Its run name.
    omega, period : float
        The simulated cycle it started from.
    closed : bool
        The atlas closed the loop: an isola.
    reference_distance : float or None
        :func:`cycle_distance` to the reference run (None without one).
    connects : bool
        ``reference_distance`` below the tolerance: the branch meets the reference run.
    """

    run: str
    omega: float
    period: float
    closed: bool
    reference_distance: float | None
    connects: bool


def isolas(study: Study, rom, omega_values, initial_states, *, eps=None, reference: str | None = None,
           omega_range=None, ntst: int = 60, settings: Settings | None = None, connect_tol: float = 1e-2,
           prefix: str = "isola", outputs=None, executor=None, collapse: float = 5e-4,
           collapse_fraction: float = 0.05, **simulation) -> list:
    """Simulate, keep the stable cycles, continue each in ``Omega`` and classify the branch.

    Parameters
    ----------
    study : Study
        Where the runs go.
    rom : ReducedModel
        The reduced model.
    omega_values : sequence of float
        Frequencies at which the ROM is simulated.
    initial_states : sequence of (2M,) arrays
        Initial states tried at every frequency.
    eps : float or None
        Forcing amplitude (default ``rom.eps``).
    reference : str or None
        A run of ROM cycles (e.g. ``"frc_qo"``) to test connections against.
    omega_range : (float, float) or None
        ``Omega`` bounds of the runs (default: the reference's, else ``omega_values`` +- 5 %).
    ntst : int
        Collocation mesh intervals.
    settings : Settings or None
        Continuation settings (default :data:`ISOLA_SETTINGS`).
    connect_tol : float
        Threshold of ``reference_distance`` for ``connects``.
    prefix : str
        Runs are ``f"{prefix}_{i}"``.
    outputs : sequence of str or None
        Outputs of the ``amp.<output>`` torus columns.
    collapse, collapse_fraction : float
        The FRC-QO's collapse test (:func:`contcore_recipes.collapse.add_collapse_test`): a run
        ends (EP) where its cycle's peak-to-peak size drops below ``collapse`` or below
        ``collapse_fraction`` of its largest size so far.  A simulated cycle on the FRC-QO
        family follows it into the HB point where the cycles shrink onto a fixed point; past
        that the period is meaningless and the torus outputs degenerate.
    executor : concurrent.futures.Executor or None
        Where the simulations run, side by side (:func:`contcore_dynamics.run_batch`); the
        continuations follow here in the serial order.  ``None``: all here, one after the other.
    **simulation
        Passed to :func:`simulated_cycle` (``t_transient``, ``t_record``, ``rtol``).

    Returns
    -------
    list of IsolaReport
        One per stable cycle found; a cycle already on a branch computed here is skipped.
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    omega_values = np.atleast_1d(np.asarray(omega_values, float))
    if omega_values.size == 0 or len(initial_states) == 0:
        raise ProblemSpecError("`omega_values` and `initial_states` must both be non-empty")
    ref = study.load(reference) if reference is not None else None
    if omega_range is None:
        omega_range = (tuple(ref.settings["bounds"]["Omega"]) if ref is not None
                       else (0.95 * omega_values.min(), 1.05 * omega_values.max()))
    # the simulations are independent (concurrent through the executor); whether a cycle starts
    # a run depends on the runs before it, so the continuations follow in the serial order
    jobs = [(rom, float(omega), x0, eps, simulation) for omega in omega_values for x0 in initial_states]
    reports = []
    for cycle in run_batch(_simulate, jobs, executor):
        if cycle is None or _on_known_branch(study, reports, cycle):
            continue
        name = f"{prefix}_{len(reports)}"
        reports.append(_continue_cycle(study, rom, cycle, name, ref, omega_range, ntst,
                                       settings or ISOLA_SETTINGS, connect_tol, outputs,
                                       (collapse, collapse_fraction)))
    return reports


def _simulate(job):
    """:func:`simulated_cycle` of one ``(rom, omega, x0, eps, simulation options)`` job."""
    rom, omega, x0, eps, simulation = job
    return simulated_cycle(rom, omega, x0, eps=eps, **simulation)


def _on_known_branch(study, reports, cycle) -> bool:
    for report in reports:
        branch = study.load(report.run)
        near = np.abs(branch.column("Omega") - cycle.omega) < 1e-9 + 1e-6 * cycle.omega
        if np.any(near & (np.abs(branch.column("T") - cycle.period) < 1e-3 * cycle.period)):
            return True
    return False


def _continue_cycle(study, rom, cycle, name, ref, omega_range, ntst, settings, connect_tol, outputs, collapse):
    orbit = periodic_orbit(rom.cartesian, cycle.t, cycle.x, [cycle.omega, cycle.eps], ntst=ntst,
                           name=f"{rom.system.name}:rom-po")
    problem = add_torus_outputs(add_collapse_test(orbit, rom.cartesian.dim, *collapse), rom, outputs,
                                omega_range=omega_range)
    try:
        branch = study.run(name, problem, ("Omega", "T"), bounds={"Omega": tuple(omega_range)},
                           settings=settings)
    except ConvergenceError as exc:
        raise ConvergenceError(
            f"isolas: the simulated cycle at Omega = {cycle.omega} (T = {cycle.period:.6g}) did not "
            f"converge as a collocated orbit ({exc}); raise `ntst` or the simulation times"
        ) from exc
    closed = "closed loop" in branch.message
    distance = None if ref is None else cycle_distance(branch, ref, rom.cartesian.state_names)
    log.info("%s: closed=%s, distance to reference %s", name, closed, distance)
    return IsolaReport(run=name, omega=cycle.omega, period=cycle.period, closed=closed,
                       reference_distance=distance,
                       connects=distance is not None and distance < connect_tol)
