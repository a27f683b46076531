"""Vector fields ``x' = f(x, p)`` (autonomous) or ``x' = f(t, x, p)`` (forced).

The shared currency of the equilibrium, collocation and periodic-orbit plugins: a problem
package or the SSM plugin builds a :class:`VectorField`, the plugins continue it.

Calling convention (vectorized over ``m`` states at once):

* ``f(x, p)`` with ``x`` of shape ``(dim,)`` or ``(dim, m)`` and ``p`` of shape ``(npar,)``
  or ``(npar, m)`` returns ``(dim,)`` or ``(dim, m)``;
* ``dfdx(x, p)`` returns ``(dim, dim)`` or ``(dim, dim, m)``;
* ``dfdp(x, p)`` returns ``(dim, npar)`` or ``(dim, npar, m)``;
* for a non-autonomous field every callable takes ``t`` first: ``f(t, x, p)`` with ``t`` a
  scalar or of shape ``(m,)``.

Missing Jacobians are replaced by central finite differences (:func:`jacobian_x`).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import scipy.sparse as sp
from attrs import field, frozen

from contcore.errors import ProblemSpecError
from contcore.rebuild import RebuildSpec


@frozen(kw_only=True, eq=False)
class VectorField:
    """A smooth vector field with named parameters.

    Parameters
    ----------
    dim : int
        State dimension.
    parameters : tuple of str
        Parameter names, in the order of the vector ``p``.
    f : callable
        The right-hand side (see module docstring for the calling convention).
    dfdx, dfdp : callable or None
        Analytic Jacobians with respect to state and parameters.
    autonomous : bool
        ``False`` if the callables take the time ``t`` first.
    period_parameter : str or None
        For a forced field: the parameter ``Omega`` with period ``T = 2 pi / Omega``.
    state_names : tuple of str
        Names of the state components (defaults to ``x0, x1, ...``).
    name : str
        Human-readable name.
    rebuild : RebuildSpec or None
        How to re-create this field from JSON data: the registered rebuilder (a field source,
        e.g. a problem package's model reduced at given parameters) and its arguments.
        Problems built from a field that has one can be rebuilt at a saved point
        (:mod:`contcore.rebuild`), which ``contcore resume`` needs.
    """

    dim: int
    parameters: tuple = field(converter=tuple)
    f: Callable
    dfdx: Callable | None = None
    dfdp: Callable | None = None
    autonomous: bool = True
    period_parameter: str | None = None
    state_names: tuple = field(converter=tuple, default=())
    name: str = "vector field"
    rebuild: RebuildSpec | None = None

    def __attrs_post_init__(self):
        if isinstance(self.dim, (bool, np.bool_)) or not isinstance(self.dim, (int, np.integer)):
            raise ProblemSpecError(f"VectorField: `dim` = {self.dim!r} must be an integer >= 1")
        if self.dim < 1:
            raise ProblemSpecError(f"VectorField: `dim` = {self.dim} must be >= 1")
        if not all(isinstance(name, str) for name in self.parameters):
            raise ProblemSpecError(f"VectorField: `parameters` = {self.parameters!r} must be names (str)")
        for label in ("f", "dfdx", "dfdp"):
            value = getattr(self, label)
            if not callable(value) and (label == "f" or value is not None):
                raise ProblemSpecError(f"VectorField: `{label}` = {value!r} is not callable")
        if not self.state_names:
            object.__setattr__(self, "state_names", tuple(f"x{i}" for i in range(self.dim)))
        if len(self.state_names) != self.dim:
            raise ProblemSpecError(
                f"VectorField: {len(self.state_names)} `state_names` for dim = {self.dim}"
            )
        if len(set(self.parameters)) != len(self.parameters):
            raise ProblemSpecError(f"VectorField: duplicate parameter names in {self.parameters}")
        if self.period_parameter is not None and self.period_parameter not in self.parameters:
            raise ProblemSpecError(
                f"VectorField: `period_parameter` {self.period_parameter!r} is not one of "
                f"the parameters {self.parameters}"
            )

    @property
    def npar(self) -> int:
        """Number of parameters."""
        return len(self.parameters)

    def parameter_index(self, name: str) -> int:
        """Position of parameter ``name`` in ``p``; a clear error for unknown names."""
        try:
            return self.parameters.index(name)
        except ValueError:
            raise ProblemSpecError(
                f"unknown parameter {name!r}; {self.name} has parameters {self.parameters}"
            ) from None

    def _args(self, t, x, p):
        return (x, p) if self.autonomous else (t, x, p)

    def rhs(self, x, p, t=0.0) -> np.ndarray:
        """``f`` at (t, x, p), whatever the autonomy of the field; a complex value or one of
        another shape than ``x`` raises (its imaginary part is never dropped)."""
        out = self._checked("f", self.f(*self._args(t, x, p)))
        if out.shape != np.shape(x) and out.size == np.size(x) and np.ndim(x) == 1:
            out = out.reshape(np.shape(x))  # e.g. a scalar returned by a 1-D field
        if out.shape != np.shape(x):
            raise ProblemSpecError(f"VectorField {self.name!r}: `f` returned shape {out.shape} for a state "
                                   f"of shape {np.shape(x)}")
        return out

    def _checked(self, label: str, value) -> np.ndarray:
        out = np.asarray(value)
        if out.dtype.kind not in "biuf":
            raise ProblemSpecError(
                f"VectorField {self.name!r}: `{label}` returned dtype {out.dtype}; a real vector field "
                "must return real numbers (write a complex field as its real and imaginary parts)")
        return out

    def _check_shape(self, label: str, jac, x, columns: int):
        # at a single state the shape is fixed; a batch of states may come in either layout
        # ((dim, k, m) or m matrices), which the vectorized callers handle
        expected = (self.dim, columns)
        if np.ndim(x) == 1 and jac.shape != expected:
            raise ProblemSpecError(f"VectorField {self.name!r}: `{label}` returned shape {jac.shape}, "
                                   f"expected {expected}")
        return jac

    def jacobian_x(self, x, p, t=0.0) -> np.ndarray:
        """``df/dx``, analytic if provided (sparse matrices stay sparse), else central
        differences (vectorized)."""
        if self.dfdx is not None:
            jac = self.dfdx(*self._args(t, x, p))
            jac = jac if sp.issparse(jac) else self._checked("dfdx", jac)
            if sp.issparse(jac) and jac.dtype.kind not in "biuf":
                raise ProblemSpecError(f"VectorField {self.name!r}: `dfdx` returned dtype {jac.dtype}; "
                                       "pass a real Jacobian")
            return self._check_shape("dfdx", jac, x, self.dim)
        return _central_difference(lambda xx: self.rhs(xx, p, t), np.asarray(x, float))

    def jacobian_p(self, x, p, t=0.0, columns=None) -> np.ndarray:
        """``df/dp``, analytic if provided, else central differences (vectorized).

        ``columns`` (parameter indices, default all) selects the columns ``df/dp_j`` returned,
        in that order: a continuation needs only those of its free parameters.  Central
        differences are then taken in those parameters only (each column is the same as in
        the full Jacobian); an analytic ``dfdp`` is evaluated whole and sliced.
        """
        if self.dfdp is not None:
            jac = self._check_shape("dfdp", self._checked("dfdp", self.dfdp(*self._args(t, x, p))), x, self.npar)
            return jac if columns is None else jac[:, np.asarray(columns, dtype=np.int64)]
        return _central_difference(lambda pp: self.rhs(x, pp, t), np.asarray(p, float), columns)


def real_vector(value, label: str) -> np.ndarray:
    """``value`` as a flat float vector; complex or non-numeric input raises (never cast)."""
    try:
        arr = np.asarray(value)
    except ValueError as exc:
        raise ProblemSpecError(f"`{label}` is not a numeric vector ({exc})") from None
    if arr.dtype.kind not in "biuf":
        raise ProblemSpecError(f"`{label}` has dtype {arr.dtype}; pass real numbers")
    return arr.astype(float).reshape(-1)


def _central_difference(fun, y: np.ndarray, columns=None) -> np.ndarray:
    """Columns ``(fun(y + h e_j) - fun(y - h e_j)) / 2h`` for ``j`` in ``columns`` (default
    all); ``y`` is ``(k,)`` or ``(k, m)``."""
    cols = []
    for j in range(y.shape[0]) if columns is None else columns:
        h = 1e-6 * max(1.0, float(np.max(np.abs(y[j]))))
        yp, ym = y.copy(), y.copy()
        yp[j] += h
        ym[j] -= h
        cols.append((fun(yp) - fun(ym)) / (2 * h))
    return np.stack(cols, axis=1)


def check_curve_parameters(field: VectorField, params) -> tuple:
    """The two parameters of a codimension-two curve, validated against ``field.parameters``.

    Raises :class:`~contcore.errors.ProblemSpecError` unless ``params`` names two different
    parameters of ``field``."""
    params = (params,) if isinstance(params, str) else tuple(params)
    if len(params) != 2 or len(set(params)) != 2:
        raise ProblemSpecError(f"`params` must name two different parameters, got {params}")
    for name in params:
        field.parameter_index(name)
    return params
