import numpy as np
import pytest

from contcore import Continuation, Settings, StartPointError, continuation
from contcore.errors import ProblemSpecError
from contcore.problem import ProblemBuilder


def test_fold_located_and_curve_followed(fold):
    br = continuation(fold, ["p"], bounds={"p": (-1, 2)}, settings=Settings(h0=0.1, hmax=0.2))
    sn = br.special("SN")
    assert len(sn) == 1
    assert abs(sn[0].params["p"]) < 1e-9 and abs(sn[0].u[0]) < 1e-9
    x, p = np.array(br.solutions).T
    np.testing.assert_allclose(p, x ** 2, atol=1e-9)
    assert br.status == "ok" and "bound" in br.message


def test_boundary_points_end_each_direction(fold):
    br = continuation(fold, ["p"], bounds={"p": (-1, 2)}, settings=Settings(h0=0.1, hmax=0.2))
    ends = [s for s in br.special("EP") if s.label != 1]
    assert sorted(round(s.params["p"], 9) for s in ends) == [2.0, 2.0]
    assert sorted(np.sign(s.u[0]) for s in ends) == [-1.0, 1.0]


def test_user_values_are_labelled_on_both_sheets(fold):
    br = continuation(fold, ["p"], bounds={"p": (-1, 2)}, uz={"p": [0.25]}, settings=Settings(h0=0.1, hmax=0.2))
    uz = br.special("UZ")
    np.testing.assert_allclose(sorted(s.u[0] for s in uz), [-0.5, 0.5], atol=1e-9)


def test_several_events_in_one_step_are_all_found():
    b = ProblemBuilder("line")
    ix = b.add_unknowns("x", [0.0])
    ip = b.add_unknowns("p", [0.0])
    b.add_zero("f", lambda v, d: [v[0] - v[1]], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    b.add_test("t", lambda v, d: [v[0] - 0.31, v[0] - 0.33, v[0] - 0.35], ix, events=["SN", "HB", "PD"])
    br = continuation(b.build(), ["p"], bounds={"p": (-0.5, 0.5)},
                      settings=Settings(h0=0.5, hmax=0.5, directions=(1,)))
    found = {s.kind: s.params["p"] for s in br.special_points if s.kind in ("SN", "HB", "PD")}
    assert found.keys() == {"SN", "HB", "PD"}
    np.testing.assert_allclose([found["SN"], found["HB"], found["PD"]], [0.31, 0.33, 0.35], atol=1e-9)
    order = [s.kind for s in sorted(br.special_points, key=lambda s: s.index) if s.kind in found]
    assert order == ["SN", "HB", "PD"]


def test_isola_detected_as_closed_loop(circle):
    br = continuation(circle, ["p"], settings=Settings(h0=0.05, hmax=0.1, max_steps=1000))
    assert "closed loop" in br.message
    assert all(d == 1 for d in br.columns["direction"])
    x, p = np.array(br.solutions).T
    np.testing.assert_allclose(x ** 2 + p ** 2, 1.0, atol=1e-9)
    assert p.min() < -0.995 and p.max() > 0.995  # steps of 0.1 pass within h^2/8 of the extrema


def test_max_steps_ends_with_end_point(fold):
    br = continuation(fold, ["p"], settings=Settings(h0=0.01, hmax=0.01, max_steps=5, directions=(1,)))
    assert br.n_points == 6
    assert br.special_points[-1].kind == "EP"
    assert "maximum number of steps" in br.message


def test_corrector_failure_keeps_points_and_records_mx():
    b = ProblemBuilder("wall")
    ix = b.add_unknowns("x", [0.0])
    ip = b.add_unknowns("p", [0.0])
    # the equation has no solution beyond p = 0.5: Newton must fail there
    b.add_zero("f", lambda v, d: [v[0] - v[1] if v[1] < 0.5 else np.nan], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[1.0, -1.0]]))
    b.add_parameters(["p"], ip)
    br = continuation(b.build(), ["p"], settings=Settings(h0=0.1, hmax=0.1, hmin=1e-4, directions=(1,)))
    assert br.status == "failed"
    assert br.special_points[-1].kind == "MX"
    assert "corrector failed" in br.message and "hmin" in br.message
    p = br.columns["p"]
    assert p.max() < 0.5 and p.max() > 0.49 and br.n_points > 5


def test_iterator_yields_each_accepted_point(fold):
    run = Continuation(fold, ["p"], settings=Settings(h0=0.1, hmax=0.1, max_steps=3, directions=(1,)))
    params = [pt.params["p"] for pt in run]
    assert len(params) == 4 and params == sorted(params)
    assert run.branch().n_points == 4


