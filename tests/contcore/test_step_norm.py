"""Weights of the active parameters in the step norm (contcore.step_norm, RunSpec.parameter_weights)."""

import numpy as np
import pytest

from contcore import Settings, StartPointError, Study, continuation
from contcore.errors import ProblemSpecError
from contcore.plugin_manager import get_plugin_manager
from contcore.problem import ProblemBuilder
from contcore.step_norm import StepNorm

H = 0.1
FIXED = Settings(h0=H, hmin=H, hmax=H, max_steps=4, directions=(1,), newton_tol=1e-12)


def line_problem():
    """``x = 2 p``, ``p`` an unknown of ``u`` (so ``U = (x, p, mu_p)``)."""
    b = ProblemBuilder("line")
    ix = b.add_unknowns("x", [0.0])
    ip = b.add_unknowns("p", [0.0])
    b.add_zero("f", lambda v, d: [v[0] - 2.0 * v[1]], np.r_[ix, ip], dim=1, jac=lambda v, d: np.array([[1.0, -2.0]]))
    b.add_parameters(["p"], ip)
    return b.build()


def period_problem():
    """``p = x``, ``T = exp(x)``: ``T`` grows like a period towards a homoclinic orbit while
    ``(x, p)`` moves along a straight line."""
    b = ProblemBuilder("period")
    ix = b.add_unknowns("x", [0.0])
    ip = b.add_unknowns("p", [0.0])
    it = b.add_unknowns("T", [1.0])
    b.add_zero("f", lambda v, d: [v[1] - v[0], v[2] - np.exp(v[0])], np.r_[ix, ip, it], dim=2,
               jac=lambda v, d: np.array([[-1.0, 1.0, 0.0], [-np.exp(v[0]), 0.0, 1.0]]))
    b.add_parameters(["p", "T"], np.r_[ip, it])
    return b.build()


@pytest.mark.parametrize("w", [1.0, 0.25])
def test_weighted_step_on_a_line_has_its_closed_form_length(w):
    # ||dU||_W^2 = dx^2 + 2 w dp^2 = (4 + 2 w) dp^2 on x = 2p (p in u and in the tail)
    br = continuation(line_problem(), ["p"], parameter_weights={"p": w}, settings=FIXED)
    p = np.array(br.columns["p"])
    np.testing.assert_allclose(p, np.arange(5) * H / np.sqrt(4 + 2 * w), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(br.columns["arclength"], np.arange(5) * H, rtol=1e-12, atol=1e-15)


def test_weight_zero_measures_the_steps_without_that_parameter():
    # with T left out, a step of h moves (x, p) by h along x = p: x_n = n h / sqrt(3), T = exp(x)
    br = continuation(period_problem(), ["p", "T"], parameter_weights={"T": 0.0}, uz={"T": [1.2]},
                      settings=FIXED)
    uz, = br.special("UZ")
    x = np.array([u[0] for u in br.solutions])
    steps = np.delete(x, uz.index)
    np.testing.assert_allclose(steps, np.arange(5) * H / np.sqrt(3), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(br.columns["T"], np.exp(x), rtol=1e-12)
    # the event is located on the step and its arclength is that of the weighted norm
    assert uz.params["T"] == pytest.approx(1.2, rel=1e-10)
    assert br.columns["arclength"][uz.index] == pytest.approx(np.sqrt(3) * np.log(1.2), rel=1e-9)


def test_unit_weights_follow_the_euclidean_curve(fold):
    # the weighted path of the atlas with every weight 1 is the default path to rounding
    settings = Settings(h0=0.1, hmax=0.2)
    plain = continuation(fold, ["p"], bounds={"p": (-1, 2)}, settings=settings)
    weighted = continuation(fold, ["p"], bounds={"p": (-1, 2)}, settings=settings, parameter_weights={"p": 1.0})
    assert [s.kind for s in weighted.special_points] == [s.kind for s in plain.special_points]
    np.testing.assert_allclose(np.array(weighted.solutions), np.array(plain.solutions), atol=1e-12)
    np.testing.assert_allclose(weighted.columns["arclength"], plain.columns["arclength"], atol=1e-12)


def test_weights_are_kept_in_the_manifest_and_on_resume(tmp_path):
    study = Study(tmp_path / "s")
    br = study.run("a", period_problem(), ["p", "T"], parameter_weights={"T": 0.0}, settings=FIXED)
    assert study.manifest("a")["settings"]["parameter_weights"] == {"T": 0.0}
    resumed = study.resume("a", br.special("EP")[-1].label, problem=period_problem(), new_name="b")
    x = np.array([u[0] for u in resumed.solutions])
    np.testing.assert_allclose(np.diff(x), H / np.sqrt(3), rtol=1e-10)
    assert study.manifest("b")["settings"]["parameter_weights"] == {"T": 0.0}


def test_a_plain_continuation_from_a_label_keeps_the_weights(tmp_path):
    study = Study(tmp_path / "s")
    br = study.run("a", period_problem(), ["p", "T"], parameter_weights={"T": 0.0}, settings=FIXED)
    pm = get_plugin_manager(load_entry_points=False)
    new = study.continue_from("a", br.special("EP")[-1].label, problem=period_problem(), name="c", plugins=pm)
    x = np.array([u[0] for u in new.solutions])
    np.testing.assert_allclose(np.diff(x), H / np.sqrt(3), rtol=1e-10)
    assert study.manifest("c")["settings"]["parameter_weights"] == {"T": 0.0}


@pytest.mark.parametrize("weights, message", [
    ({"q": 0.0}, "unknown parameter 'q'"),
    ({"T": -1.0}, "finite number >= 0"),
    ({"T": float("nan")}, "finite number >= 0"),
    ({"T": True}, "finite number >= 0"),
    ({"p": 0.0, "T": 0.0}, "every active parameter"),
    ([("T", 0.0)], "must be a mapping"),
])
def test_bad_weights_are_refused_by_name(weights, message):
    with pytest.raises(ProblemSpecError, match=message):
        continuation(period_problem(), ["p", "T"], parameter_weights=weights, settings=FIXED)


def test_weight_of_an_inactive_parameter_is_refused():
    with pytest.raises(ProblemSpecError, match="not an active parameter"):
        continuation(period_problem(), ["p"], parameter_weights={"T": 0.0}, settings=FIXED)


def test_step_norm_weights_the_parameter_in_u_and_in_the_tail():
    norm = StepNorm.of({"T": 0.5}, ("p", "T"), period_problem())
    v = np.array([1.0, 2.0, 3.0, 4.0, 5.0])  # (x, p, T | mu_p, mu_T)
    assert norm.norm(v) == pytest.approx(np.sqrt(1 + 4 + 0.5 * 9 + 16 + 0.5 * 25))
    np.testing.assert_array_equal(norm.row(v), [1.0, 2.0, 1.5, 4.0, 2.5])
    assert not StepNorm.of({}, ("p", "T"), period_problem()).weighted


def test_a_curve_along_parameters_of_weight_zero_has_no_start():
    # x = 0, p = 0: only T moves, and T has no length in the weighted norm
    b = ProblemBuilder("flat")
    iv = b.add_unknowns("v", [0.0, 0.0, 1.0])
    b.add_zero("f", lambda v, d: [v[0], v[1]], iv, dim=2, jac=lambda v, d: np.array([[1.0, 0, 0], [0, 1.0, 0]]))
    b.add_parameters(["p", "T"], iv[1:])
    with pytest.raises(StartPointError, match="weight 0"):
        continuation(b.build(), ["p", "T"], parameter_weights={"T": 0.0}, settings=FIXED)
