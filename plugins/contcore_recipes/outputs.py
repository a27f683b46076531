r"""Full-system amplitudes ``amp.<output>`` recorded at every point of a run (problem outputs).

Each recipe adds to the toolbox problem it continues an *output* (kernel:
:meth:`contcore.problem.ProblemBuilder.add_output`, BifurcationKit's
``record_from_solution``): ``max_t |w . x(t)|`` of the full system's solution that the
point represents, for every declared output ``w``.  The columns are written while the run
progresses, saved and restored with it, survive mesh adaptation (each output re-reads the
mesh of the problem it is re-created for) and can be events (``uz={"amp.x1": [0.5]}``).

* ROM fixed points (``contcore_ep`` runs of ``rom.cartesian``) are periodic orbits of the
  full system (spec §5.1): ``n_samples`` times over one forcing period;
* ROM cycles (``contcore_po`` runs, also PD / fold curves) are invariant tori (spec §5.2):
  ``n_cycle`` points of the cycle times ``n_phase`` forcing phases;
* forced collocation orbits of the full system: the base points interpolated by a periodic
  cubic spline onto ``n_samples`` uniform times.

The maxima are refined by :func:`contcore_dynamics.periodic_maximum.refined_periodic_max`.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from contcore.errors import ProblemSpecError
from contcore.problem import ProblemBuilder
from contcore.rebuild import RebuildSpec
from contcore_po.collocation.mesh import Mesh
from contcore_dynamics.periodic_maximum import refined_periodic_max
from contcore_recipes.amplitudes import forced_response_interpolant
from contcore_recipes.rebuilders import full_system, reduced_model


def _outputs(rom_or_system, outputs) -> tuple:
    system = getattr(rom_or_system, "system", rom_or_system)
    return tuple(outputs) if outputs else tuple(system.outputs)


def _rebuild(name: str, source, **kwargs):
    """The output's spec where its model has a rebuild spec (else the run is not rebuildable)."""
    return None if source is None else RebuildSpec(name=name, kwargs={"source": source.as_json(), **kwargs})


def _forced_response(rom, omega_range):
    """``Omega -> x_0(Omega)``: interpolated inside ``omega_range`` (a run's window), else solved.

    ``x_0`` is a sparse solve of the full model's size per frequency (21 ms on the shell),
    which would double the cost of an output evaluated at every point.
    """
    interp = None
    if omega_range is not None and omega_range[0] < omega_range[1]:
        lo, hi = map(float, omega_range)
        interp = forced_response_interpolant(rom, lo, hi)

    def x0(omega):
        if interp is not None and lo <= omega <= hi:
            return interp(omega)[0]
        return rom.forced_response_coefficient(omega)

    return x0


def _window(omega_range):
    return None if omega_range is None else [float(w) for w in omega_range]


def add_orbit_outputs(problem, rom, outputs=None, n_samples: int = 48, omega_range=None):
    """``amp.<output>`` of the periodic orbits of ROM fixed points (an ``ep`` problem of ``rom.cartesian``).

    ``omega_range``: the run's ``Omega`` window, where ``x_0(Omega)`` is interpolated.
    """
    outputs = _outputs(rom, outputs)
    dim = rom.cartesian.dim
    x0 = _forced_response(rom, omega_range)

    def amplitudes(v, data):
        x, (omega, eps) = v[:dim], v[dim:]
        series = rom.fixed_point_output_series(outputs, x, omega, eps, n_samples=n_samples + 1, x0=x0(omega))
        return [refined_periodic_max(series[o][:-1]) for o in outputs]

    idx = np.concatenate([problem.slices["ep.x"], problem.slices["ep.p"]])
    b = ProblemBuilder.extend(problem)
    b.add_output("recipes.orbit-amplitudes", amplitudes, idx, [f"amp.{o}" for o in outputs],
                 remesh=lambda new, data: (np.concatenate([new.slices["ep.x"], new.slices["ep.p"]]), data),
                 rebuild=_rebuild("recipes.orbit-amplitudes", rom.cartesian.rebuild, outputs=list(outputs),
                                  n_samples=n_samples, omega_range=_window(omega_range)))
    return b.build()


def _cycle_indices(problem):
    return np.concatenate([problem.slices[k] for k in ("po.x", "po.T", "po.p")])


def _mesh(problem) -> Mesh:
    return Mesh(np.asarray(problem.metadata["coll.mesh"], float),
                Mesh.uniform(1, int(problem.metadata["coll.ncol"])).basis)


