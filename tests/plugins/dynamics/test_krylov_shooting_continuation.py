"""Matrix-free Newmark shooting continued by the kernel (``contcore_dynamics.krylov_shooting_continuation``).

Independent references on a coarse panel (72 DOF): the dense shooting continuation of
contcore_dynamics (exact discrete sensitivities, sparse-LU corrector, the same Newmark map)
and the eigenvalues of its dense monodromy.
"""

import attrs
import numpy as np
import pytest

from contcore import Settings, continuation
from contcore.errors import ProblemSpecError
from contcore_dynamics.implicit_schemes import newmark
from contcore_dynamics.krylov_shooting import LinearModes, shoot_krylov
from contcore_dynamics.floquet_arnoldi import EnergyCoordinates
from contcore_dynamics.krylov_shooting_continuation import FloquetSettings, initial_state, krylov_shooting_problem
from contcore_dynamics.shooting import StructuralShooting, shoot
from contcore_dynamics.structural_integration import NewtonSettings, integrate_with_sensitivities
from contcore_shell.shell_model import shell

N = 20  # coarse in time: both methods march the same discrete map
OMEGA = 146.0
SETTINGS = Settings(h0=0.2, hmax=0.4, max_steps=2, directions=(1,), newton_tol=1e-10, krylov_rtol=1e-9)


@pytest.fixture(scope="module")
def coarse():
    system = shell(n_width=2, n_length=4)
    modes = LinearModes.of(system)
    orbit = shoot_krylov(system, np.zeros(2 * system.n), OMEGA, steps_per_period=N, tol=1e-11)
    return system, modes, orbit.initial_state


@pytest.fixture(scope="module")
def free_branch(coarse):
    system, modes, z0 = coarse
    # the default block method (separation 0.1) with a basis of the whole space (144
    # vectors): no restarts (those are tested on the same panel in test_floquet_arnoldi)
    floquet = FloquetSettings(k=12, ncv=2 * system.n)
    problem = krylov_shooting_problem(system, z0, OMEGA, steps_per_period=N, modes=modes, length=1e-4,
                                      floquet=floquet)
    return problem, continuation(problem, ("Omega",), settings=SETTINGS)


def test_krylov_continuation_traces_the_dense_shooting_curve(coarse, free_branch):
    system, _, z0 = coarse
    problem, branch = free_branch
    dense = StructuralShooting(system=system, steps_per_period=N, scheme=newmark(),
                               newton=NewtonSettings(tol=1e-13))
    assert len(branch.solutions) == 3
    guess = z0
    for k, Omega in enumerate(branch.columns["Omega"][1:], start=1):
        reference = shoot(dense, guess, Omega, system.eps, tol=1e-11).u
        state = initial_state(branch, k, problem)
        # measured 2e-10 of the largest entry
        assert np.max(np.abs(state - reference)) <= 1e-7 * np.max(np.abs(reference))
        guess = reference


def test_recorded_multipliers_are_within_their_bounds_of_the_dense_monodromy(coarse, free_branch):
    system, modes, _ = coarse
    problem, branch = free_branch
    n = system.n
    coordinates = EnergyCoordinates.of(modes)
    for k, Omega in enumerate(branch.columns["Omega"]):
        z = initial_state(branch, k, problem)
        flow = integrate_with_sensitivities(system, z[:n], z[n:], Omega=Omega, steps_per_period=N, scheme=newmark(),
                                            newton=NewtonSettings(tol=1e-12))
        dense = np.linalg.eigvals(coordinates.to_energy(flow.jacobian @ coordinates.from_energy(np.eye(2 * n))))
        mu, bounds = branch.columns["multipliers"][k], branch.columns["floquet_bounds"][k]
        distance = np.array([np.min(np.abs(dense - m)) for m in mu])
        # the reference rounds like the products (noise ~3e-11) and the states differ by the
        # step tolerance (1e-10); the separation stop leaves bounds of ~1e-4 (0.1 of the
        # distance from the unit circle)
        assert np.all(distance <= bounds + 1e-10)
        # and they are the dominant ones, each within its bound
        top = np.sort(np.abs(dense))[::-1][: mu.size]
        assert np.all(np.abs(np.abs(mu)[np.argsort(-np.abs(mu))] - top) <= np.max(bounds) + 1e-10)


def test_stability_columns_separate_every_multiplier_from_the_circle(free_branch):
    _, branch = free_branch
    columns = branch.columns
    assert np.all(columns["floquet_margin"] > 0) and np.all(columns["n_unstable"] == 0)
    assert np.all(np.abs(columns["multipliers"]) < 1.0)
    assert np.all(columns["floquet_products"] > 0)


@pytest.mark.parametrize("floquet", [FloquetSettings(k=12, ncv=14, maxiter=1, method="arpack"),
                                     FloquetSettings(k=12, ncv=44, block=16, maxiter=1, separation=0.0)],
                         ids=["arpack", "block"])
def test_unconverged_eigen_solver_decides_nothing(coarse, free_branch, floquet):
    problem, branch = free_branch
    model = attrs.evolve(problem.zeros[0].data, floquet=floquet, spectra={})
    v = branch.solutions[-1]
    stability = model.stability(v)
    assert not stability.reliable and np.all(np.isnan(stability.values()[:3]))
    assert model.classify(v, "SN") is None


def test_the_block_methods_budget_is_maxiter_blocks(free_branch):
    # a spectrum that does not converge stops after ``maxiter`` blocks (on the shell the old
    # budget, maxiter * ncv = 19200 columns, held one trial point for over 8 min of CPU)
    problem, branch = free_branch
    floquet = FloquetSettings(k=12, ncv=44, block=16, maxiter=2, separation=0.0, tol=1e-15)
    model = attrs.evolve(problem.zeros[0].data, floquet=floquet, spectra={})
    stability = model.stability(branch.solutions[-1])
    assert not stability.reliable
    # two blocks, then one product of the real and imaginary parts of at most k + 1 Ritz vectors
    assert stability.columns["floquet_products"] <= 2 * 16 + 2 * 13


def test_amplitude_column_is_the_output_maximum_of_the_orbit(coarse, free_branch):
    system, _, z0 = coarse
    problem, branch = free_branch
    orbit = shoot_krylov(system, initial_state(branch, 0, problem), OMEGA, steps_per_period=N, tol=1e-11)
    assert branch.columns["amp.z_out1"][0] == pytest.approx(np.max(np.abs(orbit.outputs["z_out1"])), rel=1e-8)


def test_bad_state_is_named(coarse):
    system, modes, _ = coarse
    with pytest.raises(ProblemSpecError, match="`z0`"):
        krylov_shooting_problem(system, np.zeros(3), OMEGA, modes=modes)
    with pytest.raises(ProblemSpecError, match="ncv"):
        krylov_shooting_problem(system, np.zeros(2 * system.n), OMEGA, modes=modes,
                                floquet=FloquetSettings(k=12, ncv=12))
    with pytest.raises(ProblemSpecError, match="two blocks"):
        krylov_shooting_problem(system, np.zeros(2 * system.n), OMEGA, modes=modes,
                                floquet=FloquetSettings(k=12, ncv=40, block=16))
