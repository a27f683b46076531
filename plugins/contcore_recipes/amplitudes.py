"""Amplitudes ``||output||_inf`` of the full system along reduced-model runs.

The maximum of ``|w . x|`` over a periodic orbit (one angle) or an invariant torus (two
angles) is found on a uniform grid of the angles and refined by a parabola through the
largest sample and its periodic neighbours along each angle, which makes the sampling
error fourth order in the grid spacing instead of second.
"""

from __future__ import annotations

import numpy as np

from contcore.study import Study
from contcore_po.periodic_orbit import segment_of


def refined_periodic_max(values: np.ndarray) -> float:
    """``max |values|`` of samples of a smooth function periodic along every axis.

    Each axis must sample one period without repeating the first sample.
    """
    a = np.abs(values)
    idx = np.unravel_index(int(np.argmax(a)), a.shape)
    peak = a[idx]
    gain = 0.0
    for axis, n in enumerate(a.shape):
        if n < 3:
            continue
        lo = list(idx)
        hi = list(idx)
        lo[axis] = (idx[axis] - 1) % n
        hi[axis] = (idx[axis] + 1) % n
        y0, y2 = a[tuple(lo)], a[tuple(hi)]
        curvature = y0 - 2 * peak + y2
        if curvature < 0:
            gain += -((y2 - y0) ** 2) / (8 * curvature)
    return float(peak + gain)


def _outputs(rom, outputs):
    return tuple(outputs) if outputs else tuple(rom.system.outputs)


def _output_values(rom, output, z):
    return np.tensordot(rom.system.output_weights(output), z[: rom.system.n], axes=(0, 0))


def add_orbit_amplitudes(study: Study, run: str, rom, outputs=None, n_samples: int = 48):
    """Columns ``amp.<output>`` of the periodic orbits mapped back from a run of fixed points.

    Each point ``(x, Omega, eps)`` of a ``contcore_ep`` run of ``rom.cartesian`` is mapped to
    the full system's periodic orbit (spec §5.1) and ``max_t |w . x(t)|`` is recorded.
    """
    branch = study.load(run)
    outputs = _outputs(rom, outputs)
    omega, eps = branch.column("Omega"), branch.column("eps")
    cols = {f"amp.{o}": np.empty(branch.n_points) for o in outputs}
    for k, u in enumerate(branch.solutions):
        response = rom.periodic_orbit(u[: rom.cartesian.dim], omega[k], eps[k], n_samples=n_samples + 1)
        for o in outputs:
            cols[f"amp.{o}"][k] = refined_periodic_max(_output_values(rom, o, response.z)[:-1])
    return study.add_columns(run, cols)


def add_torus_amplitudes(study: Study, run: str, rom, outputs=None, n_phase: int = 24, n_cycle: int = 48):
    """Columns ``amp.<output>`` over the invariant tori mapped back from a run of cycles.

    Each limit cycle of ``rom.cartesian`` (a ``contcore_po`` run) gives a torus of the full
    system (spec §5.2) sampled at ``n_cycle`` points of the cycle and ``n_phase`` forcing
    phases; the column is the refined ``max |w . x|`` over both angles.
    """
    branch = study.load(run)
    outputs = _outputs(rom, outputs)
    field = rom.cartesian
    tau = segment_of(field, branch.special_points[0].metadata).mesh.base_times
    omega, eps, period = branch.column("Omega"), branch.column("eps"), branch.column("T")
    cols = {f"amp.{o}": np.empty(branch.n_points) for o in outputs}
    uniform = np.linspace(0.0, 1.0, n_cycle, endpoint=False)
    for k, u in enumerate(branch.solutions):
        x = u[: tau.size * field.dim].reshape(tau.size, field.dim)
        states = np.stack([np.interp(uniform, tau, x[:, i]) for i in range(field.dim)])
        torus = rom.torus(uniform * period[k], states, omega[k], eps[k], period=period[k],
                          n_phase=n_phase + 1)
        for o in outputs:
            cols[f"amp.{o}"][k] = refined_periodic_max(_output_values(rom, o, torus.z)[:, :-1])
    return study.add_columns(run, cols)
