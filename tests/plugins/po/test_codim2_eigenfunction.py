"""The eigenfunction equations: analytic Jacobian against central differences of the residual."""

import numpy as np
import pytest

from contcore_po.collocation.mesh import Mesh
from contcore_po.collocation.segment import CollocationSegment
from contcore_po.codim2.eigenfunction import EigenfunctionEquations
from contcore_po.phase_condition import PhaseCondition

from tests.plugins.po.test_codim2_curves import DUFFING, ROSSLER


def _state(segment, rng):
    v = rng.standard_normal(segment.n_unknowns)
    v[segment.n_states:] = 1.0 + 0.1 * rng.random(segment.n_unknowns - segment.n_states)
    return v


@pytest.mark.parametrize("field, sign, with_period", [(ROSSLER, -1.0, False), (ROSSLER, 1.0, True),
                                                      (DUFFING, 1.0, False), (DUFFING, -1.0, False)])
def test_jacobian_matches_finite_differences(field, sign, with_period):
    rng = np.random.default_rng(7)
    segment = CollocationSegment(field, Mesh.uniform(6, 3))
    eq = EigenfunctionEquations(segment=segment, sign=sign, with_period=with_period)
    v = _state(segment, rng)
    z = np.concatenate([v, rng.standard_normal(eq.n_extra)])
    phase = PhaseCondition.from_orbit(segment.mesh, v[: segment.n_states].reshape(-1, field.dim))
    jac = eq.jacobian(z, phase).toarray()
    fd = np.empty_like(jac)
    for j in range(z.size):
        dz = np.zeros(z.size)
        dz[j] = 1e-6
        fd[:, j] = (eq.residual(z + dz, phase) - eq.residual(z - dz, phase)) / 2e-6
    assert jac.shape == (eq.n_rows, segment.n_unknowns + eq.n_extra)
    assert np.max(np.abs(jac - fd)) < 1e-6 * max(1.0, np.max(np.abs(fd)))
