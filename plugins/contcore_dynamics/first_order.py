r"""The first-order form of a small :class:`MechanicalSystem` as a forced :class:`VectorField`.

.. math::

    \dot x = v, \qquad
    \dot v = M^{-1}\bigl(\varepsilon (a_c \cos\Omega t + a_s \sin\Omega t) - C v - K x - f(x, v)\bigr),

with state ``(x, v)`` and parameters ``(Omega, eps)`` (paper eq. (eom-second-full) in
first-order form). ``M`` is inverted densely: this is for systems of tens of DOF (the
two-DOF oscillator, Galerkin beams); finite-element models use
:mod:`contcore_dynamics.generalized_alpha`.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from attrs import field, frozen

from contcore_model.vector_field import VectorField

PARAMETERS = ("Omega", "eps")


def _dense(a) -> np.ndarray:
    return a.toarray() if sp.issparse(a) else np.asarray(a, float)


@frozen(eq=False)
class FirstOrderForm:
    """Right-hand side and Jacobians of the first-order form (picklable: no closures).

    Parameters
    ----------
    system : MechanicalSystem
        The mechanical system.
    """

    system: object
    _minv: np.ndarray = field(init=False, repr=False)
    _c: np.ndarray = field(init=False, repr=False)
    _k: np.ndarray = field(init=False, repr=False)

    def __attrs_post_init__(self):
        for name, value in (
            ("_minv", np.linalg.inv(_dense(self.system.M))),
            ("_c", _dense(self.system.C)),
            ("_k", _dense(self.system.K)),
        ):
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    def rhs(self, t, z, p):
        """``(x', v')`` at ``z = (x, v)`` of shape ``(2n,)`` or ``(2n, m)``."""
        n = self.system.n
        z = np.asarray(z, float)
        p = np.asarray(p, float)
        x, v = z[:n], z[n:]
        omega, eps = p[0], p[1]
        phase = omega * np.asarray(t, float)
        load = eps * self.system.forcing.at(phase)
        if load.ndim < x.ndim:
            load = load[:, None]
        force = load - self._c @ v - self._k @ x
        force = force - self.system.internal_force(x, v)
        return np.concatenate([v, self._minv @ force], axis=0)

    def jacobian_state(self, t, z, p):
        """``d(x', v')/d(x, v)``, ``(2n, 2n)`` or ``(2n, 2n, m)``."""
        z = np.asarray(z, float)
        if z.ndim == 2:
            return np.stack([self.jacobian_state(t, z[:, k], p) for k in range(z.shape[1])], axis=2)
        n = self.system.n
        fx, fv = self.system.internal_force_jacobian(z[:n], z[n:])
        minv = self._minv
        top = np.hstack([np.zeros((n, n)), np.eye(n)])
        bottom = -minv @ np.hstack([self._k + _dense(fx), self._c + _dense(fv)])
        return np.vstack([top, bottom])

    def jacobian_parameters(self, t, z, p):
        """``d(x', v')/d(Omega, eps)``, ``(2n, 2)`` or ``(2n, 2, m)``."""
        n = self.system.n
        z = np.asarray(z, float)
        p = np.asarray(p, float)
        t = np.asarray(t, float)
        omega, eps = p[0], p[1]
        phase = omega * t
        forcing = self.system.forcing
        d_phase = (
            -np.multiply.outer(forcing.amplitude_cos, np.sin(phase))
            + np.multiply.outer(forcing.amplitude_sin, np.cos(phase))
        )
        minv = self._minv
        d_omega = minv @ (eps * d_phase * t)
        d_eps = minv @ forcing.at(phase)
        if z.ndim == 2:
            m = z.shape[1]
            d_omega = np.broadcast_to(d_omega.reshape(n, -1), (n, m))
            d_eps = np.broadcast_to(d_eps.reshape(n, -1), (n, m))
        zeros = np.zeros_like(d_omega)
        return np.stack(
            [np.concatenate([zeros, d_omega], axis=0), np.concatenate([zeros, d_eps], axis=0)],
            axis=1,
        )


def first_order_field(system) -> VectorField:
    """The forced first-order :class:`VectorField` of ``system``, parameters ``(Omega, eps)``.

    Parameters
    ----------
    system : MechanicalSystem
        A small system (``M`` is inverted densely).

    Returns
    -------
    VectorField
        Non-autonomous, ``period_parameter = "Omega"``, states ``x0.., v0..``; picklable
        whenever ``system`` is.
    """
    form = FirstOrderForm(system)
    n = system.n
    return VectorField(
        dim=2 * n,
        parameters=PARAMETERS,
        f=form.rhs,
        dfdx=form.jacobian_state,
        dfdp=form.jacobian_parameters,
        autonomous=False,
        period_parameter="Omega",
        state_names=tuple(f"x{i}" for i in range(n)) + tuple(f"v{i}" for i in range(n)),
        name=f"first-order form of {system.name}",
    )
