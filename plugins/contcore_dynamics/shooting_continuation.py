r"""Forced periodic orbits by shooting, continued in ``Omega`` with the kernel.

The unknowns are ``u = (x(0), Omega)``; the zero function is the shooting residual
``r(x(0); Omega, eps) = phi_T(x(0)) - x(0)`` with ``T = 2 pi / Omega`` of an
:class:`~contcore_dynamics.shooting.OdeShooting` or
:class:`~contcore_dynamics.shooting.StructuralShooting` at fixed ``eps``, whose Jacobian
``[Phi(T) - I, dr/dOmega]`` comes with the residual.  The Floquet multipliers are the
eigenvalues of the monodromy ``Phi(T)``; the test function reports PD, SN and NS with the
Floquet test shared by every periodic-orbit method (:class:`ShootingOrbits` implements
:class:`~contcore_model.periodic_orbit_method.PeriodicOrbitMethod`).  This is an independent
route to the same frequency-response curve as forced collocation.
"""

from __future__ import annotations

import numpy as np
from attrs import define

from contcore.problem import ProblemBuilder
from contcore_model.periodic_orbit_method import PeriodicOrbitMethod


@define
class ShootingOrbits(PeriodicOrbitMethod):
    """Shooting's side of the periodic-orbit interface, and the cache of its last integration.

    The kernel asks for residual, Jacobian and tests at the same point: integrate once.

    Parameters
    ----------
    residual : callable
        ``(x0, Omega, eps) -> (r, dr/dx0, dr/dOmega)``.
    eps : float
        Forcing amplitude of the run.
    """

    residual: object
    eps: float
    key: bytes = b""
    value: tuple = ()
    method = "shooting"

    def at(self, v):
        """``(r, dr/dx0, dr/dOmega)`` at ``v = (x0, Omega)``."""
        key = v.tobytes()
        if key != self.key:
            self.value = self.residual(v[:-1], float(v[-1]), self.eps)
            self.key = key
        return self.value

    def multipliers(self, v):
        """Eigenvalues of the monodromy ``Phi(T) = dr/dx0 + I``."""
        return np.linalg.eigvals(self.at(v)[1] + np.eye(v.size - 1))

    def period(self, v) -> float:
        """``2 pi / Omega``."""
        return 2 * np.pi / float(v[-1])

    def initial_state(self, v):
        """``x(0)``: the unknowns but ``Omega``."""
        return np.array(v[:-1], float)


def _residual(v, cache):
    return cache.at(v)[0]


def _jacobian(v, cache):
    _, dr_du, dr_domega = cache.at(v)
    return np.hstack([dr_du, np.asarray(dr_domega).reshape(-1, 1)])


def shooting_problem(residual, x0, Omega: float, eps: float, name: str = "shooting"):
    """Continuation problem of forced periodic orbits by shooting at forcing amplitude ``eps``.

    Parameters
    ----------
    residual : callable
        ``(x0, Omega, eps) -> (r, dr/dx0, dr/dOmega)``, e.g. ``OdeShooting`` or
        ``StructuralShooting``.
    x0 : (dim,) array
        Initial state of the orbit at forcing phase 0 (a guess).
    Omega : float
        Starting forcing frequency; the continuation parameter ``"Omega"``.
    eps : float
        Forcing amplitude, fixed for the run.
    """
    x0 = np.asarray(x0, dtype=float).reshape(-1)
    cache = ShootingOrbits(residual=residual, eps=float(eps))
    b = ProblemBuilder(name=name)
    ix = b.add_unknowns("shooting.x0", x0)
    iw = b.add_unknowns("shooting.Omega", [Omega])
    iv = np.concatenate([ix, iw])
    b.add_zero("shooting.residual", _residual, iv, dim=x0.size, jac=_jacobian, data=cache)
    b.add_parameters(("Omega",), iw)
    cache.add_floquet_test(b, "shooting.floquet", iv, data=cache)
    return b.build()
