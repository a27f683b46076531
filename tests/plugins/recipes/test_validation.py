"""Full-system simulation from a predicted torus against its predicted Poincare curve (two-dof)."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore.storage import read_json
from contcore_recipes.validation import cycle_samples, nearest_distances, stable_index, validate


def test_stable_torus_is_reproduced_by_the_full_system(qo_study, rom3):
    """Full-system stroboscopic points from a stable predicted torus stay on its Poincare curve.

    The 4-D SSM of the two-dof system is its whole phase space, so only the O(3) truncation
    errs; measured at Omega = 0.98822 (point 30): max 5.4 %, mean 2.2 % of the response size.
    """
    qo = qo_study.load("frc_qo")
    assert qo.column("n_unstable")[30] == 0
    result = validate(qo_study, rom3, qo_run="frc_qo", index=30, n_transient=20, n_periods=60,
                      name="validation_torus")
    torus = result["torus"]
    assert torus["n_points"] == 60
    assert torus["max_distance"] < 0.08 and torus["mean_distance"] < 0.04
    assert read_json(qo_study.folder / "validation_torus.json")["torus"]["index"] == 30


def test_cycle_samples_are_periodic(qo_study, rom3):
    x = cycle_samples(rom3, qo_study.load("frc_qo"), 5, 64)
    assert x.shape == (4, 64) and np.all(np.isfinite(x))


def test_stable_index_is_a_stable_cycle(qo_study):
    qo = qo_study.load("frc_qo")
    assert qo.column("n_unstable")[stable_index(qo)] == 0


def test_nothing_to_validate_is_named(qo_study, rom3):
    with pytest.raises(ProblemSpecError, match="qo_run"):
        validate(qo_study, rom3)


@pytest.mark.slow
def test_the_newmark_torus_check_converges_to_the_runge_kutta_one_at_second_order(qo_study, rom3):
    """Newmark (fixed steps, the FE models' simulator) against DOP853 at the same torus (point 30).

    The truncation error of the predicted curve is the same for both; what differs is Newmark's
    time discretisation, second order in the step: doubling the steps per period divides the
    difference of the max distance by about 4 (measured 0.027 at 400 steps, 0.18 at 200).
    """
    def torus(**options):
        return validate(qo_study, rom3, qo_run="frc_qo", index=30, n_transient=20, n_periods=60,
                        name="validation_newmark", **options)["torus"]

    reference = torus()["max_distance"]
    runs = {n: torus(integrator="newmark", steps_per_period=n) for n in (400, 800)}
    assert runs[800]["integrator"] == "newmark" and runs[800]["steps_per_period"] == 800
    errors = {n: abs(r["max_distance"] - reference) for n, r in runs.items()}
    assert 3.0 < errors[400] / errors[800] < 6.0
    assert errors[800] < 0.25 * reference


def test_an_unknown_integrator_is_named(qo_study, rom3):
    with pytest.raises(ProblemSpecError, match="integrator"):
        validate(qo_study, rom3, qo_run="frc_qo", index=30, integrator="euler")


def test_nearest_distances_in_chunks_equal_the_whole_comparison():
    rng = np.random.default_rng(3)
    points, curve = rng.normal(size=(5, 7)), rng.normal(size=(5, 40))
    whole = np.min(np.linalg.norm(points[:, :, None] - curve[:, None, :], axis=0), axis=1)
    assert np.array_equal(nearest_distances(points, curve, chunk_bytes=8 * curve.size * 2), whole)
