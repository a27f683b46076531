r"""Second derivatives of a vector field along a direction, by central differences.

For ``x' = f(x, p)`` with Jacobian ``A = f_x`` the codimension-two systems need the
derivatives of ``A u`` with respect to ``x`` and ``p`` for a fixed vector ``u``.  By the
symmetry of second derivatives,

.. math:: \frac{\partial (A u)_d}{\partial x_e} = \sum_m \frac{\partial^2 f_d}{\partial x_e
          \partial x_m} u_m = \frac{d}{d\varepsilon} \big[f_x(x + \varepsilon u, p)\big]_{de}
          \Big|_{\varepsilon = 0}, \qquad
          \frac{\partial (A u)}{\partial p} = \frac{d}{d\varepsilon}
          f_p(x + \varepsilon u, p)\Big|_{\varepsilon = 0},

so two Jacobian evaluations (not ``dim`` of them) give the whole matrix ``D_u = f_xx[u]``;
central differences make the error ``O(varepsilon^2)``.  Sparse Jacobians stay sparse.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from contcore_model.vector_field import VectorField

#: relative step of the central differences: the cube root of the machine precision
RELATIVE_STEP = 6e-6


def _step(x: np.ndarray, u: np.ndarray) -> float:
    scale = float(np.max(np.abs(u)))
    if scale == 0.0:
        return 0.0
    return RELATIVE_STEP * (1.0 + float(np.max(np.abs(x)))) / scale


def _as_matrix(a):
    return sp.csr_array(a) if sp.issparse(a) else np.asarray(a, dtype=float)


def hessian_x_along(field: VectorField, x: np.ndarray, p: np.ndarray, u: np.ndarray):
    """``D_u = f_xx(x, p)[u]``, the derivative of ``f_x(x, p) u`` with respect to ``x``.

    Returns a ``(dim, dim)`` array, sparse if ``field.jacobian_x`` is sparse.
    """
    h = _step(x, u)
    if h == 0.0:
        a = _as_matrix(field.jacobian_x(x, p))
        return a * 0.0
    plus = _as_matrix(field.jacobian_x(x + h * u, p))
    minus = _as_matrix(field.jacobian_x(x - h * u, p))
    return (plus - minus) / (2.0 * h)


def mixed_along(field: VectorField, x: np.ndarray, p: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``P_u = f_xp(x, p)[u]``, the derivative of ``f_x(x, p) u`` with respect to ``p``: ``(dim, npar)``."""
    h = _step(x, u)
    if h == 0.0:
        return np.zeros((field.dim, field.npar))
    plus = np.asarray(field.jacobian_p(x + h * u, p), float).reshape(field.dim, -1)
    minus = np.asarray(field.jacobian_p(x - h * u, p), float).reshape(field.dim, -1)
    return (plus - minus) / (2.0 * h)


def hessian_form(field: VectorField, x: np.ndarray, p: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``f_xx(x, p)[u, u]`` (the quadratic term of ``f`` along ``u``): ``(dim,)``."""
    return np.asarray(hessian_x_along(field, x, p, u) @ u).reshape(-1)


#: relative step of the second differences in :func:`third_along` (with Richardson
#: extrapolation the truncation error is O(h^4), the rounding error O(eps / h^2))
SECOND_DIFFERENCE_STEP = 1e-3


def third_along(field: VectorField, x: np.ndarray, p: np.ndarray, w: np.ndarray, u) -> np.ndarray:
    """``f_xxx(x, p)[w, w, u]`` from second differences of ``f_x`` along ``w``: ``(dim,)``.

    ``S(h) = (f_x(x + h w) - 2 f_x(x) + f_x(x - h w)) / h^2`` is extrapolated as
    ``(4 S(h) - S(2 h)) / 3`` (Richardson), error ``O(h^4)``; ``u`` may be complex.
    """
    scale = float(np.max(np.abs(w)))
    if scale == 0.0:
        return np.zeros(field.dim, dtype=np.result_type(u, float))
    h = SECOND_DIFFERENCE_STEP * (1.0 + float(np.max(np.abs(x)))) / scale
    zero = _as_matrix(field.jacobian_x(x, p))

    def second(step):
        plus = _as_matrix(field.jacobian_x(x + step * w, p))
        minus = _as_matrix(field.jacobian_x(x - step * w, p))
        return (plus - 2.0 * zero + minus) / (step * step)

    return np.asarray(((4.0 * second(h) - second(2.0 * h)) / 3.0) @ u).reshape(-1)


def bilinear(field: VectorField, x: np.ndarray, p: np.ndarray, u, v) -> np.ndarray:
    """``f_xx(x, p)[u, v]`` for real or complex ``u``, ``v`` (bilinear, no conjugation)."""
    u = np.asarray(u)
    out = hessian_x_along(field, x, p, np.real(u).astype(float)) @ v
    if np.iscomplexobj(u):
        out = out + 1j * (hessian_x_along(field, x, p, np.imag(u).astype(float)) @ v)
    return np.asarray(out).reshape(-1)