def add_torus_outputs(problem, rom, outputs=None, n_phase: int = 24, n_cycle: int = 48, omega_range=None):
    """``amp.<output>`` over the invariant tori of ROM cycles (a ``po`` problem of ``rom.cartesian``).

    The cycle's base points are interpolated linearly onto ``n_cycle`` uniform times (as
    :func:`contcore_recipes.add_torus_amplitudes` does after a run); the output's data is the
    mesh, replaced by the new one at a remesh.  ``omega_range`` as in :func:`add_orbit_outputs`.
    """
    outputs = _outputs(rom, outputs)
    dim = rom.cartesian.dim
    uniform = np.linspace(0.0, 1.0, n_cycle, endpoint=False)
    x0 = _forced_response(rom, omega_range)

    def amplitudes(v, tau):
        n = tau.size * dim
        x, period, (omega, eps) = v[:n].reshape(tau.size, dim), v[n], v[n + 1:]
        if not (np.isfinite(period) and period > 0 and np.ptp(x, axis=0).max() > 0):
            raise ProblemSpecError(
                f"torus outputs: the cycle at Omega = {omega:.6g} is degenerate (period T = {period:.6g}, "
                f"largest peak-to-peak size {np.ptp(x, axis=0).max():.3g}): the cycles have collapsed onto "
                "a fixed point; end the run there (the FRC-QO's collapse test, "
                "contcore_recipes.collapse.add_collapse_test)")
        states = np.stack([np.interp(uniform, tau, x[:, i]) for i in range(dim)])
        series = rom.torus_output_series(outputs, uniform * period, states, omega, eps, period=period,
                                         n_phase=n_phase + 1, x0=x0(omega))
        return [refined_periodic_max(series[o][:, :-1]) for o in outputs]

    b = ProblemBuilder.extend(problem)
    b.add_output("recipes.torus-amplitudes", amplitudes, _cycle_indices(problem), [f"amp.{o}" for o in outputs],
                 data=_mesh(problem).base_times,
                 remesh=lambda new, tau: (_cycle_indices(new), _mesh(new).base_times),
                 rebuild=_rebuild("recipes.torus-amplitudes", rom.cartesian.rebuild, outputs=list(outputs),
                                  n_phase=n_phase, n_cycle=n_cycle, omega_range=_window(omega_range)))
    return b.build()


def add_full_orbit_outputs(problem, system, field, outputs=None, n_samples: int = 256):
    """``amp.<output>`` of forced collocation orbits of the full system ``field = system.first_order_field()``."""
    outputs = _outputs(system, outputs)
    uniform = np.linspace(0.0, 1.0, n_samples, endpoint=False)
    weights = np.stack([system.output_weights(o) for o in outputs], axis=1)

    def amplitudes(v, tau):
        x = v.reshape(tau.size, field.dim)[:, : system.n]
        x = np.vstack([x[:-1], x[:1]])
        values = CubicSpline(tau, x, bc_type="periodic")(uniform) @ weights
        return [refined_periodic_max(values[:, k]) for k in range(len(outputs))]

    b = ProblemBuilder.extend(problem)
    b.add_output("recipes.full-orbit-amplitudes", amplitudes, problem.slices["po.x"], [f"amp.{o}" for o in outputs],
                 data=_mesh(problem).base_times,
                 remesh=lambda new, tau: (new.slices["po.x"], _mesh(new).base_times),
                 rebuild=_rebuild("recipes.full-orbit-amplitudes", field.rebuild, outputs=list(outputs),
                                  n_samples=n_samples))
    return b.build()


def rebuild_orbit_outputs(point, base, plugins, *, source, outputs, n_samples, omega_range):
    """Rebuilder ``recipes.orbit-amplitudes``."""
    return add_orbit_outputs(base, reduced_model(plugins, source), outputs, n_samples, omega_range)


def rebuild_torus_outputs(point, base, plugins, *, source, outputs, n_phase, n_cycle, omega_range):
    """Rebuilder ``recipes.torus-amplitudes``."""
    return add_torus_outputs(base, reduced_model(plugins, source), outputs, n_phase, n_cycle, omega_range)


def rebuild_full_orbit_outputs(point, base, plugins, *, source, outputs, n_samples):
    """Rebuilder ``recipes.full-orbit-amplitudes``."""
    system, field = full_system(plugins, source)
    return add_full_orbit_outputs(base, system, field, outputs, n_samples)
