"""Maps ``x_{k+1} = g(x_k, p)``, the discrete counterpart of a :class:`VectorField`."""

from __future__ import annotations

from typing import Callable

import numpy as np
from attrs import field, frozen

from contcore.errors import ProblemSpecError


@frozen(kw_only=True, eq=False)
class DiscreteMap:
    """A smooth map with named parameters.

    Parameters
    ----------
    dim : int
        State dimension.
    parameters : tuple of str
        Parameter names, in the order of ``p``.
    g : callable
        ``g(x, p)`` with ``x`` of shape ``(dim,)`` returns the image ``(dim,)``.
    dgdx : callable
        ``dgdx(x, p)`` returns the Jacobian ``(dim, dim)``.
    name : str
        Human-readable name.
    """

    dim: int
    parameters: tuple = field(converter=tuple)
    g: Callable
    dgdx: Callable
    name: str = "map"

    def __attrs_post_init__(self):
        if self.dim < 1:
            raise ProblemSpecError(f"DiscreteMap: `dim` = {self.dim} must be >= 1")

    @property
    def npar(self) -> int:
        """Number of parameters."""
        return len(self.parameters)

    def image(self, x, p) -> np.ndarray:
        """``g(x, p)``."""
        return np.asarray(self.g(x, p), float)

    def jacobian(self, x, p) -> np.ndarray:
        """``dg/dx`` at ``(x, p)``."""
        return np.asarray(self.dgdx(x, p), float)
