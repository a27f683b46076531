"""Amplitudes ``||output||_inf`` of the full system along reduced-model runs.

The maximum of ``|w . x|`` over a periodic orbit (one angle) or an invariant torus (two
angles) is found on a uniform grid of the angles and refined between the samples
(:func:`contcore_dynamics.periodic_maximum.refined_periodic_max`, fourth order in the grid
spacing).
"""

from __future__ import annotations

import numpy as np

from contcore.errors import ProblemSpecError
from contcore.study import Study
from contcore_dynamics.periodic_maximum import refined_periodic_max
from contcore_po.periodic_orbit import segment_of


def forced_response_interpolant(rom, lo: float, hi: float, tol: float = 1e-10, max_nodes: int = 64):
    """``Omega -> x_0(Omega)`` on ``[lo, hi]`` by Chebyshev interpolation, or ``None``.

    ``x_0`` (a sparse solve of size ``2n`` per frequency) is analytic in ``Omega`` away from
    the non-master eigenfrequencies, so a few Chebyshev nodes on ``[lo, hi]`` reproduce it;
    the node count doubles from 8 until the interpolant matches direct solves at the
    midpoints between nodes to ``tol`` (relative).  ``None`` when no interpolant of at most
    ``max_nodes`` nodes does (then solve directly).
    """
    direct = rom.forced_response_coefficient
    n = 8
    while n <= max_nodes:
        nodes = 0.5 * (lo + hi) + 0.5 * (hi - lo) * np.cos(np.pi * (np.arange(n) + 0.5) / n)
        values = np.array([direct(w) for w in nodes])
        mids = 0.5 * (nodes[:-1] + nodes[1:])[:: max(1, n // 4)]
        interp = _barycentric(nodes, values)
        check = np.array([direct(w) for w in mids])
        scale = max(np.max(np.abs(check)), 1e-300)
        if np.max(np.abs(interp(mids) - check)) <= tol * scale:
            return interp
        n *= 2
    return None


def forced_response_table(rom, omegas, tol: float = 1e-10, max_nodes: int = 64):
    """``x_0(Omega)`` for every value of ``omegas``, by Chebyshev interpolation when it pays
    (more than ``2 max_nodes`` values; :func:`forced_response_interpolant`)."""
    omegas = np.asarray(omegas, dtype=float)
    lo, hi = float(omegas.min()), float(omegas.max())
    direct = rom.forced_response_coefficient
    if omegas.size <= 2 * max_nodes or hi <= lo:
        return [direct(w) for w in omegas]
    interp = forced_response_interpolant(rom, lo, hi, tol, max_nodes)
    return list(interp(omegas)) if interp is not None else [direct(w) for w in omegas]


def _barycentric(nodes, values):
    """Barycentric interpolation through Chebyshev points of the first kind."""
    n = nodes.size
    k = np.arange(n)
    weights = (-1.0) ** k * np.sin(np.pi * (k + 0.5) / n)

    def evaluate(x):
        x = np.atleast_1d(x)
        diff = x[:, None] - nodes[None, :]
        exact = diff == 0
        diff[exact] = 1.0
        c = weights[None, :] / diff
        out = (c @ values) / c.sum(axis=1)[:, None]
        hit = exact.any(axis=1)
        out[hit] = values[np.argmax(exact[hit], axis=1)]
        return out

    return evaluate


def _outputs(rom, outputs):
    return tuple(outputs) if outputs else tuple(rom.system.outputs)


def add_orbit_amplitudes(study: Study, run: str, rom, outputs=None, n_samples: int = 48):
    """Columns ``amp.<output>`` of the periodic orbits mapped back from a run of fixed points.

    Each point ``(x, Omega, eps)`` of a ``contcore_ep`` run of ``rom.cartesian`` is mapped to
    the full system's periodic orbit (spec §5.1) and ``max_t |w . x(t)|`` is recorded.
    """
    branch = study.load(run)
    outputs = _outputs(rom, outputs)
    omega, eps = branch.column("Omega"), branch.column("eps")
    x0 = forced_response_table(rom, omega)
    cols = {f"amp.{o}": np.empty(branch.n_points) for o in outputs}
    for k, u in enumerate(branch.solutions):
        series = rom.fixed_point_output_series(outputs, u[: rom.cartesian.dim], omega[k], eps[k],
                                               n_samples=n_samples + 1, x0=x0[k])
        for o in outputs:
            cols[f"amp.{o}"][k] = refined_periodic_max(series[o][:-1])
    return study.add_columns(run, cols)


def _check_fixed_mesh(branch, run: str) -> None:
    """Only labelled points store their mesh: a run whose mesh moved cannot be resampled."""
    meshes = [np.asarray(p.metadata.get("coll.mesh", ())) for p in branch.special_points]
    if any(m.shape != meshes[0].shape or not np.array_equal(m, meshes[0]) for m in meshes[1:]):
        raise ProblemSpecError(
            f"run {run!r} adapted its collocation mesh, and only its labelled points store theirs: "
            "torus amplitudes of every point need a fixed mesh (continue without `adaptation`, or "
            "map back the labelled points with rom.torus_output_series)")


def add_torus_amplitudes(study: Study, run: str, rom, outputs=None, n_phase: int = 24, n_cycle: int = 48):
    """Columns ``amp.<output>`` over the invariant tori mapped back from a run of cycles.

    Each limit cycle of ``rom.cartesian`` (a ``contcore_po`` run) gives a torus of the full
    system (spec §5.2) sampled at ``n_cycle`` points of the cycle and ``n_phase`` forcing
    phases; the column is the refined ``max |w . x|`` over both angles.
    """
    branch = study.load(run)
    outputs = _outputs(rom, outputs)
    field = rom.cartesian
    _check_fixed_mesh(branch, run)
    tau = segment_of(field, branch.special_points[0].metadata).mesh.base_times
    omega, eps, period = branch.column("Omega"), branch.column("eps"), branch.column("T")
    x0 = forced_response_table(rom, omega)
    cols = {f"amp.{o}": np.empty(branch.n_points) for o in outputs}
    uniform = np.linspace(0.0, 1.0, n_cycle, endpoint=False)
    for k, u in enumerate(branch.solutions):
        x = u[: tau.size * field.dim].reshape(tau.size, field.dim)
        states = np.stack([np.interp(uniform, tau, x[:, i]) for i in range(field.dim)])
        series = rom.torus_output_series(outputs, uniform * period[k], states, omega[k], eps[k],
                                         period=period[k], n_phase=n_phase + 1, x0=x0[k])
        for o in outputs:
            cols[f"amp.{o}"][k] = refined_periodic_max(series[o][:, :-1])
    return study.add_columns(run, cols)
