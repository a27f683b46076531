r"""FRC of the full system's periodic orbits by harmonic balance, continued in ``Omega``.

The independent check of an SSM model's FRC-PO (paper Appendix), like
:func:`contcore_recipes.full_system.frc_po_full` (collocation) and shooting, but at a cost
that grows with ``n (2 H + 1)`` only.  Each run starts from the linear forced response at one
end of the window (small there, so within Newton's reach; the atlas corrects it to the
nonlinear orbit) and is continued by the kernel with ``Omega`` active.
"""

from __future__ import annotations

import logging

import attrs
import numpy as np

from contcore.errors import ConvergenceError, ProblemSpecError
from contcore.rebuild import RebuildSpec, resolve
from contcore.settings import Settings
from contcore.study import Study
from contcore_hb.orbit import harmonic_balance_orbit, linear_coefficients

log = logging.getLogger(__name__)

HB_SETTINGS = Settings(h0=1e-2, hmin=1e-9, hmax=0.5, max_steps=3000)


def default_length(system, omega_range, eps: float) -> float:
    """``L`` making the linear response at the window's ends of size ``(hi - lo) / 10`` in ``X / L``.

    Near resonance the response grows by one to two decades, so the peak of the FRC is then
    about as tall as the window is wide in the scaled unknowns.
    """
    lo, hi = omega_range
    size = max(np.linalg.norm(linear_coefficients(system, w, eps)) for w in (lo, hi))
    if size == 0:
        raise ProblemSpecError("harmonic balance: the forcing is zero at both ends of the window; give `length`")
    return float(10 * size / (hi - lo))


def frc_po_hb(study: Study, system, omega_range, *, eps: float | None = None, harmonics: int = 7,
              samples: int | None = None, name: str = "frc_po_hb", length: float | None = None,
              n_eigs: int = 12, solver: str | None = None, settings: Settings | None = None,
              ends: tuple = ("lo", "hi"), source: RebuildSpec | None = None) -> list:
    """Periodic orbits of ``system`` over ``Omega in omega_range`` by harmonic balance.

    Parameters
    ----------
    study : Study
        Where the runs are written: ``f"{name}.up"`` (from ``lo``), ``f"{name}.down"`` (from ``hi``).
    system : MechanicalSystem
        The full model (its ``eps`` unless ``eps`` is given).
    omega_range : (float, float)
        ``Omega`` window (rad / time unit of the model).
    harmonics, samples : int
        ``H`` and ``N`` of the Fourier basis (default alias-free ``N``).
    length : float or None
        Scale of the coefficients (default :func:`default_length`).
    n_eigs : int
        Hill eigenvalues near 0 of models too large for the dense Hill problem.
    solver : str or None
        Linear algebra (:class:`~contcore_hb.orbit.BalanceSpec`; default by size).
    settings : Settings or None
        Continuation settings (default :data:`HB_SETTINGS`; the direction is set per run).
    ends : tuple of {"lo", "hi"}
        Which ends of the window start a run.
    source : RebuildSpec or None
        How to re-create ``system`` from JSON data (a registered system source, such as the
        recipes' ``recipes.full-system``); with it the runs are resumable from any label
        (rebuilder ``hb.orbit``), without it they are not.

    Returns
    -------
    list of str
        The run names, each with ``amp.<output>``, ``hb.top``, ``n_unstable`` and
        ``multipliers`` columns and SN / NS / PD points.  A run whose linear algebra fails
        (GMRES or Arnoldi in Hill's method or in the corrector:
        :class:`~contcore.errors.ConvergenceError`) is kept as the kernel stored it, ``failed``
        with its points and an MX label at the last one, and the next end is still run.
    """
    lo, hi = map(float, omega_range)
    if not 0 < lo < hi:
        raise ProblemSpecError(f"`omega_range` = {omega_range} must satisfy 0 < lo < hi")
    if not set(ends) <= {"lo", "hi"} or not ends:
        raise ProblemSpecError(f"`ends` = {ends} must be a non-empty subset of ('lo', 'hi')")
    eps = float(system.eps if eps is None else eps)
    length = default_length(system, (lo, hi), eps) if length is None else float(length)
    base = settings or HB_SETTINGS
    names = []
    for end in ends:
        start, direction, suffix = (lo, 1, "up") if end == "lo" else (hi, -1, "down")
        options = {"harmonics": harmonics, "samples": samples, "length": length, "n_eigs": n_eigs,
                   "solver": solver, "name": f"{system.name}:full-po-hb"}
        problem = harmonic_balance_orbit(system, start, eps, **options)
        if source is not None:
            problem = attrs.evolve(problem, rebuild=RebuildSpec(name="hb.orbit",
                                                                kwargs={"system": source.as_json(), **options}))
        run = f"{name}.{suffix}"
        try:
            branch = study.run(run, problem, ("Omega",), bounds={"Omega": (lo, hi)},
                               settings=attrs.evolve(base, directions=(direction,)))
        except ConvergenceError as exc:
            log.warning("%s failed (%s); its points are kept", run, exc)
        else:
            log.info("%s: %d points, %s", run, branch.n_points, branch.message)
        names.append(run)
    return names


def rebuild_orbit(point, base, plugins, *, system, **options):
    """Rebuilder ``hb.orbit``: the harmonic-balance problem at a saved point of a :func:`frc_po_hb` run.

    ``system`` is the JSON spec of the model's source; the point's unknowns
    ``(X / L, Omega, eps)`` give the start coefficients, frequency and amplitude.
    """
    model = resolve(plugins, RebuildSpec.from_json(system, "hb.orbit"), point)
    u = np.asarray(point.u, float)
    X = u[:-2].reshape(-1, model.n) * float(options["length"])
    problem = harmonic_balance_orbit(model, float(u[-2]), float(u[-1]), coefficients=X, **options)
    return attrs.evolve(problem, rebuild=RebuildSpec(name="hb.orbit", kwargs={"system": system, **options}))
