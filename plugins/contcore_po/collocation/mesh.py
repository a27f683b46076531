"""A mesh of ``ntst`` intervals on the rescaled time ``tau in [0, 1]``.

The unknown state of a segment is stored at the ``N = ntst * ncol + 1`` base points, the
last base point of interval ``i`` being the first of interval ``i + 1``: continuity between
intervals holds by construction, which removes the ``(ntst - 1) * dim`` continuity
equations of a discontinuous representation.
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore_po.collocation.basis import CollocationBasis, lagrange_values


def _breaks(a) -> np.ndarray:
    arr = np.array(a, dtype=float, copy=True)
    arr.setflags(write=False)
    return arr


@frozen(eq=False)
class Mesh:
    """Interval end points ``0 = tau_0 < ... < tau_ntst = 1`` and the collocation basis.

    Parameters
    ----------
    breaks : (ntst + 1,) array
        Strictly increasing mesh points from 0 to 1.
    basis : CollocationBasis
        Lagrange basis of degree ``ncol``.
    """

    breaks: np.ndarray = field(converter=_breaks)
    basis: CollocationBasis

    def __attrs_post_init__(self):
        b = self.breaks
        if b.ndim != 1 or b.size < 2:
            raise ProblemSpecError(f"Mesh: `breaks` must hold >= 2 points, got shape {b.shape}")
        if abs(b[0]) > 1e-14 or abs(b[-1] - 1.0) > 1e-14 or np.any(np.diff(b) <= 0):
            raise ProblemSpecError(
                "Mesh: `breaks` must increase strictly from 0 to 1, got "
                f"[{b[0]}, ..., {b[-1]}] with min step {np.min(np.diff(b)):.3g}"
            )

    @classmethod
    def uniform(cls, ntst: int, ncol: int) -> "Mesh":
        """``ntst`` equal intervals with ``ncol`` collocation nodes each."""
        if not isinstance(ntst, (int, np.integer)) or ntst < 1:
            raise ProblemSpecError(f"Mesh: `ntst` = {ntst!r} must be a positive integer")
        return cls(np.linspace(0.0, 1.0, ntst + 1), CollocationBasis(ncol))

    @property
    def ntst(self) -> int:
        """Number of intervals."""
        return self.breaks.size - 1

    @property
    def ncol(self) -> int:
        """Collocation nodes (and polynomial degree) per interval."""
        return self.basis.ncol

    @property
    def npoints(self) -> int:
        """Number of base points ``N = ntst * ncol + 1``."""
        return self.ntst * self.ncol + 1

    @property
    def h(self) -> np.ndarray:
        """Interval lengths, shape ``(ntst,)``."""
        return np.diff(self.breaks)

    @property
    def base_times(self) -> np.ndarray:
        """The ``N`` base-point times ``tau`` in ``[0, 1]``."""
        inner = self.breaks[:-1, None] + self.h[:, None] * self.basis.base[None, :-1]
        return np.append(inner.ravel(), 1.0)

    @property
    def node_times(self) -> np.ndarray:
        """Collocation times ``tau_{ik}``, shape ``(ntst, ncol)``."""
        return self.breaks[:-1, None] + self.h[:, None] * self.basis.nodes[None, :]

    def interval_states(self, x: np.ndarray) -> np.ndarray:
        """Base-point states grouped per interval: ``(N, dim) -> (ntst, ncol + 1, dim)``."""
        idx = np.arange(self.ntst)[:, None] * self.ncol + np.arange(self.ncol + 1)[None, :]
        return x[idx]

    def evaluate(self, x: np.ndarray, tau) -> np.ndarray:
        """The piecewise polynomial with base-point values ``x`` (N, dim) at times ``tau``.

        Returns an array of shape ``(len(tau), dim)``; ``tau`` is taken modulo 1 only at
        the right end (``tau = 1`` is the last base point).
        """
        tau = np.atleast_1d(np.asarray(tau, float))
        i = np.clip(np.searchsorted(self.breaks, tau, side="right") - 1, 0, self.ntst - 1)
        s = (tau - self.breaks[i]) / self.h[i]
        xi = self.interval_states(x)[i]  # (m, ncol + 1, dim)
        return np.einsum("mj,mjd->md", lagrange_values(self.basis.base, s), xi)
