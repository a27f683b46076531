r"""Initial states of the coexisting attractors of the beam's reduced model (paper Sect. 4.3-4.4).

At ``eps = 0.01`` the O(3) reduced model (``reduce(beam(), master=(0, 1), order=3,
resonance=(1, 2))``, Cartesian coordinates ``(Re z1, Im z1, Re z2, Im z2)``) has a stable limit
cycle (a stable torus of the full system on an isola: points E and F of paper Fig.
isola_q2&L3) coexisting with a chaotic attractor at ``Omega = 39.4745`` and ``39.4834`` (paper
Fig. chaos&isola).  Which one a simulation reaches depends on the initial state; the states
below lie in the respective basins.  They were found by integrating from perturbations of the
(unstable) fixed point of the ROM and classifying the maxima of ``Re z1`` after 3000 time
units (:func:`contcore_dynamics.classify_steady_state`): the cycles have four maxima per
period (``T = 390.26`` at E, ``382.23`` at F); the chaotic starts give aperiodic maxima and a
positive maximum Lyapunov exponent (paper: 0.0038 and 0.0041).

The chaotic start at F is the one at E with the signs of ``Re z1`` and ``Re z2`` flipped (a
guess that happened to lie in the chaotic basin; no symmetry is implied).
"""

from __future__ import annotations

import numpy as np

from contcore.errors import ProblemSpecError

OMEGA_E = 39.4745
OMEGA_F = 39.4834
EPS = 0.01

_STARTS = {
    OMEGA_E: {"quasi-periodic": (-0.0951, -0.1282, 0.2373, 0.3835),
              "chaotic": (-0.1197, -0.1439, 0.1971, 0.4459)},
    OMEGA_F: {"quasi-periodic": (0.0946, -0.1278, -0.2311, 0.3836),
              "chaotic": (0.1197, -0.1439, -0.1971, 0.4459)},
}


def attractor_start(omega: float, kind: str) -> np.ndarray:
    """ROM state in the basin of the ``kind`` (``"quasi-periodic"`` or ``"chaotic"``) attractor at ``omega``."""
    key = min(_STARTS, key=lambda w: abs(w - float(omega)))
    if abs(key - float(omega)) > 1e-9:
        raise ProblemSpecError(f"`omega` = {omega!r}: basin starts are known at {sorted(_STARTS)} only")
    if kind not in _STARTS[key]:
        raise ProblemSpecError(f"`kind` = {kind!r} must be one of {sorted(_STARTS[key])}")
    return np.array(_STARTS[key][kind], dtype=float)
