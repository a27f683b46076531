r"""Full-system checks of the reduced model's predictions (paper Appendix).

* **Torus check.**  A stable ROM limit cycle of a run predicts an invariant torus of the
  full system; its intersection with the period-``2 pi / Omega`` section is the curve
  ``rom.poincare_points(cycle)`` (spec ssm.md §5.3).  The full system is integrated from the
  torus' point at the cycle's first state and forcing phase 0, the transient dropped, and the
  stroboscopic points compared with the curve: the distance of each point to the (densely
  sampled) curve, relative to the curve's size.  The integrator is ``"dop853"``
  (``system.first_order_field()`` by adaptive Runge-Kutta to ``rtol`` 1e-10, for small models)
  or ``"newmark"`` (:func:`contcore_dynamics.stroboscopic_section_mechanical` with Newmark's
  average-acceleration rule, the scheme of the shell's shooting: ``steps_per_period`` fixed
  implicit steps, for finite-element models, whose stiff high modes keep an explicit method's
  steps orders of magnitude below the forcing period's).  Newmark's error is second order in
  the step and it is not small on a slow torus: its phase error per forcing period shifts the
  torus, which attracts only at the rate of the damping.  On the two-dof torus of the tests
  (``Omega`` = 0.98822) the max distance is 4.64 % by DOP853 and 18.1 / 7.3 % by Newmark at
  200 / 400 steps per period (differences 13.4 / 2.7 %: a factor 5 for twice the steps).
* **Bifurcation check.**  The ROM's FRC-PO HB and SN points against the NS and SN points of
  the full system's FRC-PO (:func:`contcore_recipes.full_system.frc_po_full`): for each ROM
  point the relative ``Omega`` distance to the nearest full-system point of the matching kind.

:func:`validate` writes both into ``<study>/<name>.json`` (atomic).
"""

from __future__ import annotations

import logging

import numpy as np
from scipy.interpolate import CubicSpline

from contcore.errors import ProblemSpecError
from contcore.storage import SCHEMA, write_json
from contcore.study import Study
from contcore_dynamics import newmark, stroboscopic_section, stroboscopic_section_mechanical
from contcore_model.problem_defaults import INTEGRATORS
from contcore_po import segment_of

log = logging.getLogger(__name__)

MATCHING_KIND = {"HB": "NS", "SN": "SN"}


def cycle_samples(rom, branch, index: int, n_samples: int) -> np.ndarray:
    """ROM states ``(2M, n_samples)`` uniform in time over one period of cycle ``index`` of ``branch``."""
    field = rom.cartesian
    tau = segment_of(field, branch.special_points[0].metadata).mesh.base_times
    x = branch.solutions[index][: tau.size * field.dim].reshape(tau.size, field.dim)
    x = np.vstack([x[:-1], x[:1]])
    return CubicSpline(tau, x, bc_type="periodic")(np.linspace(0.0, 1.0, n_samples, endpoint=False)).T


def torus_check(study: Study, rom, run: str, index: int, *, n_transient: int = 20, n_periods: int = 200,
                n_curve: int = 2000, integrator: str = "dop853", steps_per_period: int = 500) -> dict:
    """Simulate the full system from the torus of cycle ``index`` of ``run``; distance to the predicted curve.

    Parameters
    ----------
    integrator : str
        ``"dop853"`` or ``"newmark"`` (see the module's docstring).
    steps_per_period : int
        Steps per forcing period of ``"newmark"`` (its error is second order in the step;
        see the module's docstring for how large it is on a slow torus).

    Returns
    -------
    dict
        ``Omega``, ``eps``, ``T``, ``n_unstable`` of the cycle, ``max_distance`` and
        ``mean_distance`` of the stroboscopic points to the predicted Poincare curve divided by
        the largest norm of the curve's points (the response size),
        ``max_distance_to_diameter`` (divided by the curve's diameter instead: the error
        measured on the torus' own scale), ``n_points`` and the ``integrator`` (with
        ``steps_per_period`` for ``"newmark"``).
    """
    if integrator not in INTEGRATORS:
        raise ProblemSpecError(f"`integrator` = {integrator!r} is not known; use one of {', '.join(INTEGRATORS)}")
    branch = study.load(run)
    if not 0 <= index < branch.n_points:
        raise ProblemSpecError(f"`index` = {index} is not a point of run {run!r} (it has {branch.n_points})")
    omega, eps = float(branch.column("Omega")[index]), float(branch.column("eps")[index])
    states = cycle_samples(rom, branch, index, n_curve)
    curve = rom.poincare_points(states, omega, eps)
    z0 = curve[:, 0]
    if integrator == "dop853":
        section = stroboscopic_section(rom.system.first_order_field(), z0, [omega, eps], n_periods=n_periods,
                                       n_transient=n_transient)
        how = {"integrator": integrator}
    else:
        n = rom.system.n
        section = stroboscopic_section_mechanical(rom.system, z0[:n], z0[n:], Omega=omega, eps=eps,
                                                  n_periods=n_periods, n_transient=n_transient,
                                                  steps_per_period=int(steps_per_period), scheme=newmark())
        how = {"integrator": integrator, "steps_per_period": int(steps_per_period)}
    points = section.states
    diameter = float(np.max(np.linalg.norm(curve - curve.mean(axis=1, keepdims=True), axis=0)) * 2)
    size = float(np.max(np.linalg.norm(curve, axis=0)))
    distance = nearest_distances(points, curve)
    result = {"run": run, "index": int(index), "Omega": omega, "eps": eps, "T": float(branch.column("T")[index]),
              "n_unstable": int(branch.column("n_unstable")[index]), "n_points": int(points.shape[1]),
              "max_distance": float(distance.max() / size), "mean_distance": float(distance.mean() / size),
              "max_distance_to_diameter": float(distance.max() / diameter), **how}
    log.info("torus check %s[%d]: max distance %.3g", run, index, result["max_distance"])
    return result


