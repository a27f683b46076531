r"""Attractor bifurcation diagrams of the reduced model, in ROM and physical coordinates.

At each ``Omega`` of a sweep the reduced model ``rom.cartesian`` (the autonomous dynamics in
the rotating frame, paper eq. red-nonauto-th) is integrated past its transient with
:func:`contcore_dynamics.attractor_diagram`, each attractor followed from the previous
``Omega`` (up and down: coexisting attractors show as different chains).  Recorded are

* the ROM section of the paper (Figs. bif-chaos-ex1..3): maxima of
  ``q_1 = rho_1 cos theta_1 = Re z_1`` along the attractor; an attractor without maxima is
  a fixed point of the ROM (a periodic orbit of the full system), recorded by its own
  ``Re z_1``;
* the physical section: the full system's period-``2 pi / Omega`` (stroboscopic) map.  The
  ROM is autonomous, so its states sampled every ``2 pi / Omega`` from any time on map to
  stroboscopic points of the full system at forcing phase 0 (``rom.poincare_points``, spec
  ssm.md §5.3); the outputs' values ``w . x`` at those points are stored.

The chains and the stroboscopic samples are independent jobs run through
:func:`contcore_dynamics.run_batch` through the recipe's executor when ``workers > 1``.  The diagram is
stored in the study folder as ``<name>/diagram.npz`` (atomic) with a figure ``<name>/diagram.png``.
"""

from __future__ import annotations

import io
import logging

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly_float
from contcore.errors import ProblemSpecError
from contcore.storage import atomic_write_bytes, write_npz
from contcore.study import Study
from contcore_dynamics import Observable, attractor_diagram, integrate, run_batch
from contcore_recipes.concurrent_runs import executor_for

log = logging.getLogger(__name__)


@frozen(kw_only=True, eq=False)
class AttractorPoints:
    """Flattened points of an attractor sweep (one entry per recorded point).

    Parameters
    ----------
    omega : (m,) array
        ``Omega`` of each ROM section point.
    section : (m,) array
        ``Re z_1`` at the maxima (or of the fixed point).
    chain : (m,) array
        Index of the chain (attractor followed) the point belongs to.
    fixed : (m,) array
        1 where the attractor is a ROM fixed point, else 0.
    strobe_omega, strobe_chain : (k,) arrays
        ``Omega`` and chain of each stroboscopic point of the full system.
    strobe : dict of str -> (k,) array
        Output name -> ``w . x`` at the stroboscopic points.
    """

    omega: np.ndarray = field(converter=readonly_float)
    section: np.ndarray = field(converter=readonly_float)
    chain: np.ndarray = field(converter=readonly_float)
    fixed: np.ndarray = field(converter=readonly_float)
    strobe_omega: np.ndarray = field(converter=readonly_float)
    strobe_chain: np.ndarray = field(converter=readonly_float)
    strobe: dict

    def arrays(self) -> dict:
        """The ``.npz`` content."""
        out = {"omega": self.omega, "section": self.section, "chain": self.chain, "fixed": self.fixed,
               "strobe.omega": self.strobe_omega, "strobe.chain": self.strobe_chain}
        out.update({f"strobe.{k}": v for k, v in self.strobe.items()})
        return out


@frozen(kw_only=True, eq=False)
class StrobeJob:
    """Sample the ROM every forcing period from ``state`` and map to the full system's outputs."""

    rom: object
    omega: float
    eps: float
    state: np.ndarray = field(converter=readonly_float)
    n_periods: int
    outputs: tuple


def stroboscopic_outputs(job: StrobeJob) -> dict:
    """``{output: (n_periods,) values}`` of the full system's stroboscopic points (module level: picklable)."""
    period = 2 * np.pi / job.omega
    p = np.array([job.omega, job.eps])
    times = np.arange(job.n_periods) * period
    traj = integrate(job.rom.cartesian, job.state, p, (0.0, times[-1] + 0.5 * period), t_eval=times)
    z = job.rom.poincare_points(traj.state, job.omega, job.eps)
    n = job.rom.system.n
    return {o: job.rom.system.output_weights(o) @ z[:n] for o in job.outputs}


def _default_starts(rom, omega, eps):
    fixed = rom.initial_fixed_point(float(omega), eps)
    return [fixed, fixed + 1e-2 * np.max(np.abs(fixed)) * np.ones(fixed.size)]


