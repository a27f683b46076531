"""The exact linearisation of the discrete period map (``contcore_dynamics.period_tangent``).

Independent reference: the dense sensitivities of
:func:`contcore_dynamics.structural_integration.integrate_with_sensitivities`, propagated column
by column inside another marcher with its own Newton iteration.
"""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_dynamics.implicit_schemes import generalized_alpha, newmark
from contcore_dynamics.period_map import StepMarcher
from contcore_dynamics.period_tangent import tangent_march
from contcore_dynamics.structural_integration import NewtonSettings, integrate_with_sensitivities
from contcore_oscillators.two_dof import two_dof

OMEGA, N = 1.0, 20
Z0 = np.array([0.1, 0.05, 0.0, 0.02])


@pytest.mark.parametrize("scheme", [newmark(), generalized_alpha(0.8)], ids=["newmark", "alpha"])
def test_products_are_the_dense_sensitivities(scheme):
    system = two_dof(eps=0.01)
    tangent = tangent_march(StepMarcher(system, OMEGA, system.eps, N, scheme, tol=1e-13), Z0)
    flow = integrate_with_sensitivities(system, Z0[:2], Z0[2:], Omega=OMEGA, steps_per_period=N, scheme=scheme,
                                        newton=NewtonSettings(tol=1e-13))
    assert np.max(np.abs(tangent.final - flow.final)) <= 1e-11
    # both differentiate the exactly solved step map; measured 8e-15 / 1e-14 relative
    assert np.max(np.abs(tangent.dense() - flow.jacobian)) <= 1e-12 * np.max(np.abs(flow.jacobian))
    d_omega = flow.step_derivative * (-flow.h / OMEGA)
    assert np.max(np.abs(tangent.apply(np.zeros(4), 1.0) - d_omega)) <= 1e-11 * np.max(np.abs(d_omega))


def test_block_and_vector_products_agree():
    system = two_dof(eps=0.01)
    tangent = tangent_march(StepMarcher(system, OMEGA, system.eps, N, newmark(), tol=1e-13), Z0)
    P = np.random.default_rng(0).standard_normal((4, 3))
    block = tangent.apply(P, np.array([0.0, 1.0, -2.0]))
    columns = [tangent.apply(P[:, j], w) for j, w in enumerate((0.0, 1.0, -2.0))]
    assert np.allclose(block, np.column_stack(columns), rtol=1e-13, atol=1e-15)


def test_wrong_shapes_are_named():
    system = two_dof(eps=0.01)
    marcher = StepMarcher(system, OMEGA, system.eps, N, newmark())
    with pytest.raises(ProblemSpecError, match="`z0`"):
        tangent_march(marcher, np.zeros(3))
    tangent = tangent_march(marcher, Z0)
    with pytest.raises(ProblemSpecError, match="rows"):
        tangent.apply(np.zeros(5))