def test_start_point_failure_carries_newton_history():
    b = ProblemBuilder("none")
    ix = b.add_unknowns("x", [1.0])
    ip = b.add_unknowns("p", [-1.0])
    b.add_zero("f", lambda v, d: [v[0] ** 2 + 1.0 + v[1] ** 2], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    with pytest.raises(StartPointError) as err:
        continuation(b.build(), ["p"])
    assert len(err.value.history) > 1 and "did not converge" in str(err.value)


def test_kernel_branch_point_detection_on_crossing_lines():
    b = ProblemBuilder("cross")
    ix = b.add_unknowns("x", [-1.0])
    ip = b.add_unknowns("p", [-1.0])
    b.add_zero("f", lambda v, d: [v[0] ** 2 - v[1] ** 2], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    br = continuation(b.build(), ["p"], bounds={"p": (-1, 1)},
                      settings=Settings(h0=0.13, hmax=0.13, detect_bp=True, directions=(1,)))
    bp = br.special("BP")
    # the corrector on the arclength hyperplane is conditioned like 1/s near a branch point,
    # which limits the bisection on the determinant sign to about sqrt(machine eps)
    assert len(bp) == 1 and abs(bp[0].params["p"]) < 1e-6


def test_work_counters_recorded(fold):
    br = continuation(fold, ["p"], bounds={"p": (-1, 2)}, settings=Settings(h0=0.1, hmax=0.2))
    work = br.settings["work"]
    # every iteration evaluates a residual; chord steps (contcore.newton) reuse factorisations
    assert work["residuals"] >= work["newton_iterations"] > 0
    assert work["factorizations"] > 0


def test_extrema_of_a_parameter_along_a_curve_are_labelled(circle):
    b_settings = Settings(h0=0.05, hmax=0.1, max_steps=1000)
    from contcore.problem import ProblemBuilder
    b = ProblemBuilder("ellipse")
    iu = b.add_unknowns("xy", [2.0, 0.0])
    b.add_zero("f", lambda v, d: [(v[0] / 2) ** 2 + v[1] ** 2 - 1.0], iu, dim=1)
    b.add_parameters(["a", "e"], iu)
    br = continuation(b.build(), ["a", "e"], extrema=("e",), settings=b_settings)
    ex = br.special("EX")
    assert len(ex) == 2
    np.testing.assert_allclose(sorted(s.params["e"] for s in ex), [-1, 1], atol=1e-9)
    np.testing.assert_allclose([s.params["a"] for s in ex], [0, 0], atol=1e-6)


def test_start_exactly_at_a_fold_is_accepted():
    from contcore.problem import ProblemBuilder
    b = ProblemBuilder("fold-start")
    ix = b.add_unknowns("x", [0.0])
    ip = b.add_unknowns("p", [0.0])
    b.add_zero("f", lambda v, d: [v[1] - v[0] ** 2], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[-2 * v[0], 1.0]]))
    b.add_parameters(["p"], ip)
    br = continuation(b.build(), ["p"], bounds={"p": (-1, 1)}, settings=Settings(h0=0.1, hmax=0.1))
    x, p = np.array(br.solutions).T
    assert x.min() < -0.9 and x.max() > 0.9
    np.testing.assert_allclose(p, x ** 2, atol=1e-9)


def test_start_just_past_a_fold_is_accepted():
    # p = -1e-3 has no solution of p = x^2: Newton on the start hyperplane of p wanders
    from contcore.problem import ProblemBuilder
    b = ProblemBuilder("past-fold-start")
    ix = b.add_unknowns("x", [0.3])
    ip = b.add_unknowns("p", [-1e-3])
    b.add_zero("f", lambda v, d: [v[1] - v[0] ** 2], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[-2 * v[0], 1.0]]))
    b.add_parameters(["p"], ip)
    br = continuation(b.build(), ["p"], bounds={"p": (-1, 1)}, settings=Settings(h0=0.1, hmax=0.1))
    x, p = np.array(br.solutions).T
    assert x.min() < -0.9 and x.max() > 0.9
    np.testing.assert_allclose(p, x ** 2, atol=1e-9)


def test_failing_adapter_ends_the_run_with_mx(fold):
    from contcore.errors import ConvergenceError
    from contcore.problem import ProblemBuilder

    def adapter(problem, u, t):
        if u[1] > 1.5:
            raise ConvergenceError("mesh cannot meet its tolerance within ntst_max")
        return None

    b = ProblemBuilder.extend(fold)
    b.add_adapter(adapter)
    br = continuation(b.build(), ["p"], settings=Settings(h0=0.1, hmax=0.1, directions=(1,)))
    assert br.status == "failed" and br.special_points[-1].kind == "MX"
    assert "adaptation failed" in br.message and br.columns["p"].max() > 1.5


