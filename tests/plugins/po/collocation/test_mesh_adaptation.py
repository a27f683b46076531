"""Error estimate and equidistribution against the true interpolation error of known functions."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_po.collocation.mesh import Mesh
from contcore_po.collocation.mesh_adaptation import MeshAdaptation, adapted_mesh, error_estimate, transfer


def _peaked(tau):
    # periodic, with a sharp pulse near tau = 0.5 (width ~ 1/15)
    return np.stack([np.exp(8.0 * np.cos(2 * np.pi * tau)) / np.exp(8.0), np.sin(2 * np.pi * tau)], axis=1)


def _true_error(mesh):
    fine = np.linspace(0.0, 1.0, 20001)
    return np.max(np.abs(mesh.evaluate(_peaked(mesh.base_times), fine) - _peaked(fine)))


def test_estimate_bounds_true_interpolation_error_on_fine_mesh():
    mesh = Mesh.uniform(80, 4)
    est = np.max(error_estimate(mesh, _peaked(mesh.base_times)))
    true = _true_error(mesh)
    assert 0.01 * est < true < 1.5 * est


def test_equidistribution_beats_uniform_mesh_at_same_ntst():
    mesh = Mesh.uniform(40, 4)
    new = adapted_mesh(mesh, _peaked(mesh.base_times), MeshAdaptation(tol=1e-300, ntst_min=40, ntst_max=40))
    assert new.ntst == 40
    assert _true_error(new) < 0.1 * _true_error(mesh)


def test_ntst_grows_to_meet_tolerance():
    mesh = Mesh.uniform(20, 4)
    settings = MeshAdaptation(tol=1e-7, ntst_min=5, ntst_max=500)
    for _ in range(3):  # estimates improve as the mesh resolves the pulse
        new = adapted_mesh(mesh, _peaked(mesh.base_times), settings)
        if new is None:
            break
        mesh = new
    assert mesh.ntst > 20
    # the estimate is asymptotic (divided differences of the ncol-th derivative): allow 2x
    assert _true_error(mesh) < 2e-7


def test_ntst_shrinks_for_smooth_function():
    mesh = Mesh.uniform(200, 4)
    smooth = np.stack([np.sin(2 * np.pi * mesh.base_times)], axis=1)
    new = adapted_mesh(mesh, smooth, MeshAdaptation(tol=1e-6, ntst_min=5, ntst_max=500))
    assert new is not None and new.ntst < 100


def test_transfer_is_exact_for_polynomials():
    old = Mesh.uniform(7, 3)
    new = Mesh(np.sort(np.concatenate([[0.0, 1.0], np.random.default_rng(2).random(10)])), old.basis)
    poly = np.polynomial.Polynomial([0.3, -1.0, 2.0, 0.7])
    moved = transfer(old, new, poly(old.base_times)[:, None])
    assert np.max(np.abs(moved[:, 0] - poly(new.base_times))) < 1e-12


def test_bounds_are_checked():
    with pytest.raises(ProblemSpecError, match="ntst_min"):
        MeshAdaptation(ntst_min=50, ntst_max=10)
