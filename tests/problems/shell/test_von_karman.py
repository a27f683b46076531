"""Element-level von Karman force, energy and tangent (spec shell_fe.md, Sect. 8)."""

import numpy as np
import pytest

from contcore_shell.facet_geometry import FacetGeometry
from contcore_shell.von_karman import VonKarmanFacets, element_rotation


@pytest.fixture
def facets(spatial_facets, section):
    return VonKarmanFacets.from_geometry(FacetGeometry.from_nodes(spatial_facets), section.membrane_matrix)


@pytest.fixture
def states():
    return 1e-3 * np.random.default_rng(2).standard_normal((5, 18, 1))


def test_strain_is_the_von_karman_strain_in_the_local_frame(spatial_facets, section, states):
    geo = FacetGeometry.from_nodes(spatial_facets)
    facets = VonKarmanFacets.from_geometry(geo, section.membrane_matrix)
    q = element_rotation(geo) @ states  # local DOFs
    two_a = 2 * geo.area[:, None]
    xd, yd = geo.coordinate_differences()
    b = np.stack([yd[:, 1, 2], yd[:, 2, 0], yd[:, 0, 1]], axis=1) / two_a
    c = np.stack([xd[:, 2, 1], xd[:, 0, 2], xd[:, 1, 0]], axis=1) / two_a
    u, v, w = q[:, 0::6, 0], q[:, 1::6, 0], q[:, 2::6, 0]
    (ux, uy), (vx, vy), (wx, wy) = ((np.sum(b * f, 1), np.sum(c * f, 1)) for f in (u, v, w))
    eps_lin = np.einsum("eai,eim->ea", facets.basic_strain, states)
    quad = np.stack([0.5 * wx**2, 0.5 * wy**2, wx * wy + ux * uy + vx * vy], axis=1)
    assert np.allclose(facets.strain(states)[..., 0], eps_lin + quad, rtol=1e-13, atol=0)


def test_force_is_the_gradient_of_the_energy(facets, states):
    direction = 1e-3 * np.random.default_rng(3).standard_normal(states.shape)
    exact = np.einsum("eim,eim->em", facets.force(states), direction)
    errors = []
    for h in (1e-3, 1e-4):
        fd = (facets.energy(states + h * direction) - facets.energy(states - h * direction)) / (2 * h)
        errors.append(np.max(np.abs(fd - exact) / np.abs(exact)))
    assert errors[1] < 1e-6 and errors[1] < 0.02 * errors[0]


def test_tangent_matches_central_differences_to_second_order(facets, states):
    direction = 1e-3 * np.random.default_rng(5).standard_normal(states.shape)
    k = facets.tangent(states[..., 0])
    exact = np.einsum("eij,ejm->eim", k, direction)
    errors = []
    for h in (1e-2, 1e-3):
        fd = (facets.force(states + h * direction) - facets.force(states - h * direction)) / (2 * h)
        errors.append(np.linalg.norm(fd - exact) / np.linalg.norm(exact))
    assert errors[1] < 1e-6 and errors[1] < 0.02 * errors[0]


def test_tangent_is_symmetric(facets, states):
    k = facets.tangent(states[..., 0])
    assert np.allclose(k, np.swapaxes(k, 1, 2), rtol=0, atol=1e-13 * np.abs(k).max())


def test_hessians_reproduce_the_quadratic_strain(facets, states):
    k_a = facets.hessians()
    quad = 0.5 * np.einsum("ei,eaij,ej->ea", states[..., 0], k_a, states[..., 0])
    lin = np.einsum("eai,ei->ea", facets.basic_strain, states[..., 0])
    eps = facets.strain(states)[..., 0]
    assert np.allclose(eps - lin, quad, rtol=0, atol=1e-14 * np.abs(eps).max())


def test_force_vanishes_for_rigid_translations(facets):
    translation = np.tile(np.r_[0.3, -0.2, 0.5, 0.0, 0.0, 0.0], 3)
    xe = np.broadcast_to(translation[None, :, None], (facets.n_elements, 18, 1))
    assert np.abs(facets.force(xe)).max() <= 1e-12