def test_interrupted_run_labels_its_last_point(fold):
    run = Continuation(fold, ["p"], settings=Settings(h0=0.1, hmax=0.1, directions=(1,)))
    for k, _ in enumerate(run):
        if k == 5:
            break
    run.interrupted("stopped by the test")
    br = run.branch()
    assert br.status == "stopped" and br.ends == ("SIGINT",)
    assert br.special_points[-1].kind == "EP" and br.special_points[-1].index == br.n_points - 1


def _close_folds(a):
    """``p = x^3 - a x``: two folds at ``x = -+sqrt(a / 3)``, ``Delta p = 4 (a / 3)^{3/2}`` apart."""
    b = ProblemBuilder("close folds")
    ix = b.add_unknowns("x", [-0.2])
    ip = b.add_unknowns("p", [-0.008 + 0.2 * a])
    b.add_zero("f", lambda v, d: [v[1] - v[0] ** 3 + a * v[0]], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[-3 * v[0] ** 2 + a, 1.0]]))
    b.add_parameters(["p"], ip)
    b.add_test("fold", lambda v, d: [3 * v[0] ** 2 - a], ix, events=["SN"])
    return b.build()


@pytest.mark.parametrize("guard", [True, False])
def test_a_fold_pair_inside_one_step_is_found_only_with_the_guard(guard):
    a = 0.02
    br = continuation(_close_folds(a), ["p"], bounds={"p": (-1.0, 1.0)},
                      settings=Settings(h0=0.3, hmax=0.5, directions=(1,), guard_folds=guard))
    folds = sorted(s.u[0] for s in br.special("SN"))
    x = np.array(br.solutions)[:, 0]
    if guard:
        np.testing.assert_allclose(folds, [-np.sqrt(a / 3), np.sqrt(a / 3)], atol=1e-8)
    else:  # the failure mode the guard exists for: one step straddles both folds
        assert folds == [] and np.any((x[:-1] < -np.sqrt(a / 3)) & (x[1:] > np.sqrt(a / 3)))


def test_turns_twice_sees_a_dip_of_the_parameter_and_not_a_straight_step():
    from contcore.step_control import turns_twice

    t = np.array([0.6, 0.8])
    assert not turns_twice(np.zeros(2), t, np.array([0.6, 0.8]), t, 1)  # straight line
    assert turns_twice(np.zeros(2), t, np.array([1.0, 0.05]), t, 1)  # net change << tangents
    assert not turns_twice(np.zeros(2), t, np.array([1.0, 0.05]), -t, 1)  # one sign change: a test's job


def test_turns_twice_ignores_a_parameter_constant_to_rounding():
    # a cycle family near a homoclinic orbit: the parameter's tangent component is 1e-13 and
    # its Hermite interpolant's shape is rounding noise, not a pair of folds
    from contcore.step_control import fold_guard_resolution, turns_twice

    t0, t1 = np.array([1.0, 6e-13]), np.array([1.0, 5e-13])
    U1 = np.array([2.0, 0.2 + 1e-15])
    U0 = np.array([0.0, 0.2])
    assert turns_twice(U0, t0, U1, t1, 1)  # as shapes go, a dip
    assert not turns_twice(U0, t0, U1, t1, 1, resolution=fold_guard_resolution(1e-10, 2.0, 0.2, 0.2))


def test_no_steps_keeps_the_corrected_start_point_only(fold):
    br = continuation(fold, ["p"], settings=Settings(max_steps=0))
    assert br.n_points == 1
    assert [s.kind for s in br.special_points] == ["EP"]
    assert br.status == "stopped" and "maximum number of steps (0)" in br.message


def test_stop_message_gives_parameters_to_seven_digits(fold):
    high = 1.3 + 2e-16
    assert repr(high) == "1.3000000000000003"
    br = continuation(fold, ["p"], bounds={"p": (-1, high)}, settings=Settings(h0=0.1, hmax=0.2))
    assert "parameter bound reached at p=1.3" in br.message
    assert "1.30000000" not in br.message


def test_missing_column_error_names_the_columns_without_their_derivatives(fold):
    br = continuation(fold, ["p"], bounds={"p": (-1, 2)}, settings=Settings(h0=0.1, hmax=0.2))
    with pytest.raises(ProblemSpecError) as err:
        br.column("q")
    text = str(err.value)
    assert "'p'" in text and "ds:" in text and "'ds:" not in text