def rom_attractors(rom, omega_values, *, eps=None, initial_states=None, n_transient: float = 3000.0,
                   n_record: float = 1500.0, n_strobe: int = 64, workers: int = 1, executor=None,
                   directions=("up", "down"), outputs=None, max_step: float = np.inf) -> AttractorPoints:
    """Sweep ``Omega`` over ``omega_values`` and record the reduced model's attractors.

    Parameters
    ----------
    rom : ReducedModel
        The reduced model.
    omega_values : (n,) array
        Forcing frequencies.
    eps : float or None
        Forcing amplitude (default ``rom.eps``).
    initial_states : sequence of (2M,) arrays or None
        Starts of the chains (default: the ROM fixed point at the first ``Omega`` and a
        perturbation of it).
    n_transient, n_record : float
        Discarded and recorded integration times of the ROM (its own time unit: the ROM is
        autonomous, its slow time scale is the torus period ``T_s``).
    n_strobe : int
        Stroboscopic points per attractor in the physical section.
    workers : int
        Process-pool size (1: serial here) when no ``executor`` is given
        (:func:`contcore_recipes.concurrent_runs.executor_for`).
    executor : concurrent.futures.Executor or None
        Where the jobs run (the recipe's ``executor`` option: a registered executor).
    directions : tuple of str
        Chain directions (see :func:`contcore_dynamics.attractor_diagram`).
    outputs : sequence of str or None
        Outputs of the physical section (default: all the system's outputs).
    max_step : float
        Integrator step bound.
    """
    omega_values = np.sort(np.asarray(omega_values, float))
    if omega_values.ndim != 1 or omega_values.size < 1 or np.any(omega_values <= 0):
        raise ProblemSpecError(
            f"`omega_values` must be a non-empty 1-D array of positive values, got {omega_values}"
        )
    if int(n_strobe) < 2:
        raise ProblemSpecError(f"`n_strobe` = {n_strobe} must be >= 2")
    eps = float(rom.eps if eps is None else eps)
    outputs = tuple(outputs or rom.system.outputs)
    starts = initial_states if initial_states is not None else _default_starts(rom, omega_values[0], eps)
    own = executor is None
    pool = executor_for(workers) if own else executor
    try:
        diagram = attractor_diagram(
            rom.cartesian, [omega_values[0], eps], "Omega", omega_values, starts,
            Observable.component(0, rom.cartesian.dim, name="Re z1"), n_transient=n_transient,
            n_record=n_record, directions=directions, executor=pool, max_step=max_step,
        )
        samples = [(c, s) for c, branch in enumerate(diagram.branches) for s in branch.samples if s.success]
        jobs = [StrobeJob(rom=rom, omega=s.value, eps=eps, state=s.final_state, n_periods=int(n_strobe),
                          outputs=outputs) for _, s in samples]
        strobes = run_batch(stroboscopic_outputs, jobs, pool)
    finally:
        if own and pool is not None:
            pool.shutdown()
    return _flatten(samples, strobes, outputs, int(n_strobe))


def _flatten(samples, strobes, outputs, n_strobe) -> AttractorPoints:
    omega, section, chain, fixed = [], [], [], []
    for c, s in samples:
        points = s.points if s.points.size else np.array([s.final_state[0]])
        omega.append(np.full(points.size, s.value))
        section.append(points)
        chain.append(np.full(points.size, c))
        fixed.append(np.full(points.size, 0 if s.points.size else 1))
    return AttractorPoints(
        omega=np.concatenate(omega), section=np.concatenate(section), chain=np.concatenate(chain),
        fixed=np.concatenate(fixed),
        strobe_omega=np.repeat([s.value for _, s in samples], n_strobe),
        strobe_chain=np.repeat([c for c, _ in samples], n_strobe),
        strobe={o: np.concatenate([st[o] for st in strobes]) for o in outputs},
    )


def attractor_figure(points: AttractorPoints) -> bytes:
    """PNG of the ROM section and of the physical stroboscopic section against ``Omega``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outputs = list(points.strobe)
    fig, axes = plt.subplots(1 + len(outputs), 1, figsize=(6, 2.5 * (1 + len(outputs))), sharex=True)
    axes = np.atleast_1d(axes)
    axes[0].plot(points.omega, points.section, ",k")
    axes[0].set_ylabel("max Re z1")
    for ax, o in zip(axes[1:], outputs):
        ax.plot(points.strobe_omega, points.strobe[o], ",b")
        ax.set_ylabel(f"{o} (t = 0 mod 2 pi / Omega)")
    axes[-1].set_xlabel("Omega")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120)
    plt.close(fig)
    return buf.getvalue()


def attractors(study: Study, rom, omega_range, *, n_values: int = 41, name: str = "attractors",
               **options) -> AttractorPoints:
    """:func:`rom_attractors` over ``n_values`` frequencies of ``omega_range``, stored in the study.

    Writes ``<study>/<name>/diagram.npz`` (the :meth:`AttractorPoints.arrays`) and
    ``<study>/<name>/diagram.png``.
    """
    lo, hi = map(float, omega_range)
    if not 0 < lo <= hi or int(n_values) < 1:
        raise ProblemSpecError(
            f"`omega_range` = {omega_range} and `n_values` = {n_values} must give 0 < lo <= hi, n >= 1"
        )
    points = rom_attractors(rom, np.linspace(lo, hi, int(n_values)), **options)
    folder = study.folder / name
    folder.mkdir(exist_ok=True)
    write_npz(folder / "diagram.npz", points.arrays())
    atomic_write_bytes(folder / "diagram.png", attractor_figure(points))
    log.info("attractor diagram: %d ROM section points, %d stroboscopic points in %s",
             points.omega.size, points.strobe_omega.size, folder)
    return points
