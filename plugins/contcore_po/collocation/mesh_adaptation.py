"""Error estimate of a collocation solution and mesh adaptation by equidistribution.

With degree-``m`` polynomials (``m = ncol``) the ``m``-th derivative ``D_i`` is constant on
each interval; the ``(m + 1)``-th derivative at mesh point ``tau_i`` is estimated by the
divided difference ``2 (D_i - D_{i-1}) / (h_{i-1} + h_i)`` (Russell & Christiansen 1978; AUTO's
mesh adaptation), averaged onto the intervals.  The local error indicator is

.. math:: e_i = \\frac{\\omega_m (h_i \\, \\phi_i)^{m+1}}{(m + 1)!}, \\qquad
          \\phi_i = \\| x^{(m+1)} \\|_{\\infty, i}^{1/(m+1)},
          \\qquad \\omega_m = \\max_{s \\in [0, 1]} \\prod_j |s - b_j|,

the interpolation-error bound of the degree-``m`` polynomial through the base points,

and the new mesh equidistributes ``int phi dtau``, which makes every ``e_i`` equal to
``omega_m (G / ntst)^{m+1} / (m+1)!`` with ``G = int_0^1 phi``.  ``ntst`` is chosen from that
prediction so that the largest ``e_i`` meets the tolerance, within user bounds.
"""

from __future__ import annotations

from math import factorial

import numpy as np
from attrs import field, frozen, validators

from contcore.errors import ProblemSpecError
from contcore_po.collocation.mesh import Mesh


@frozen(kw_only=True)
class MeshAdaptation:
    """When and how to adapt the mesh between continuation steps.

    Parameters
    ----------
    tol : float
        Target for the largest local error indicator ``e_i`` (units of the state).
    ntst_min, ntst_max : int
        Bounds on the number of intervals.
    every : int
        Adapt every ``every`` accepted steps.
    """

    tol: float = field(default=1e-7, validator=validators.gt(0))
    ntst_min: int = field(default=10, validator=validators.ge(1))
    ntst_max: int = field(default=400, validator=validators.ge(1))
    every: int = field(default=1, validator=validators.ge(1))

    def __attrs_post_init__(self):
        if self.ntst_min > self.ntst_max:
            raise ProblemSpecError(
                f"MeshAdaptation: `ntst_min` = {self.ntst_min} exceeds `ntst_max` = {self.ntst_max}"
            )


def derivative_density(mesh: Mesh, x: np.ndarray, periodic: bool = True) -> np.ndarray:
    """``||x^{(m+1)}||_inf`` per interval (derivatives in ``tau``), shape ``(ntst,)``."""
    m = mesh.ncol
    h = mesh.h
    d = np.einsum("j,ijd->id", mesh.basis.highest, mesh.interval_states(x))
    d = d / h[:, None] ** m
    if mesh.ntst == 1:
        return np.zeros(1)
    jumps = 2.0 * (d[1:] - d[:-1]) / (h[1:] + h[:-1])[:, None]  # at inner mesh points
    if periodic:
        wrap = 2.0 * (d[:1] - d[-1:]) / (h[0] + h[-1])
        at_points = np.concatenate([wrap, jumps, wrap])
    else:
        at_points = np.concatenate([jumps[:1], jumps, jumps[-1:]])
    return 0.5 * (np.max(np.abs(at_points[:-1]), axis=1) + np.max(np.abs(at_points[1:]), axis=1))


def error_estimate(mesh: Mesh, x: np.ndarray, periodic: bool = True) -> np.ndarray:
    """Local error indicators ``e_i = omega_m h_i^{m+1} ||x^{(m+1)}||_i / (m+1)!``, ``(ntst,)``."""
    m = mesh.ncol
    scale = mesh.basis.nodal_bound / factorial(m + 1)
    return scale * mesh.h ** (m + 1) * derivative_density(mesh, x, periodic)


def equidistributed_mesh(mesh: Mesh, x: np.ndarray, ntst: int, periodic: bool = True) -> Mesh:
    """A mesh of ``ntst`` intervals on which ``int phi dtau`` is the same for each interval.

    ``phi`` is floored at 1 % of its mean so that flat stretches still get intervals.
    """
    return _equidistributed(mesh, derivative_density(mesh, x, periodic) ** (1.0 / (mesh.ncol + 1)), ntst)


def _equidistributed(mesh: Mesh, phi: np.ndarray, ntst: int) -> Mesh:
    """:func:`equidistributed_mesh` from ``phi`` per interval."""
    phi = np.maximum(phi, 1e-2 * max(float(np.mean(phi)), 1e-300))
    cumulative = np.concatenate([[0.0], np.cumsum(phi * mesh.h)])
    targets = np.linspace(0.0, cumulative[-1], ntst + 1)
    breaks = np.interp(targets, cumulative, mesh.breaks)
    breaks[0], breaks[-1] = 0.0, 1.0
    return Mesh(breaks, mesh.basis)


def adapted_mesh(mesh: Mesh, x: np.ndarray, settings: MeshAdaptation, periodic: bool = True) -> Mesh | None:
    """The new mesh for ``x``, or ``None`` when the current one meets ``settings.tol``.

    ``ntst`` changes when the equidistributed prediction needs more intervals than now, or
    fewer than half of them (hysteresis avoids remeshing back and forth).  The derivative
    density is computed once for the error indicators, the prediction and the new mesh.
    """
    m = mesh.ncol
    h = mesh.h
    density = derivative_density(mesh, x, periodic)
    scale = mesh.basis.nodal_bound / factorial(m + 1)
    err = scale * h ** (m + 1) * density
    phi = density ** (1.0 / (m + 1))
    total = float(np.sum(phi * h))
    need = int(np.ceil(total * (scale / settings.tol) ** (1.0 / (m + 1))))
    ntst = mesh.ntst
    if need > ntst or need < ntst // 2:
        ntst = need
    ntst = min(max(ntst, settings.ntst_min), settings.ntst_max)
    if ntst == mesh.ntst and float(np.max(err)) <= settings.tol:
        return None
    return _equidistributed(mesh, phi, ntst)


def transfer(old: Mesh, new: Mesh, x: np.ndarray) -> np.ndarray:
    """Base-point values ``x`` (N_old, dim) of the piecewise polynomial, evaluated on ``new``."""
    return old.evaluate(x, new.base_times)
