r"""The interface every periodic-orbit method implements, and its one Floquet test.

contcore computes periodic orbits ``x(t + T) = x(t)`` of a :class:`~contcore_model.VectorField`
or a :class:`~contcore_model.MechanicalSystem` in four ways, each building a kernel problem
whose unknowns ``v`` discretise the orbit:

================================  ===================================  ==========================
method                            implementation                       multipliers
================================  ===================================  ==========================
``"collocation"``                 ``contcore_po.CollocationOrbit``     product-free pencil of the
                                  (on ``contcore_po.collocation``)               condensed collocation blocks
``"shooting"``                    ``contcore_dynamics.ShootingOrbits`` eigenvalues of the monodromy
                                                                       of the integration
``"krylov-shooting"``             ``contcore_dynamics.ShootingModel``  dominant eigenvalues of the
                                  (matrix-free, large FE models)       exact monodromy (ARPACK),
                                                                       with residual bounds
``"harmonic-balance"``            ``contcore_hb.HarmonicBalanceOrbit`` ``exp(lambda T)`` of Hill's
                                  (``FieldBalanceOrbit`` for a         exponents
                                  forced ``VectorField``)
================================  ===================================  ==========================

What they share is what a user and the recipes ask of an orbit, whatever the method: its
Floquet multipliers, its period and its state at ``t = 0``, and one test function, ``PD``,
``SN``, ``NS`` with the columns ``n_unstable`` and ``multipliers``, built by
:mod:`contcore_model.cycle_stability` from the multipliers (so a fold, a period doubling or a
torus bifurcation is the same event whichever method found it).

To implement a periodic-orbit method (in the manner of scipy's ``OdeSolver``)
----------------------------------------------------------------------------
Subclass :class:`PeriodicOrbitMethod` with an object holding what the problem's functions
share (the discretisation, caches) and

1. set the class attribute ``method`` (a short name, e.g. ``"collocation"``);
2. implement :meth:`~PeriodicOrbitMethod.multipliers` ``(v) -> (k,) complex``: the
   nontrivial Floquet multipliers of the orbit ``v`` (the vector of the variables the test
   function reads), the trivial multiplier of an autonomous orbit removed;
3. implement :meth:`~PeriodicOrbitMethod.period` ``(v) -> float`` and
   :meth:`~PeriodicOrbitMethod.initial_state` ``(v) -> (dim,)`` (the state at ``t = 0``,
   forcing phase 0 for a forced orbit, in the model's own coordinates, unscaled);
4. optionally override :meth:`~PeriodicOrbitMethod.stability` to return a
   :class:`~contcore_model.cycle_stability.CycleStability` with the method's own columns,
   reliability flag, test values of a partial spectrum or further events (then extend
   :attr:`~PeriodicOrbitMethod.events`), and :meth:`~PeriodicOrbitMethod.classify` to refine
   a located event (collocation tells a branch point from a fold);
5. build the problem, and add the Floquet test with
   :meth:`~PeriodicOrbitMethod.add_floquet_test`, which wires :meth:`stability` and
   :meth:`classify` into the kernel's test function.

Do not compute bifurcation test functions or ``n_unstable`` of your own: the shared
:class:`~contcore_model.cycle_stability.CycleStability` does it, for every method alike.
"""

from __future__ import annotations

import abc

import numpy as np

from contcore.problem import ProblemBuilder
from contcore_model.cycle_stability import CYCLE_EVENTS, CycleStability


class PeriodicOrbitMethod(abc.ABC):
    """A periodic-orbit discretisation: the checklist is the module docstring.

    Attributes
    ----------
    method : str
        The method's name (``"collocation"``, ``"shooting"``, ``"krylov-shooting"``,
        ``"harmonic-balance"``).
    events : tuple of str
        The events of its Floquet test, ``("PD", "SN", "NS")`` unless a method adds its own.
    unstable_tol : float
        ``|mu| > 1 + unstable_tol`` counts as unstable in the default :meth:`stability`.
    """

    method: str = ""
    events: tuple = CYCLE_EVENTS
    unstable_tol: float = 1e-6

    @abc.abstractmethod
    def multipliers(self, v: np.ndarray) -> np.ndarray:
        """The nontrivial Floquet multipliers of the orbit ``v``."""

    @abc.abstractmethod
    def period(self, v: np.ndarray) -> float:
        """The orbit's period ``T`` [time units of the model]."""

    @abc.abstractmethod
    def initial_state(self, v: np.ndarray) -> np.ndarray:
        """The state ``x(0)`` on the orbit (forcing phase 0 for a forced orbit)."""

    def stability(self, v: np.ndarray) -> CycleStability:
        """:class:`CycleStability` of the orbit ``v`` from :meth:`multipliers`."""
        return CycleStability.of(self.multipliers(v), self.unstable_tol)

    def classify(self, v: np.ndarray, event: str) -> str | None:
        """The kind of an event located at ``v``, or ``None`` to discard it.

        By default only ``NS`` is checked (:meth:`CycleStability.classify`: a neutral saddle
        is no NS point); the multipliers are computed for that check only.
        """
        if event != "NS":
            return event
        return self.stability(v).classify(event)

    def add_floquet_test(self, builder: ProblemBuilder, name: str, variables, **options) -> None:
        """Add the Floquet test ``name`` reading ``variables`` to ``builder``.

        Its values are :meth:`CycleStability.values` of :meth:`stability`, its events
        :attr:`events`, its classification :meth:`classify`; ``options`` go to
        :meth:`~contcore.problem.ProblemBuilder.add_test` (``data``, ``update``).
        """
        builder.add_test(name, lambda v, d: self.stability(v).result(), variables, events=self.events,
                         classify=lambda v, d, event: self.classify(v, event), **options)
