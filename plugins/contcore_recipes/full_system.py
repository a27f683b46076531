r"""FRC of periodic orbits of the full system by forced collocation (the ROM's reference).

The full first-order system ``z' = F(t, z)`` of a :class:`~contcore_model.MechanicalSystem`
(``system.first_order_field()``) is discretised by :func:`contcore_po.forced_periodic_orbit`
and continued in ``Omega``, independently of the SSM.  Its folds (SN) correspond to the SN
points and its Neimark-Sacker points (NS) to the HB points of the ROM's FRC-PO (paper
Appendix).  A run starts from the linear forced response

    z(t) = Re( Z e^{i Omega t} ),  (K - Omega^2 M + i Omega C) X = eps (a_c - i a_s),
    Z = (X, i Omega X),

at one end of the window, where the response is small and the linear guess is within
Newton's reach.  Both ends are used (``Omega`` increasing from ``lo`` and decreasing from
``hi``), because folds and symmetry-breaking branch points of the full system can stop a
single run before the other end.
"""

from __future__ import annotations

import logging

import attrs
import numpy as np

from contcore.errors import ProblemSpecError
from contcore.settings import Settings
from contcore.study import Study
from contcore_po import forced_periodic_orbit
from contcore_recipes.outputs import add_full_orbit_outputs

log = logging.getLogger(__name__)

FULL_SETTINGS = Settings(h0=1e-2, hmin=1e-9, hmax=0.5, max_steps=3000)


def linear_response_samples(system, omega: float, eps: float, n_samples: int = 64) -> np.ndarray:
    """States ``(2n, n_samples)`` of the linear forced response at ``t_k = k 2 pi / (Omega m)``."""
    M, C, K = (np.asarray(a.toarray() if hasattr(a, "toarray") else a, float)
               for a in (system.M, system.C, system.K))
    force = np.asarray(system.forcing.amplitude_cos, float) - 1j * np.asarray(system.forcing.amplitude_sin, float)
    X = np.linalg.solve(K - omega**2 * M + 1j * omega * C, eps * force)
    t = np.arange(n_samples) * 2 * np.pi / (omega * n_samples)
    wave = np.exp(1j * omega * t)
    return np.concatenate([np.real(X[:, None] * wave), np.real(1j * omega * X[:, None] * wave)])


def frc_po_full(study: Study, system, omega_range, *, eps: float | None = None, name: str = "frc_po_full",
                ntst: int = 40, ncol: int = 4, settings: Settings | None = None,
                ends: tuple = ("lo", "hi"), rebuild=None) -> list:
    """Periodic orbits of the full system over ``Omega in omega_range`` by forced collocation.

    Parameters
    ----------
    study : Study
        Where the runs are written.
    system : MechanicalSystem
        The full model (its ``eps`` unless ``eps`` is given).
    omega_range : (float, float)
        ``Omega`` window (rad / time unit of the model).
    eps : float or None
        Forcing amplitude.
    name : str
        Runs are ``f"{name}.up"`` (from ``lo``) and ``f"{name}.down"`` (from ``hi``).
    ntst, ncol : int
        Collocation mesh.
    settings : Settings or None
        Continuation settings (the direction is set per run).
    ends : tuple of {"lo", "hi"}
        Which ends of the window start a run.
    rebuild : RebuildSpec or None
        How ``system.first_order_field()`` is re-created (the registered recipes pass
        ``recipes.full-field``); with it the runs can be resumed without their problem.

    Returns
    -------
    list of str
        The run names, each with ``amp.<output>`` columns (outputs recorded during the run).
    """
    lo, hi = map(float, omega_range)
    if not 0 < lo < hi:
        raise ProblemSpecError(f"`omega_range` = {omega_range} must satisfy 0 < lo < hi")
    if not set(ends) <= {"lo", "hi"} or not ends:
        raise ProblemSpecError(f"`ends` = {ends} must be a non-empty subset of ('lo', 'hi')")
    eps = float(system.eps if eps is None else eps)
    field = attrs.evolve(system.first_order_field(), rebuild=rebuild)
    base = settings or FULL_SETTINGS
    names = []
    for end in ends:
        start, direction, suffix = (lo, 1, "up") if end == "lo" else (hi, -1, "down")
        samples = linear_response_samples(system, start, eps)
        problem = add_full_orbit_outputs(forced_periodic_orbit(field, samples, [start, eps], ntst=ntst, ncol=ncol,
                                                               name=f"{system.name}:full-po"), system, field)
        run = f"{name}.{suffix}"
        branch = study.run(run, problem, ("Omega",), bounds={"Omega": (lo, hi)},
                           settings=_directed(base, direction))
        log.info("%s: %d points, %s", run, branch.n_points, branch.message)
        names.append(run)
    return names


def _directed(settings: Settings, direction: int) -> Settings:
    return attrs.evolve(settings, directions=(direction,))


def frc_gap(branch, column: str, omega: float, value: float) -> float:
    r"""Relative distance of ``(omega, value)`` to a FRC: ``min_j |value - a_j(omega)| / |value|``.

    ``a_j(omega)`` is the branch's ``column`` linearly interpolated on every segment whose
    ``Omega`` values bracket ``omega`` (a folded curve has several); ``inf`` if none does.
    """
    w, a = branch.column("Omega"), branch.column(column)
    gaps = []
    for k in np.flatnonzero((w[:-1] - omega) * (w[1:] - omega) <= 0):
        span = w[k + 1] - w[k]
        lam = 0.0 if span == 0 else (omega - w[k]) / span
        gaps.append(abs(value - (a[k] + lam * (a[k + 1] - a[k]))))
    return min(gaps) / abs(value) if gaps else float("inf")
