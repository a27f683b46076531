r"""Isotropic, homogeneous plane-stress shell section (Kirchhoff material).

Membrane stiffness per unit area and bending rigidity (spec shell_fe.md, Sects. 5-6):

.. math:: A_m = \frac{E h}{1-\nu^2}\,S,\qquad D_b = \frac{E h^3}{12(1-\nu^2)}\,S,\qquad
          S = \begin{bmatrix}1&\nu&0\\ \nu&1&0\\ 0&0&(1-\nu)/2\end{bmatrix},

acting on the engineering strains ``(e_x, e_y, gamma_xy)`` and curvatures
``(w_xx, w_yy, 2 w_xy)``.
"""

from __future__ import annotations

import numpy as np
from attrs import frozen

from contcore.errors import ProblemSpecError


@frozen(kw_only=True)
class ShellSection:
    """Material and thickness of a homogeneous shell.

    Parameters
    ----------
    youngs_modulus : float
        ``E`` [Pa].
    poisson_ratio : float
        ``nu``, in (-1, 0.5).
    density : float
        ``rho`` [kg/m^3].
    thickness : float
        ``h`` [m].
    """

    youngs_modulus: float
    poisson_ratio: float
    density: float
    thickness: float

    def __attrs_post_init__(self):
        for name in ("youngs_modulus", "density", "thickness"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ProblemSpecError(f"ShellSection: `{name}` = {value!r} must be positive and finite")
        if not -1.0 < self.poisson_ratio < 0.5:
            raise ProblemSpecError(
                f"ShellSection: `poisson_ratio` = {self.poisson_ratio!r} must lie in (-1, 0.5)"
            )

    def _shape(self) -> np.ndarray:
        nu = self.poisson_ratio
        return np.array([[1.0, nu, 0.0], [nu, 1.0, 0.0], [0.0, 0.0, (1.0 - nu) / 2]])

    @property
    def membrane_modulus(self) -> float:
        """``E h / (1 - nu^2)`` [N/m]."""
        return self.youngs_modulus * self.thickness / (1.0 - self.poisson_ratio**2)

    @property
    def bending_rigidity(self) -> float:
        """``D = E h^3 / (12 (1 - nu^2))`` [N m]."""
        return self.youngs_modulus * self.thickness**3 / (12.0 * (1.0 - self.poisson_ratio**2))

    @property
    def membrane_matrix(self) -> np.ndarray:
        """``A_m`` (3, 3) [N/m]."""
        return self.membrane_modulus * self._shape()

    @property
    def bending_matrix(self) -> np.ndarray:
        """``D_b`` (3, 3) [N m]."""
        return self.bending_rigidity * self._shape()

    @property
    def mass_per_area(self) -> float:
        """``rho h`` [kg/m^2]."""
        return self.density * self.thickness
