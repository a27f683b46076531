"""The shell's full-system FRC-PO by harmonic balance, in the setting measured over [144, 153].

:func:`frc_po_balance` is the shell's ``ProblemDefaults.full_hb``: ``contcore run shell
frc-po-full --set method=hb`` (and ``validate`` with ``method=hb``) run it.  The generic
defaults of :func:`contcore_hb.frc_po_hb` (``H = 7``, both ends, ``hmax = 0.5``, the default
length ``L``) suit the small models; on the 1320-DOF shell they would take about 16 times the
steps and an LU several times larger per orbit.  The setting here covered the whole window in
115 points, 366 s of CPU (docs/benchmarks.md, "Shell by harmonic balance with one LU per
orbit"): ``H = 3`` with alias-free ``N = 4 H + 1`` samples of the cubic force, one run from the
window's lower end (the response there is unique and near-linear), ``L`` four times its default
(the peak is two decades above the response at the ends), 8 Hill exponents near the imaginary
axis (modes 1 and 2 and their nearest neighbours), one sparse LU per orbit (``factorised``).
"""

from __future__ import annotations

import attrs

from contcore import Settings
from contcore_hb import frc_po_hb
from contcore_hb.frc import default_length

#: Continuation settings of the shell's HB window run (``Omega`` in rad/s; ``L``-scaled norm).
HB_WINDOW_SETTINGS = Settings(h0=0.05, hmin=1e-6, hmax=1.0, max_steps=600, newton_tol=1e-8, krylov_rtol=1e-8,
                              max_krylov=100)

#: Harmonics of the window run: enough for the SN and NS to 3e-5 relative of the O(5) ROM;
#: ``hb.top`` (the top harmonic's share) reaches 7e-3 at the 1.3 mm fold, where ``H = 5`` is
#: the converged reference.
SHELL_HARMONICS = 3


def frc_po_balance(study, system, omega_range, *, source=None, harmonics: int | None = None,
                   max_steps: int | None = None, hmax: float | None = None, solver: str = "factorised") -> list:
    """The shell's periodic orbits over ``omega_range`` by harmonic balance (Hill stability).

    Parameters
    ----------
    study : Study
        Where the run ``frc_po_hb.up`` is written.
    system : MechanicalSystem
        The full shell model (eq. (eom-second-full) of the paper), its own ``eps``.
    omega_range : (float, float)
        ``Omega`` window in rad/s; the run starts at its lower end.
    source : RebuildSpec or None
        How to re-create ``system`` (the runs are then resumable from any label).
    harmonics : int or None
        ``H`` (default :data:`SHELL_HARMONICS`).
    max_steps : int or None
        Step limit of the run (default that of :data:`HB_WINDOW_SETTINGS`).
    hmax : float or None
        Largest step (default that of :data:`HB_WINDOW_SETTINGS`).
    solver : str
        ``"factorised"`` (one LU per orbit) or ``"matrix-free"``
        (:class:`~contcore_hb.orbit.BalanceSpec`).

    Returns the run names.
    """
    settings = HB_WINDOW_SETTINGS
    if max_steps is not None:
        settings = attrs.evolve(settings, max_steps=max_steps)
    if hmax is not None:
        settings = attrs.evolve(settings, hmax=hmax)
    lo, hi = map(float, omega_range)
    length = 4 * default_length(system, (lo, hi), system.eps)
    return frc_po_hb(study, system, (lo, hi), harmonics=SHELL_HARMONICS if harmonics is None else harmonics,
                     ends=("lo",), length=length, n_eigs=8, solver=solver, settings=settings, source=source)
