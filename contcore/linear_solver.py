"""The seam between the atlas's corrector and the linear algebra of a problem.

Every Newton iteration of the atlas (:func:`contcore.newton.bordered_newton`), every tangent
and every event location solves with the bordered Jacobian

.. math:: A = \\begin{pmatrix} H_U \\\\ r^T \\end{pmatrix}, \\qquad
          H_U = \\begin{pmatrix} F_u & 0 \\\\ g_u & -S \\end{pmatrix}

of the extended system over ``U = (u, mu_active)`` (zero functions ``F``, monitors ``g``,
the selection ``S`` of the active parameters, the arclength row ``r``).  By default the
kernel assembles ``A`` and factorises it by sparse LU.  A problem whose Jacobian has a
structure the kernel cannot know of (collocation: dense blocks per mesh interval) may bring
its own solver, a :class:`BorderedSolverFactory` given to
:meth:`contcore.problem.ProblemBuilder.set_linear_solver`.

Checklist for a factory (each point is what the atlas relies on):

1. ``factory(system, U, row, residual)`` returns an object with ``solve(rhs) -> x`` for the
   *whole* matrix ``A`` above (every zero function of ``system.problem``, also ones added
   by :meth:`~contcore.problem.ProblemBuilder.extend`; every monitor; the selection of the
   active parameters; ``row``), with the accuracy of a direct solve: the corrector's
   convergence test and the tangents (``A t = e_last``) use its results unrefined.
2. ``solve`` may be called several times on one factorisation (corrector step, tangent)
   and must not change the factorisation.
3. Return ``None`` exactly when ``A`` is singular to working precision (the atlas then halves
   the step or reports a singular start); never return a solver of a singular matrix.
4. ``residual`` (``F`` and the monitors at ``U``, or ``None``) is only a help for finite
   differences; the result must not depend on whether it is given.
5. Raise :class:`~contcore.errors.ProblemSpecError` if the problem no longer has the
   structure the factory was made for; do not silently fall back to another method.
6. Deterministic: the same inputs give bit-identical results.
7. Be tested against the default, :func:`contcore.newton.factorize` of
   ``system.bordered_jacobian(U, row)``, on the same matrices.
8. Optional: a factory with the attribute ``determinant_signs = True`` promises solvers
   with ``determinant_sign() -> +1 or -1``, the sign of ``det A``; the branch-point test
   (``Settings.detect_bp``, :func:`contcore.event_location.bp_sign`) then uses it instead
   of a sparse LU of the assembled matrix.  Test it against
   :func:`contcore.newton.determinant_sign` too.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np


class BorderedSolver(Protocol):
    """A factorised bordered Jacobian (it may also give ``determinant_sign()``, checklist point 8)."""

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``A^{-1} rhs``."""


class BorderedSolverFactory(Protocol):
    """Factorises the bordered Jacobian of ``system`` at ``U`` (see the module checklist)."""

    def __call__(self, system, U: np.ndarray, row: np.ndarray,
                 residual: np.ndarray | None) -> BorderedSolver | None:
        """The solver of ``[[H_U], [row^T]]`` at ``U``, or ``None`` if it is singular."""
