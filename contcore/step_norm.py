r"""The step norm of the atlas: weights of the active parameters in the arclength.

Pseudo-arclength continuation (Keller 1977; Doedel, *Lecture notes on numerical analysis of
nonlinear equations*, in Krauskopf, Osinga, Galán-Vioque (eds.), *Numerical continuation
methods for dynamical systems*, Springer 2007) measures the curve of ``H(U) = 0``, ``U = (u, mu)``, in a
norm of the unknowns.  By default that is the Euclidean norm of ``U``.  With weights
``w_k >= 0`` on the active parameters ``mu_k`` it is the weighted (semi-)norm

.. math:: \|V\|_W^2 = V^T W V = \sum_{i \notin P} V_i^2 + \sum_k w_k \sum_{i \in P_k} V_i^2,

``W`` diagonal, where ``P_k`` holds the components of ``U`` that *are* the parameter ``mu_k``:
its entry in the tail ``mu_active`` and, for a parameter that is an unknown of the problem
(:meth:`~contcore.problem.ProblemBuilder.add_parameters`, whose monitor is the identity),
that unknown of ``u`` (:attr:`~contcore.problem.Problem.parameter_unknowns`); ``P`` is their
union.  Every other component keeps the weight 1.

This is AUTO-07p's ``THL`` (a weight per parameter, 0 and 1 the common values; the constant
``THL`` of the AUTO-07p manual) and COCO's weighted projection condition.  Every quantity of a
step follows the norm:

* the tangent ``t`` spans the null space of ``H_U`` and is normalised to ``t^T W t = 1``;
* the corrector solves ``H(U) = 0`` with the arclength condition ``(W t_0)^T (U - U_0) = h``
  (its row is ``W t_0``), so a step of size ``h`` has length ``h`` in ``\|\cdot\|_W``, the
  predictor ``U_0 + h t_0`` lies on that hyperplane, and ``hmin``, ``h0``, ``hmax`` are lengths
  in that norm;
* the angle between consecutive tangents is ``arccos(t_1^T W t_0)``, the recorded arclength
  the sum of the steps' ``(W t_0)^T (U_1 - U_0)``, and the derivatives ``ds:`` of the dense
  output (:mod:`contcore.dense_output`) are along that arclength.

A parameter of weight 0 is left out of the step size: where a family's period grows without
bound as the cycle approaches a homoclinic orbit, the steps are taken in the orbit alone and
the period moves as far as the orbit's change allows (AUTO's demo ``ab`` sets ``THL = {11: 0}``
for its period).  The weight 0 for every active parameter is refused: the state would then be
the only measure of a step, and a curve along which only the parameters move (the trivial
branch ``u = 0`` of a pitchfork) would have no length.  A tangent that is all but along
parameters of weight 0 (``\|t\|_W < 10^{-8} \|t\|``: a unit step would move them by
``10^8``, :data:`DEGENERATE`) is refused at the start point
(:class:`~contcore.errors.StartPointError`) and ends the run as failed, saying so, on a step.

Without weights (the default) every formula is the Euclidean one, evaluated exactly as before
(:attr:`StepNorm.weighted` false).
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Mapping

import numpy as np
from attrs import field, frozen

from contcore.errors import ProblemSpecError

#: The smallest ``||t||_W / ||t||`` of a usable tangent (module docstring).
DEGENERATE = 1e-8


def parameter_weights(value) -> Mapping:
    """``{name: weight}`` as a read-only mapping of floats (``None``: no weights)."""
    if value is None:
        return MappingProxyType({})
    if not isinstance(value, Mapping):
        raise ProblemSpecError(f"`parameter_weights` = {value!r} must be a mapping {{parameter: weight >= 0}}, "
                               "e.g. {'T': 0.0}")
    out = {}
    for name, w in value.items():
        if isinstance(w, (bool, np.bool_)) or not isinstance(w, (int, float, np.integer, np.floating)) \
                or not np.isfinite(w) or w < 0:
            raise ProblemSpecError(f"`parameter_weights` gives {name!r} the weight {w!r}; a weight must be a "
                                   "finite number >= 0 (0 leaves the parameter out of the step size, 1 is the "
                                   "default)")
        out[name] = float(w)
    return MappingProxyType(out)


def check_weights(weights: Mapping, active: tuple, parameters: tuple) -> None:
    """Refuse, with a :class:`~contcore.errors.ProblemSpecError`, weights of a name that is not a
    parameter of the problem or not active, and weights 0 of every active parameter."""
    for name in weights:
        if name not in parameters:
            raise ProblemSpecError(f"`parameter_weights` names unknown parameter {name!r}; the problem's "
                                   f"parameters are {parameters}")
        if name not in active:
            raise ProblemSpecError(f"`parameter_weights` names {name!r}, which is not an active parameter "
                                   f"{active}: only the unknowns of the continuation are measured")
    if weights and all(weights.get(a, 1.0) == 0.0 for a in active):
        raise ProblemSpecError(
            f"`parameter_weights` gives every active parameter {active} the weight 0: a curve along which "
            "only the parameters move would have no length; keep at least one weight > 0")


def _readonly(values) -> np.ndarray:
    a = np.array(values, dtype=float)
    a.setflags(write=False)
    return a


def _positions(value):
    return None if value is None else np.array(value, dtype=np.int64)


@frozen(eq=False)
class StepNorm:
    """The norm ``||V||_W`` of a run over ``U = (u, mu_active)`` (module docstring).

    Parameters
    ----------
    positions : int array or None
        The components of ``U`` whose weight is not 1; ``None``: the Euclidean norm.
    weights : array or None
        Their weights.
    """

    positions: np.ndarray | None = field(default=None, converter=_positions)
    weights: np.ndarray | None = field(default=None, converter=lambda w: None if w is None else _readonly(w))

    @classmethod
    def of(cls, weights: Mapping, active: tuple, problem) -> "StepNorm":
        """The norm over ``U = (u, mu_active)`` of ``problem`` with the active parameters
        ``active`` and ``weights`` ``{name: w}`` (a parameter not named has the weight 1):
        ``w`` on the parameter's entry in the tail and on its unknown in ``u``, if it is one;
        the Euclidean norm without weights."""
        if not weights:
            return cls()
        unknowns = problem.parameter_unknowns
        positions, values = [], []
        for name, w in weights.items():
            at = [problem.dim + active.index(name)] + ([unknowns[name]] if name in unknowns else [])
            positions += at
            values += [w] * len(at)
        return cls(positions, values)

    @property
    def weighted(self) -> bool:
        """Whether the norm has weights (else every method is the Euclidean formula)."""
        return self.weights is not None

    def row(self, t: np.ndarray) -> np.ndarray:
        """``W t``: the row of the arclength condition of a step along ``t``."""
        if self.weights is None:
            return t
        out = np.array(t, dtype=float)
        out[self.positions] *= self.weights
        return out

    def inner(self, a: np.ndarray, b: np.ndarray) -> float:
        """``a^T W b``."""
        return float(self.row(a) @ b)

    def norm(self, v: np.ndarray) -> float:
        """``||v||_W``."""
        if self.weights is None:
            return float(np.linalg.norm(v))
        return float(np.sqrt(self.inner(v, v)))

    def unit(self, t: np.ndarray) -> np.ndarray | None:
        """``t / ||t||_W``; ``None`` where ``||t||_W < DEGENERATE ||t||`` (a tangent all but along
        parameters of weight 0).  Without weights ``t`` itself (the atlas's tangents are unit
        vectors already)."""
        if self.weights is None:
            return t
        length = self.norm(t)
        if not length >= DEGENERATE * float(np.linalg.norm(t)):
            return None
        return t / length

    def euclidean(self, t: np.ndarray) -> np.ndarray:
        """``t / ||t||``: the tangent that event location works with (it parametrises a step by
        the hyperplanes normal to the Euclidean unit tangent, :mod:`contcore.event_location`);
        ``t`` itself without weights."""
        if self.weights is None:
            return t
        return t / np.linalg.norm(t)
