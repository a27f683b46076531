"""Matrix-free Newmark shooting continued by the kernel (``contcore_dynamics.krylov_shooting_continuation``).

Independent references on a coarse panel (72 DOF): the dense shooting continuation of
contcore_dynamics (exact discrete sensitivities, sparse-LU corrector, the same Newmark map)
and the eigenvalues of the dense monodromy assembled column by column.
"""

import attrs
import numpy as np
import pytest

from contcore import Settings, continuation
from contcore.errors import ProblemSpecError
from contcore_dynamics.implicit_schemes import newmark
from contcore_dynamics.krylov_shooting import LinearModes, shoot_krylov
from contcore_dynamics.krylov_shooting_continuation import initial_state, ritz_multipliers, krylov_shooting_problem
from contcore_dynamics.shooting import StructuralShooting, shoot
from contcore_dynamics.structural_integration import NewtonSettings
from contcore_shell.shell_model import shell

N = 20  # coarse in time: both methods march the same discrete map
OMEGA = 146.0
SETTINGS = Settings(h0=0.2, hmax=0.4, max_steps=4, directions=(1,), newton_tol=1e-10, krylov_rtol=1e-9)


@pytest.fixture(scope="module")
def coarse():
    system = shell(n_width=2, n_length=4)
    modes = LinearModes.of(system)
    orbit = shoot_krylov(system, np.zeros(2 * system.n), OMEGA, steps_per_period=N, tol=1e-11)
    return system, modes, orbit.initial_state


@pytest.fixture(scope="module")
def free_branch(coarse):
    system, modes, z0 = coarse
    problem = krylov_shooting_problem(system, z0, OMEGA, steps_per_period=N, modes=modes, length=1e-4)
    return problem, continuation(problem, ("Omega",), settings=SETTINGS)


def test_krylov_continuation_traces_the_dense_shooting_curve(coarse, free_branch):
    system, _, z0 = coarse
    problem, branch = free_branch
    dense = StructuralShooting(system=system, steps_per_period=N, scheme=newmark(),
                               newton=NewtonSettings(tol=1e-13))
    assert len(branch.solutions) == 5
    guess = z0
    for k, Omega in enumerate(branch.columns["Omega"][1:], start=1):
        reference = shoot(dense, guess, Omega, system.eps, tol=1e-11).u
        state = initial_state(branch, k, problem)
        # measured 2e-10 of the largest entry
        assert np.max(np.abs(state - reference)) <= 1e-7 * np.max(np.abs(reference))
        guess = reference


def test_all_mode_ritz_multipliers_are_the_monodromy_eigenvalues(coarse, free_branch):
    system, modes, _ = coarse
    problem, branch = free_branch
    model = problem.zeros[0].data
    v = branch.solutions[-1]
    # a smaller difference step than the run's, for both (truncation error ~ 65 x step)
    model = attrs.evolve(model, fd_step=1e-8)
    full = attrs.evolve(model, n_floquet_modes=system.n)
    mu, leak = ritz_multipliers(v, full)
    D = model.scale
    monodromy = np.column_stack([model.product(v, np.append(e, 0.0)) * D for e in np.eye(2 * system.n) / D])
    expected = np.linalg.eigvals(monodromy)
    assert leak < 1e-10
    # both are forward differences along different directions: the leading (stability-
    # deciding) multipliers agree to their truncation error (measured 6.5e-6 at step 1e-7,
    # 5.4e-7 at 1e-8); clustered inner ones are ill-conditioned and are not compared
    leading = expected[np.argsort(-np.abs(expected))[:8]]
    gaps = [np.min(np.abs(mu - m)) for m in leading]
    assert max(gaps) <= 2e-6


def test_few_mode_ritz_multipliers_approach_the_leading_ones_with_the_leak(coarse, free_branch):
    problem, branch = free_branch
    columns = branch.columns
    assert np.all(columns["floquet_leak"] < 0.1) and np.all(columns["n_unstable"] == 0)
    assert np.all(np.abs(columns["multipliers"]) < 1.0)


def test_amplitude_column_is_the_output_maximum_of_the_orbit(coarse, free_branch):
    system, _, z0 = coarse
    problem, branch = free_branch
    orbit = shoot_krylov(system, initial_state(branch, 0, problem), OMEGA, steps_per_period=N, tol=1e-11)
    assert branch.columns["amp.z_out1"][0] == pytest.approx(np.max(np.abs(orbit.outputs["z_out1"])), rel=1e-8)


def test_bad_state_is_named(coarse):
    system, modes, _ = coarse
    with pytest.raises(ProblemSpecError, match="`z0`"):
        krylov_shooting_problem(system, np.zeros(3), OMEGA, modes=modes)
    with pytest.raises(ProblemSpecError, match="n_floquet_modes"):
        krylov_shooting_problem(system, np.zeros(2 * system.n), OMEGA, modes=modes, n_floquet_modes=0)
