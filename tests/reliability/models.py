"""Problems with known solutions shared by the reliability tests."""

from functools import lru_cache

import numpy as np

from contcore.problem import ProblemBuilder
from contcore_model import VectorField
from contcore_oscillators import two_dof
from contcore_po import periodic_orbit
from contcore_ssm import reduce


def fold_problem(x0=1.0):
    """``p - x^2 = 0`` (solution curve ``p = x^2``) with the SN test function ``x``."""
    b = ProblemBuilder("fold")
    ix = b.add_unknowns("x", [x0])
    ip = b.add_unknowns("p", [x0 * x0])
    b.add_zero("f", lambda v, d: [v[1] - v[0] ** 2], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[-2 * v[0], 1.0]]))
    b.add_parameters(["p"], ip)
    b.add_test("t", lambda v, d: [v[0]], ix, events=["SN"])
    return b.build()


@lru_cache(maxsize=1)
def two_dof_rom():
    """The paper's two-DOF system reduced over modes (0, 1) in 1:2 resonance, O(3)."""
    return reduce(two_dof(), master=(0, 1), order=3, resonance=(1, 2))


def hopf_normal_form(x, p):
    r"""``z' = (mu + i) z - |z|^2 z``: cycles ``|z| = sqrt(mu)`` of period ``2 pi``."""
    r2 = x[0] ** 2 + x[1] ** 2
    return np.array([p[0] * x[0] - x[1] - x[0] * r2, x[0] + p[0] * x[1] - x[1] * r2])


HOPF = VectorField(dim=2, parameters=("mu",), f=hopf_normal_form, name="hopf")


def hopf_cycles(mu=0.04, ntst=20):
    """Periodic-orbit problem of the Hopf normal form started on its exact cycle at ``mu``."""
    t = np.linspace(0.0, 2 * np.pi, 41)
    x = np.sqrt(mu) * np.stack([np.cos(t), np.sin(t)])
    return periodic_orbit(HOPF, t, x, [mu], ntst=ntst, ncol=4)


def cycle_radius_error(branch) -> float:
    """Largest ``| max_t |x(t)| - sqrt(mu) |`` over the cycles of a run (closed form)."""
    radius = np.array([np.max(np.hypot(*u[:-2].reshape(-1, 2).T)) for u in branch.solutions])
    return float(np.max(np.abs(radius - np.sqrt(branch.columns["mu"]))))


def duffing_final_state(omega: float) -> np.ndarray:
    """Final state of the forced Duffing oscillator after 20 time units at ``Omega`` (a sweep job)."""
    from contcore_dynamics import integrate
    from contcore_dynamics.reference_systems import duffing

    trajectory = integrate(duffing(), [0.1, 0.0], [0.1, 1.0, 1.0, omega, 0.3], (0.0, 20.0))
    return np.asarray(trajectory.state)[:, -1]
