"""Sampled solutions of an initial-value problem."""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.arrays import readonly_float
from contcore.errors import ProblemSpecError


def _optional_readonly(a):
    return None if a is None else readonly_float(a)


@frozen(kw_only=True, eq=False)
class Trajectory:
    """A trajectory sampled at times ``t``.

    For a first-order field ``state`` is the state ``x(t)``; for a mechanical system it is the
    stacked ``(x, x')`` of length ``2 n_dof`` and :attr:`x`, :attr:`v` are its halves.

    Parameters
    ----------
    t : (m,) array
        Sample times.
    state : (dim, m) array
        States at the sample times (column ``k`` at ``t[k]``).
    names : tuple of str
        Names of the state components (may be empty).
    n_dof : int or None
        Number of mechanical degrees of freedom when ``state = (x, x')``.
    acceleration : (n_dof, m) array or None
        ``x''`` at the samples, where the integrator carries it (generalized-alpha, Newmark).
    success : bool
        Whether the integration reached the final time.
    message : str
        The integrator's account of how it ended.
    stats : dict
        Work counters (right-hand-side evaluations, factorizations, Newton iterations...).
    """

    t: np.ndarray = field(converter=readonly_float)
    state: np.ndarray = field(converter=readonly_float)
    names: tuple = field(converter=tuple, default=())
    n_dof: int | None = None
    acceleration: np.ndarray | None = field(converter=_optional_readonly, default=None)
    success: bool = True
    message: str = ""
    stats: dict = field(factory=dict, converter=dict)

    def __attrs_post_init__(self):
        if self.t.ndim != 1 or self.state.ndim != 2 or self.state.shape[1] != self.t.shape[0]:
            raise ProblemSpecError(
                f"Trajectory: `state` has shape {self.state.shape} and `t` {self.t.shape}; "
                "expected state (dim, m) with m = len(t)"
            )
        if self.n_dof is not None and self.state.shape[0] != 2 * self.n_dof:
            raise ProblemSpecError(
                f"Trajectory: `n_dof` = {self.n_dof} but `state` has {self.state.shape[0]} rows; "
                "a mechanical state stacks (x, x') with 2 n_dof rows"
            )

    @property
    def dim(self) -> int:
        """State dimension."""
        return self.state.shape[0]

    @property
    def final_state(self) -> np.ndarray:
        """The last sampled state."""
        return self.state[:, -1]

    @property
    def x(self) -> np.ndarray:
        """Displacements ``x(t)`` of a mechanical trajectory, ``(n_dof, m)``."""
        return self.state[: self._mechanical_n()]

    @property
    def v(self) -> np.ndarray:
        """Velocities ``x'(t)`` of a mechanical trajectory, ``(n_dof, m)``."""
        return self.state[self._mechanical_n() :]

    def _mechanical_n(self) -> int:
        if self.n_dof is None:
            raise ProblemSpecError(
                "Trajectory: `x` and `v` exist only for mechanical trajectories (n_dof set); "
                "use `state` for a first-order field"
            )
        return self.n_dof
