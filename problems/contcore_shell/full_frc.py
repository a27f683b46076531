r"""FRC of periodic orbits of a finite-element model by Newmark shooting and the kernel's continuation.

The paper's shell reference (Appendix C: COCO's shooting toolbox, Newmark, 200 steps per
period, maximal step 0.5, about two days): the matrix-free problem of
:mod:`contcore_dynamics.krylov_shooting_continuation` (GMRES corrector with the exact products of
the discrete period map, modal preconditioner; the dominant Floquet multipliers of the exact
discrete monodromy by a block Krylov method, with a residual bound per multiplier) starts from
the linear forced response ``(K - Omega^2 M + i Omega C) X = eps (a_c - i a_s)`` at the start
frequency, far from resonance where that guess is within Newton's reach; the atlas's start
correction at fixed ``Omega`` is then Newton-Krylov shooting with exact products (on the
shell at 144: 4 iterations, against 368 s for
:func:`~contcore_dynamics.krylov_shooting.shoot_krylov`'s finite-difference products). The
orbits are continued in ``Omega`` by the atlas. SN points are folds of the curve and NS points
correspond to the ROM's HB points.
"""

from __future__ import annotations

import logging

import attrs
import numpy as np

from contcore.errors import ProblemSpecError
from contcore.rebuild import RebuildSpec
from contcore.settings import Settings
from contcore.study import Study
from contcore_dynamics.krylov_shooting import LinearModes
from contcore_dynamics.krylov_shooting_continuation import FloquetSettings, krylov_shooting_problem

log = logging.getLogger(__name__)

#: The paper's maximal step 0.5 (arclength in (state / ``length``, Omega)); GMRES to 1e-5.
#: Newton stops at updates ``|dx|_inf <= 2e-8 (1 + |x|_inf)``: ``|x|_inf`` is ``Omega`` (about
#: 150), so about 3e-6 in units of ``length`` (6e-8 m against amplitudes of 0.1-1 mm). Newton's
#: quadratic convergence leaves the point far closer than that: on the shell (146.3, issue 19)
#: a step's residuals went 3.9e-4, 1.9e-6, 3.6e-10, and stopping after the second update
#: (1e-9 stopped after the third) moved the amplitude by 6e-12 relative, against Newmark's
#: 0.4 % at 200 steps. One march and one GMRES solve fewer a step (2 steps: 7 marches
#: instead of 9), and an event's trial point takes one Newton iteration instead of two.
SHOOTING_SETTINGS = Settings(h0=0.1, hmin=1e-6, hmax=0.5, max_steps=400, newton_tol=2e-8, krylov_rtol=1e-5,
                             max_krylov=60)


def linear_response_state(system, Omega: float, eps: float) -> np.ndarray:
    """``(x(0), x'(0)) = (Re X, Re(i Omega X))`` of the linear forced response at phase 0."""
    M, C, K = (a.toarray() if hasattr(a, "toarray") else np.asarray(a, float) for a in (system.M, system.C, system.K))
    force = np.asarray(system.forcing.amplitude_cos, float) - 1j * np.asarray(system.forcing.amplitude_sin, float)
    X = np.linalg.solve(K - Omega**2 * M + 1j * Omega * C, eps * force)
    return np.concatenate([X.real, (1j * Omega * X).real])


def frc_po_shooting(study: Study, system, omega_range, *, eps: float | None = None, name: str = "frc_po_full",
                    steps_per_period: int = 200, length: float = 2e-2, floquet: FloquetSettings | None = None,
                    settings: Settings | None = None, ends: tuple = ("lo",), source: RebuildSpec | None = None,
                    max_steps: int | None = None) -> list:
    """Periodic orbits of ``system`` over ``Omega in omega_range`` by shooting (module docstring).

    Parameters
    ----------
    study : Study
        Where the runs are written (``f"{name}.up"`` from ``lo``, ``f"{name}.down"`` from ``hi``).
    system : MechanicalSystem
        The full model (its ``eps`` unless ``eps`` is given).
    omega_range : (float, float)
        ``Omega`` window [rad/s].
    steps_per_period : int
        Newmark steps per forcing period (paper: 200).
    length : float
        ``L`` [m] of the state scaling: arclength steps are in units of ``L``. The Euclidean
        norm of the shell's state is about 40 times the amplitude of ``z_out1``, so the
        default 2 cm weighs a 1 mm amplitude change like a 2 rad/s frequency change.
    floquet : FloquetSettings or None
        How the dominant multipliers and their bounds are computed at every point.
    settings : Settings or None
        Continuation settings (default :data:`SHOOTING_SETTINGS`; the direction is set per run).
    ends : tuple of {"lo", "hi"}
        Which ends of the window start a run.
    source : RebuildSpec or None
        How to re-create ``system`` (a registered system source): with it every run can be
        resumed from a label (rebuilder ``dynamics.krylov-shooting``).
    max_steps : int or None
        Maximum continuation steps of each run (default that of ``settings``).

    Returns
    -------
    list of str
        The run names; each has ``amp.<output>``, ``multipliers``, ``n_unstable``,
        ``floquet_bounds``, ``floquet_margin`` and ``floquet_products`` columns.
    """
    lo, hi = map(float, omega_range)
    if not 0 < lo < hi:
        raise ProblemSpecError(f"`omega_range` = {omega_range} must satisfy 0 < lo < hi")
    if not set(ends) <= {"lo", "hi"} or not ends:
        raise ProblemSpecError(f"`ends` = {ends} must be a non-empty subset of ('lo', 'hi')")
    eps = float(system.eps if eps is None else eps)
    modes = LinearModes.of(system)
    base = settings or SHOOTING_SETTINGS
    if max_steps is not None:
        base = attrs.evolve(base, max_steps=int(max_steps))
    names = []
    for end in ends:
        start, direction, suffix = (lo, 1, "up") if end == "lo" else (hi, -1, "down")
        problem = krylov_shooting_problem(system, linear_response_state(system, start, eps), start, eps,
                                         steps_per_period=steps_per_period,
                                         length=length, floquet=floquet, modes=modes,
                                         name=f"{system.name}:full-po-shooting", source=source)
        run = f"{name}.{suffix}"
        branch = study.run(run, problem, ("Omega",), bounds={"Omega": (lo, hi)},
                           settings=attrs.evolve(base, directions=(direction,)))
        log.info("%s: %d points, %s", run, branch.n_points, branch.message)
        names.append(run)
    return names
