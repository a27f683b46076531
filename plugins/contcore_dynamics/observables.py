r"""Scalar observables ``g(x)`` of a state and their gradients, for event-defined sections.

The section "maxima of ``g``" is ``{dg/dt = grad g(x) . f(t, x, p) = 0, d^2 g/dt^2 < 0}``;
the paper's ROM sections use ``g = rho_1 cos theta_1`` (polar ROM, i.e. ``Re z_1``),
``rho_2 cos theta_2`` and ``rho_1 sin theta_1`` (spec ssm.md 5.4).
"""

from __future__ import annotations

import numpy as np
from attrs import field, frozen

from contcore.errors import ProblemSpecError

_KINDS = ("linear", "polar_cosine", "polar_sine")


@frozen(kw_only=True, eq=False)
class Observable:
    r"""A scalar observable: ``w . x`` or ``x_r cos x_t`` or ``x_r sin x_t``.

    Parameters
    ----------
    kind : str
        ``"linear"``, ``"polar_cosine"`` or ``"polar_sine"``.
    weights : (dim,) array or None
        For ``linear``.
    rho_index, theta_index : int
        For the polar kinds: positions of the amplitude and the angle in the state.
    name : str
        Label for plots and results.
    """

    kind: str
    weights: np.ndarray | None = field(default=None)
    rho_index: int = 0
    theta_index: int = 1
    name: str = "g"

    def __attrs_post_init__(self):
        if self.kind not in _KINDS:
            raise ProblemSpecError(f"Observable: `kind` = {self.kind!r} must be one of {_KINDS}")
        if self.kind == "linear":
            if self.weights is None:
                raise ProblemSpecError("Observable: a `linear` observable needs `weights`")
            w = np.array(self.weights, dtype=float, copy=True)
            w.setflags(write=False)
            object.__setattr__(self, "weights", w)

    @classmethod
    def component(cls, index: int, dim: int, name: str | None = None) -> "Observable":
        """The state component ``x[index]`` of a ``dim``-dimensional state."""
        if not 0 <= index < dim:
            raise ProblemSpecError(f"Observable: `index` = {index} is not in [0, {dim})")
        w = np.zeros(dim)
        w[index] = 1.0
        return cls(kind="linear", weights=w, name=name or f"x[{index}]")

    def value(self, x) -> np.ndarray:
        """``g(x)`` for ``x`` of shape ``(dim,)`` or ``(dim, m)``."""
        x = np.asarray(x, float)
        if self.kind == "linear":
            return self.weights @ x
        trig = np.cos if self.kind == "polar_cosine" else np.sin
        return x[self.rho_index] * trig(x[self.theta_index])

    def gradient(self, x) -> np.ndarray:
        """``grad g(x)`` for one state ``x`` of shape ``(dim,)``."""
        x = np.asarray(x, float)
        if self.kind == "linear":
            return self.weights
        grad = np.zeros_like(x)
        rho, theta = x[self.rho_index], x[self.theta_index]
        if self.kind == "polar_cosine":
            grad[self.rho_index], grad[self.theta_index] = np.cos(theta), -rho * np.sin(theta)
        else:
            grad[self.rho_index], grad[self.theta_index] = np.sin(theta), rho * np.cos(theta)
        return grad
