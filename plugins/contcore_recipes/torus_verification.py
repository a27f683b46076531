r"""Full-system invariant tori from the SSM prediction (paper Appendix B, COCO ``Tor`` references).

A limit cycle of the reduced model (ROM) with period ``T_s`` is a predicted invariant 2-torus
of the full system.  Its section ``t = 0 mod T`` (``T = 2 pi / Omega``) is the closed curve
``rom.poincare_points(cycle(s))``, ``s in [0, T_s)``, on which the period map advances ``s``
by ``T``: in the angle ``theta = 2 pi s / T_s`` a rigid rotation by

.. math:: \rho_{\rm ROM} = 2\pi\, T / T_s .

That curve and ``rho`` start Newton's method for the full system's invariant circle
(:func:`contcore_dynamics.invariant_circle.invariant_circle`), which is independent of the SSM
otherwise: the residual is the full model's period map, integrated with its monodromy.
The full torus is swept by the orbits of the circle's points over one forcing period; its
``||output||_inf`` is the amplitude the FRC-QO plots.
"""

from __future__ import annotations

import numpy as np

from contcore.errors import ProblemSpecError
from contcore_dynamics.invariant_circle import InvariantCircle, StroboscopicMap, invariant_circle
from contcore_recipes.validation import cycle_samples


def point_near(branch, omega: float, unstable: int, margin: int = 5) -> int:
    """Index of the point of ``branch`` nearest ``omega`` with ``unstable`` unstable multipliers,
    at least ``margin`` points from any special point (so its stability is unambiguous)."""
    events = np.array([p.index for p in branch.special_points])
    n_unstable = branch.column("n_unstable")
    ok = [k for k in range(branch.n_points)
          if n_unstable[k] == unstable and (events.size == 0 or np.min(np.abs(events - k)) >= margin)]
    if not ok:
        raise ProblemSpecError(f"no point with {unstable} unstable multipliers on the branch")
    return min(ok, key=lambda k: abs(branch.column("Omega")[k] - omega))


def rom_section(rom, branch, index: int, n_samples: int = 256):
    """The predicted section of cycle ``index`` of a FRC-QO run.

    Returns
    -------
    points : (2n, n_samples) array
        Full states on the section at uniform angles ``theta_k = 2 pi k / n_samples``.
    rho : float
        ``2 pi T / T_s`` (radians per forcing period).
    Omega, eps, T_s : float
    """
    omega, eps = float(branch.column("Omega")[index]), float(branch.column("eps")[index])
    period = float(branch.column("T")[index])
    states = cycle_samples(rom, branch, index, n_samples)
    points = rom.poincare_points(states, omega, eps)
    return np.real(points), 2 * np.pi * (2 * np.pi / omega) / period, omega, eps, period


def full_torus(rom, branch, index: int, *, n_modes: int = 10, n_samples: int = 256, tol: float = 1e-8,
               rtol: float = 1e-10, atol: float = 1e-12):
    """The full system's invariant circle started from the ROM's prediction of cycle ``index``.

    Returns ``(circle, prediction)``: the :class:`InvariantCircle` and a dict with the ROM's
    ``points`` (section, ``(2n, n_samples)``), ``rho``, ``Omega``, ``eps``, ``T_s``, and the map.
    """
    points, rho, omega, eps, period = rom_section(rom, branch, index, n_samples)
    field = rom.system.first_order_field()
    period_map = StroboscopicMap(field=field, p=[omega, eps], rtol=rtol, atol=atol)
    circle = invariant_circle(period_map, points, rho, n_modes=n_modes, tol=tol)
    return circle, {"points": points, "rho": rho, "Omega": omega, "eps": eps, "T_s": period, "map": period_map}


def section_distance(circle: InvariantCircle, points, n_dense: int = 4000) -> np.ndarray:
    """Distance of each of ``points`` ``(d, k)`` to the densely sampled circle."""
    curve = circle.sample(n_dense)
    points = np.asarray(points, float)
    return np.array([np.min(np.linalg.norm(curve - p[:, None], axis=0)) for p in points.T])


def circle_diameter(circle: InvariantCircle, n: int = 400) -> float:
    """Largest distance between two samples of the circle."""
    z = circle.sample(n)
    return float(max(np.max(np.linalg.norm(z - z[:, [k]], axis=0)) for k in range(0, n, 4)))


def torus_amplitudes(system, period_map: StroboscopicMap, circle: InvariantCircle, outputs,
                     n_angles: int = 128, n_times: int = 129) -> dict:
    """``{output: max |w . x|}`` over the full torus ``{phi_t(u(theta))}``, ``t in [0, T]``.

    The orbits of ``n_angles`` points of the circle are sampled at ``n_times`` instants of one
    forcing period; the grid maximum is refined by a parabola through its neighbours along
    each axis (periodic in ``theta``; in ``t`` unless the maximum lies at an end).
    """
    theta = 2 * np.pi * np.arange(n_angles) / n_angles
    states = period_map.flow(circle(theta), n_times=n_times)
    result = {}
    for o in outputs:
        a = np.abs(np.tensordot(system.output_weights(o), states[: system.n], axes=(0, 0)))
        j, k = np.unravel_index(int(np.argmax(a)), a.shape)
        neighbours = [(a[(j - 1) % n_angles, k], a[(j + 1) % n_angles, k])]
        if 0 < k < n_times - 1:
            neighbours.append((a[j, k - 1], a[j, k + 1]))
        gain = 0.0
        for y0, y2 in neighbours:
            curvature = y0 - 2 * a[j, k] + y2
            if curvature < 0:
                gain += -((y2 - y0) ** 2) / (8 * curvature)
        result[o] = float(a[j, k] + gain)
    return result
