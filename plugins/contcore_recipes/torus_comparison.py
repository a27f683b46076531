r"""Predicted tori and attractors of the reduced model against forward runs of a large full model.

A limit cycle ``zeta(s)`` (period ``T_s``) of the reduced model is an invariant torus of the
full system, ``z(s, t) = W(p(zeta(s + t), Omega t)) + eps X_0(Omega t)``; its section with the
period-``2 pi / Omega`` map (forcing phase 0) is the closed curve ``z(s, 0)``, ``s in [0, T_s)``
(spec ssm.md §5.2-5.3).  The full model is marched from a point of that curve with a fixed
number of generalized-alpha steps per period
(:func:`contcore_dynamics.period_map.march`, any :class:`~contcore_model.MechanicalSystem`, one
continuous run) and compared in the plane of outputs and their rates
``y = (w_i . x, w_i . x' / Omega)`` (:func:`contcore_dynamics.torus_reference.output_plane`):

* ``off_curve = max_k dist(y_k, Gamma)`` over the returns ``y_k`` (does the full model stay on
  the predicted torus?) and the Hausdorff distance, which also counts the parts of the curve
  the returns have not visited yet (:func:`contcore_dynamics.torus_reference.curve_distance`);
  both divided by the curve's diameter.

Everything here handles full states in chunks of columns, so ``n = 1320`` models with
thousands of samples stay within tens of MB.
"""

from __future__ import annotations

import numpy as np
from attrs import frozen

from contcore.errors import ProblemSpecError
from contcore_dynamics.implicit_schemes import generalized_alpha
from contcore_dynamics.period_map import StepMarcher, march
from contcore_dynamics.torus_reference import curve_distance, output_plane
from contcore_recipes.validation import cycle_samples

CHUNK = 500  # full states mapped at once


def cycle_state_samples(rom, branch, index: int, n_samples: int) -> tuple[np.ndarray, float, float, float]:
    """``(states (2M, n_samples), Omega, eps, T)`` of cycle ``index`` of ``branch``, uniform in time."""
    if not 0 <= index < branch.n_points:
        raise ProblemSpecError(f"`index` = {index} is not a point of the run (it has {branch.n_points})")
    states = cycle_samples(rom, branch, index, n_samples)
    return (states, float(branch.column("Omega")[index]), float(branch.column("eps")[index]),
            float(branch.column("T")[index]))


def section_curve(rom, states, Omega: float, eps: float, outputs) -> tuple[np.ndarray, np.ndarray]:
    """Output-plane curve ``(2 len(outputs), m)`` of the torus' section and the full state of its first point."""
    parts = []
    first = None
    for k in range(0, states.shape[1], CHUNK):
        z = rom.poincare_points(states[:, k : k + CHUNK], Omega, eps)
        first = z[:, 0].copy() if first is None else first
        parts.append(output_plane(rom.system, z, outputs, Omega))
    return np.concatenate(parts, axis=1), first


def torus_surface(rom, states, Omega: float, eps: float, T: float, outputs, n_phase: int = 24) -> np.ndarray:
    """Output-plane values ``(2 len(outputs), n_cycle, n_phase)`` on the torus grid ``(s, t)``.

    ``states`` are cycle samples uniform over ``[0, T)``; ``t`` runs over one forcing period.
    """
    times = np.linspace(0.0, T, states.shape[1], endpoint=False)
    torus = rom.torus(times, states, Omega, eps, period=T, n_phase=n_phase)
    z = torus.z
    flat = z.reshape(z.shape[0], -1)
    plane = np.concatenate([output_plane(rom.system, flat[:, k : k + CHUNK], outputs, Omega)
                            for k in range(0, flat.shape[1], CHUNK)], axis=1)
    return plane.reshape(plane.shape[0], z.shape[1], z.shape[2])


@frozen(kw_only=True, eq=False)
class FullRun:
    """Output-plane samples of one continuous forward run of the full model.

    Parameters
    ----------
    trajectory : (2 len(outputs), k) array
        ``save_per_period`` samples per forcing period (phase 0 first).
    returns : (2 len(outputs), n_periods + 1) array
        The samples at forcing phase 0 (the stroboscopic returns).
    final_state : (2n,) array
        Full state at the end.
    steps_per_period, n_periods : int
    """

    trajectory: np.ndarray
    returns: np.ndarray
    final_state: np.ndarray
    steps_per_period: int
    n_periods: int


def full_run(system, z0, Omega: float, eps: float, n_periods: int, outputs, *, steps_per_period: int = 500,
             save_per_period: int = 1, rho_inf: float = 0.9) -> FullRun:
    """March the full model ``n_periods`` forcing periods from ``z0`` (generalized-alpha, one run)."""
    if steps_per_period % save_per_period:
        raise ProblemSpecError(f"`save_per_period` = {save_per_period} must divide `steps_per_period`")
    marcher = StepMarcher(system, Omega, eps, steps_per_period, generalized_alpha(rho_inf), tol=1e-10)
    final, saved, _ = march(marcher, z0, int(n_periods) * steps_per_period,
                            save_every=steps_per_period // save_per_period, restart_each_period=False)
    plane = output_plane(system, saved, outputs, Omega)
    return FullRun(trajectory=plane, returns=plane[:, ::save_per_period], final_state=final,
                   steps_per_period=int(steps_per_period), n_periods=int(n_periods))


def section_distances(curve: np.ndarray, returns: np.ndarray) -> dict:
    """``off_curve``, ``hausdorff`` (both / the curve's diameter) and the diameter of the predicted curve."""
    d = curve_distance(curve, returns)
    return {"off_curve": d.off_curve / d.diameter, "hausdorff": d.relative, "diameter": d.diameter}
