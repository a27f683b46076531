r"""Fast long simulations of a small polynomial :class:`~contcore_model.MechanicalSystem`.

For a few degrees of freedom the general tensor evaluation of ``system.first_order_field()``
costs far more in per-call overhead than in arithmetic; a simulation over thousands of forcing
periods calls it millions of times.  Here each homogeneous degree-``d`` term
``f_i = sum_k v_k prod_a z_{c_{k,a}}`` (``z = (x, x')``) is summed once into a dense tensor
``T[i, j_1, ..., j_d]`` and contracted with ``z`` by ``tensordot`` at each call:

.. math:: \dot x = v,\qquad \dot v = M^{-1}\bigl(\varepsilon(a_c\cos\Omega t + a_s\sin\Omega t)
          - C v - K x - \textstyle\sum_d T_d \cdot z^{\otimes d}\bigr).

The same equations as :func:`contcore_model.first_order_field.first_order_field` (the tests
compare the two), for systems with ``(2n)^d`` small enough to store densely.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_ivp

from contcore.errors import ConvergenceError, ProblemSpecError

MAX_DENSE_ENTRIES = 2_000_000


def _dense(a) -> np.ndarray:
    return a.toarray() if sp.issparse(a) else np.asarray(a, float)


class DenseFirstOrder:
    """Right-hand side ``z' = F(t, z)`` of a small mechanical system at fixed ``(Omega, eps)``.

    Parameters
    ----------
    system : MechanicalSystem
        Dense or sparse, with polynomial nonlinearity.
    Omega, eps : float
        Forcing frequency and amplitude.
    """

    def __init__(self, system, Omega: float, eps: float | None = None):
        n = system.n
        self.n, self.Omega = n, float(Omega)
        self.eps = float(system.eps if eps is None else eps)
        minv = np.linalg.inv(_dense(system.M))
        self._stiffness = minv @ _dense(system.K)
        self._damping = minv @ _dense(system.C)
        self._a_c = self.eps * minv @ np.asarray(system.forcing.amplitude_cos, float)
        self._a_s = self.eps * minv @ np.asarray(system.forcing.amplitude_sin, float)
        self._tensors = []
        for tensor in system.nonlinearity:
            if not tensor.nnz:
                continue
            shape = (n,) + (2 * n,) * tensor.degree
            if np.prod(shape) > MAX_DENSE_ENTRIES:
                raise ProblemSpecError(
                    f"DenseFirstOrder: a degree-{tensor.degree} tensor of {system.name} would have "
                    f"{np.prod(shape)} dense entries; use system.first_order_field() for large models"
                )
            dense = np.zeros(shape)
            np.add.at(dense, (tensor.rows, *tensor.cols.T), tensor.values)
            self._tensors.append(np.tensordot(minv, dense, axes=(1, 0)))

    def __call__(self, t, z):
        """``(x', v')`` at time ``t`` and state ``z = (x, v)`` of shape ``(2n,)``."""
        n = self.n
        x, v = z[:n], z[n:]
        phase = self.Omega * t
        acc = self._a_c * np.cos(phase) + self._a_s * np.sin(phase) - self._stiffness @ x - self._damping @ v
        for tensor in self._tensors:
            term = tensor
            while term.ndim > 1:
                term = term @ z
            acc = acc - term
        return np.concatenate([v, acc])

    def simulate(self, z0, n_periods: int, samples_per_period: int = 1, rtol: float = 1e-9,
                 atol: float = 1e-12):
        """States ``(2n, n_periods * samples_per_period + 1)`` at uniform times from ``t = 0``.

        Every ``samples_per_period``-th column is a point of the stroboscopic section.
        """
        period = 2 * np.pi / self.Omega
        times = np.arange(n_periods * samples_per_period + 1) * period / samples_per_period
        sol = solve_ivp(self, (0.0, times[-1]), np.asarray(z0, float), method="DOP853", t_eval=times,
                        rtol=rtol, atol=atol)
        if not sol.success:
            raise ConvergenceError(f"simulation over {n_periods} forcing periods failed: {sol.message}")
        return sol.y
