r"""One turn of a closed branch of ROM cycles (an isola of tori) and its closure gap.

A branch of limit cycles started from a simulated attractor (:func:`contcore_recipes.isolas`)
may be an isola: a closed curve in ``(Omega, T, size)``.  The atlas recognises a closed loop
when the unknown vector returns to the start point, which fails when the collocation mesh or
the cycle's phase has drifted along the loop: the run then goes round several times until
``max_steps`` (seen on the curved beam's Isola2 at ``Omega = 39.4834``).  Here the loop is
recognised in the branch's columns instead.  With the coordinates

.. math:: y_i = \bigl(\Omega_i,\ T_i,\ \mathrm{ptp}_i\bigr) / s, \qquad
          s = \text{range of each coordinate over the run},

(``ptp`` the summed peak-to-peak sizes of the cycle's states) the *closure gap* after point
``k`` is the distance from the start ``y_0`` to the segment ``[y_k, y_{k+1}]``; the first turn
ends at the first ``k`` after the run has left a ball of radius ``leave`` around ``y_0`` where
the gap is below ``tol``.  A branch that leaves the ``Omega`` window or ends otherwise has no
such ``k`` and is not closed.
"""

from __future__ import annotations

import attrs
import numpy as np

from contcore.errors import ProblemSpecError
from contcore_recipes.rebuilders import resumable


def _scaled_coordinates(branch) -> np.ndarray:
    size = sum(branch.column(c) for c in branch.columns if c.startswith("ptp."))
    y = np.column_stack([branch.column("Omega"), branch.column("T"), size])
    return y / np.maximum(np.ptp(y, axis=0), np.finfo(float).tiny)


def first_turn(branch, *, tol: float = 2e-2, leave: float = 0.2) -> tuple[int | None, float]:
    """``(k, gap)``: the last point index of the first turn and its closure gap (``(None, min gap)`` if open).

    The run must go in one direction from its start (``Settings(directions=(1,))``).
    """
    if np.any(branch.column("direction") != branch.column("direction")[0]):
        raise ProblemSpecError(f"run {branch.name!r} goes both ways from its start; run one direction")
    y = _scaled_coordinates(branch)
    y0 = y[0]
    seg = y[1:] - y[:-1]
    lam = np.clip(np.einsum("ij,ij->i", y0 - y[:-1], seg) / np.maximum(np.einsum("ij,ij->i", seg, seg), 1e-300),
                  0.0, 1.0)
    gap = np.linalg.norm(y[:-1] + lam[:, None] * seg - y0, axis=1)
    away = np.flatnonzero(np.linalg.norm(y - y0, axis=1) > leave)
    if away.size == 0:
        return None, float("inf")
    later = np.arange(gap.size) >= away[0]
    closing = np.flatnonzero(later & (gap < tol))
    if closing.size == 0:
        return None, float(gap[later].min()) if np.any(later) else float("inf")
    k = int(closing[0])
    # the segment k .. k+1 passes the start: keep the points up to k + 1
    return k + 1, float(gap[k])


def truncated(branch, stop: int):
    """The branch's points ``0 .. stop`` (and the labelled points among them) as a new :class:`Branch`."""
    if not 0 <= stop < branch.n_points:
        raise ProblemSpecError(f"`stop` = {stop} is not a point of run {branch.name!r} ({branch.n_points} points)")
    columns = {k: np.asarray(v)[: stop + 1] for k, v in branch.columns.items()}
    specials = tuple(p for p in branch.special_points if p.index <= stop)
    return attrs.evolve(branch, columns=columns, solutions=tuple(branch.solutions[: stop + 1]),
                        special_points=specials, message=branch.message + f"; first turn: points 0..{stop}")


def isola_turn(study, rom, omega: float, x0, *, eps: float, name: str, omega_range, max_steps: int = 220,
               reference: str | None = None, outputs=None, ntst: int = 60, n_cycle: int = 256,
               **simulation):
    """Simulate from ``x0`` at ``omega``, continue the stable cycle in one direction, keep its first turn.

    The run (``name``) goes through :func:`contcore_recipes.isolas` with
    ``Settings(directions=(1,), max_steps=max_steps)``; its first point is the simulated
    cycle converged by collocation.  The ``amp.<output>`` columns are recomputed with
    ``n_cycle`` samples per cycle: these cycles are long (``T ~ 400``, about 2500 forcing
    periods) and 48 samples leave a visible sampling noise of ~1 % in the amplitude.

    Returns
    -------
    (Branch or None, float, IsolaReport)
        The first turn (None if the branch did not close within ``max_steps``), the closure
        gap (see the module docstring) and the report (``reference_distance`` to ``reference``).
    """
    rom = resumable(rom)  # its runs resume from a label (a script's reduced model too)
    from contcore_recipes.isolas import ISOLA_SETTINGS, isolas

    settings = attrs.evolve(ISOLA_SETTINGS, directions=(1,), max_steps=int(max_steps))
    reports = isolas(study, rom, [omega], [x0], eps=eps, reference=reference, omega_range=omega_range,
                     ntst=ntst, settings=settings, prefix=name, outputs=outputs, **simulation)
    if not reports:
        raise ProblemSpecError(f"no stable ROM cycle reached from `x0` = {np.asarray(x0)} at Omega = {omega}")
    report = reports[0]
    from contcore_recipes.amplitudes import add_torus_amplitudes

    branch = add_torus_amplitudes(study, report.run, rom, outputs, n_cycle=int(n_cycle))
    stop, gap = first_turn(branch)
    return (None if stop is None else truncated(branch, stop)), gap, report