def nearest_distances(points: np.ndarray, curve: np.ndarray, chunk_bytes: int = 2**26) -> np.ndarray:
    """``min_j |points[:, i] - curve[:, j]|`` for every column ``i``, in column chunks.

    The differences are formed exactly (no ``|a|^2 + |b|^2 - 2 a.b`` cancellation), a few
    points at a time, so that a finite-element state (thousands of rows) against thousands of
    curve samples stays within ``chunk_bytes`` of memory.
    """
    per_point = max(1, int(chunk_bytes // (8 * curve.size)))
    return np.concatenate([
        np.min(np.linalg.norm(points[:, k : k + per_point, None] - curve[:, None, :], axis=0), axis=1)
        for k in range(0, points.shape[1], per_point)])


def stable_index(branch) -> int:
    """The stable cycle of ``branch`` with the largest peak-to-peak size (summed over states)."""
    stable = np.flatnonzero(branch.column("n_unstable") == 0)
    if stable.size == 0:
        raise ProblemSpecError("the run has no stable cycle to validate; pass `index`")
    size = sum(branch.column(c) for c in branch.columns if c.startswith("ptp."))
    return int(stable[np.argmax(size[stable])])


def bifurcation_check(study: Study, po_run: str, full_runs) -> list:
    """Relative ``Omega`` distances of the ROM's HB / SN points to the full system's NS / SN points."""
    full = {kind: [p.params["Omega"] for r in full_runs for p in study.load(r).special(kind)]
            for kind in MATCHING_KIND.values()}
    rows = []
    for kind, match in MATCHING_KIND.items():
        for point in study.load(po_run).special(kind):
            omega = point.params["Omega"]
            if not full[match]:
                rows.append({"kind": kind, "label": point.label, "Omega": omega, "match": match,
                             "full_Omega": None, "relative_distance": None})
                continue
            nearest = min(full[match], key=lambda w: abs(w - omega))
            rows.append({"kind": kind, "label": point.label, "Omega": omega, "match": match,
                         "full_Omega": nearest, "relative_distance": abs(nearest - omega) / omega})
    return rows


def validate(study: Study, rom, *, qo_run: str | None = None, index: int | None = None,
             po_run: str | None = None, full_runs=(), name: str = "validation", **torus_options) -> dict:
    """Run the checks that have their runs in ``study`` and write ``<study>/<name>.json``.

    Parameters
    ----------
    qo_run : str or None
        Run of ROM cycles for the torus check.
    index : int or None
        Its point (default :func:`stable_index`).
    po_run : str or None
        ROM FRC-PO run for the bifurcation check, with ``full_runs`` from
        :func:`~contcore_recipes.full_system.frc_po_full`.
    **torus_options
        ``n_transient``, ``n_periods``, ``n_curve``, ``integrator``, ``steps_per_period`` of
        :func:`torus_check`.
    """
    if qo_run is None and po_run is None:
        raise ProblemSpecError("validate: give `qo_run` (torus check) and/or `po_run` with `full_runs`")
    result = {}
    if qo_run is not None:
        i = stable_index(study.load(qo_run)) if index is None else int(index)
        result["torus"] = torus_check(study, rom, qo_run, i, **torus_options)
    if po_run is not None:
        if not full_runs:
            raise ProblemSpecError("validate: `po_run` needs `full_runs` (the full system's FRC-PO runs)")
        result["bifurcations"] = bifurcation_check(study, po_run, full_runs)
    write_json(study.folder / f"{name}.json", {"schema": SCHEMA, **result})
    return result
