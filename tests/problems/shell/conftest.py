"""Shared models of the shell tests: the paper's panel (built once) and small facets."""

import numpy as np
import pytest

from contcore_shell.fe_model import ShellFEModel
from contcore_shell.facet_geometry import FacetGeometry
from contcore_shell.mesh import cylindrical_panel
from contcore_shell.shell_model import shell
from contcore_shell.shell_section import ShellSection

PAPER_SECTION = ShellSection(youngs_modulus=70e9, poisson_ratio=0.33, density=2700.0, thickness=0.01)


@pytest.fixture(scope="session")
def section():
    """Aluminium, 10 mm (spec shell_fe.md, Sect. 1)."""
    return PAPER_SECTION


@pytest.fixture(scope="session")
def paper_system():
    """``shell()`` with the paper's parameters (1320 DOF, with tensors)."""
    return shell()


@pytest.fixture(scope="session")
def paper_model(paper_system):
    """The assembled linear model behind ``paper_system``."""
    return paper_system.fe_model


@pytest.fixture(scope="session")
def free_free_model():
    """The paper's panel without supports (1386 DOF)."""
    return ShellFEModel.build(cylindrical_panel(), PAPER_SECTION, np.array([], dtype=int))


@pytest.fixture(scope="session")
def mode_pair(paper_model):
    """Mass-normalised modes 1 and 2 with the spec's sign convention."""
    omega, phi = paper_model.natural_modes(2)
    phi1 = phi[:, 0] * np.sign(phi[989, 0])
    phi2 = phi[:, 1] * np.sign(phi[659, 1])
    return omega, phi1, phi2


@pytest.fixture
def reference_triangle():
    """The spec's element-level triangle (0, 0), (1, 0), (0.2, 0.8), area 0.4."""
    return FacetGeometry.from_local_coordinates(np.array([[[0.0, 0.0], [1.0, 0.0], [0.2, 0.8]]]))


@pytest.fixture
def spatial_facets():
    """Global node positions (5, 3, 3) of well-shaped triangles, arbitrarily oriented in space."""
    rng = np.random.default_rng(0)
    base = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.03, 0.09, 0.0]])
    out = []
    for _ in range(5):
        q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
        jitter = 0.02 * rng.standard_normal((3, 3))
        jitter[:, 2] = 0.0
        out.append((base + jitter) @ q.T + rng.standard_normal(3))
    return np.array(out)
