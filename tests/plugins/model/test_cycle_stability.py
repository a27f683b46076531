"""The Floquet test shared by every periodic-orbit method (``contcore_model.cycle_stability``).

References: the signs of the test functions on either side of each crossing, the closed-form
classification of multiplier sets, and NaN/extra values by construction of the inputs.
"""

import numpy as np
import pytest

from contcore_model.cycle_stability import CycleStability, bifurcation_tests, count_unstable, is_neimark_sacker


@pytest.mark.parametrize(
    "mu, signs",
    [
        ([0.5, -0.9], (1, 1, -1)),
        ([0.5, -1.1], (-1, 1, -1)),
        ([1.1, -0.9], (1, -1, -1)),
        ([0.9 * np.exp(1j), 0.9 * np.exp(-1j)], (1, 1, -1)),
        ([1.1 * np.exp(1j), 1.1 * np.exp(-1j)], (1, 1, 1)),
    ],
)
def test_bifurcation_test_signs(mu, signs):
    tests = bifurcation_tests(np.array(mu))
    assert (np.sign(tests["PD"]), np.sign(tests["SN"]), np.sign(tests["NS"])) == signs


def test_neimark_sacker_versus_neutral_saddle():
    assert is_neimark_sacker(np.array([np.exp(0.3j), np.exp(-0.3j), 0.2]))
    assert not is_neimark_sacker(np.array([2.0, 0.5, 0.1]))
    assert not is_neimark_sacker(np.array([2.0, 0.5, 0.3 * np.exp(1j), 0.3 * np.exp(-1j)]))


def test_bifurcation_tests_of_multipliers_beyond_the_float_range():
    tests = bifurcation_tests(np.array([np.inf, 0.5]))
    assert all(np.isfinite(v) for v in tests.values())
    assert np.sign(tests["PD"]) == 1 and np.sign(tests["SN"]) == -1 and np.sign(tests["NS"]) == 1


def test_unreliable_multipliers_give_nan_values_and_discard_cycle_events():
    stability = CycleStability.of([1.1, -0.9], reliable=False, extra_values=(0.5,))
    values = stability.values()
    assert np.all(np.isnan(values[:3])) and values[3] == 0.5
    assert [stability.classify(e) for e in ("PD", "SN", "NS", "Tinf")] == [None, None, None, "Tinf"]


def test_given_test_values_replace_those_of_the_multipliers():
    """A partial spectrum (harmonic balance's shift-invert Hill exponents) brings its own tests."""
    stability = CycleStability.of([0.5, np.nan], tests={"PD": -1.0, "SN": 2.0, "NS": 3.0})
    np.testing.assert_array_equal(stability.values(), [-1.0, 2.0, 3.0])


def test_result_records_the_count_the_multipliers_and_the_method_columns():
    result = CycleStability.of([1.5, 0.2j, -0.2j], columns={"floquet_leak": 1e-3}).result()
    assert list(result.columns) == ["n_unstable", "multipliers", "floquet_leak"]
    assert result.columns["n_unstable"] == 1
    np.testing.assert_array_equal(result.columns["multipliers"], [1.5, 0.2j, -0.2j])


def test_unknown_multipliers_do_not_count_as_unstable():
    assert count_unstable(np.array([1.2, np.nan, 1.0 + 1e-7, -3.0])) == 2


def test_a_neutral_saddle_zero_of_ns_is_no_neimark_sacker_point():
    saddle = CycleStability.of([2.0, 0.5, 0.1])
    assert abs(saddle.values()[2]) < 1e-15
    assert saddle.classify("NS") is None
    assert CycleStability.of([np.exp(0.3j), np.exp(-0.3j), 0.2]).classify("NS") == "NS"


def test_crossing_tests_keep_their_signs_when_a_multiplier_inside_the_circle_enters_the_set():
    # the cut of a partial spectrum: a real multiplier or a complex pair inside the circle
    # joins the dominant set. The products flip (SN by mu - 1 < 0, NS by |mu|^2 - 1 < 0), the
    # crossing tests do not (the shell by shooting, issue 19: spurious SN and NS on its saddle branch)
    from contcore_model.cycle_stability import crossing_tests

    base = np.array([1.02, 0.95 * np.exp(0.4j), 0.95 * np.exp(-0.4j)])
    for extra in ([0.9], [0.9 * np.exp(2j), 0.9 * np.exp(-2j)]):
        wider = np.concatenate([base, extra])
        before, after = bifurcation_tests(base), bifurcation_tests(wider)
        assert any(np.sign(before[e]) != np.sign(after[e]) for e in ("SN", "NS"))
        assert all(np.sign(crossing_tests(base)[e]) == np.sign(crossing_tests(wider)[e]) for e in ("PD", "SN", "NS"))


@pytest.mark.parametrize("mu, event", [(1.0 + 1e-7, "SN"), (-1.0 - 1e-7, "PD"), (np.exp(1e-7 + 0.3j), "NS")])
def test_crossing_tests_change_sign_where_a_multiplier_of_their_kind_crosses_the_circle(mu, event):
    from contcore_model.cycle_stability import crossing_tests, on_circle

    rest = np.array([0.5, 0.8 * np.exp(1j), 0.8 * np.exp(-1j)])
    pair = [mu, np.conj(mu)] if event == "NS" else [mu]
    inside = np.concatenate([rest, np.array(pair) / (1 + 2e-7)])
    outside = np.concatenate([rest, pair])
    signs = {e: np.sign(crossing_tests(outside)[e]) * np.sign(crossing_tests(inside)[e]) for e in ("PD", "SN", "NS")}
    assert signs == {e: (-1.0 if e == event else 1.0) for e in signs}
    assert on_circle(outside, event) and not on_circle(rest, event)


def test_crossing_tests_are_continuous_where_a_complex_pair_turns_real():
    # mu = 0.99 +- i d and 0.99 +- d have the same products for d -> 0: no jump for the
    # locator to chase (a largest-log|mu|-per-kind test jumps there from "no real one" to -0.0016)
    from contcore_model.cycle_stability import crossing_tests

    rest = np.array([0.9 * np.exp(1j), 0.9 * np.exp(-1j)])
    pair = crossing_tests(np.concatenate([rest, [0.99 + 1e-7j, 0.99 - 1e-7j]]))
    real = crossing_tests(np.concatenate([rest, [0.99 + 1e-7, 0.99 - 1e-7]]))
    assert all(np.isclose(pair[e], real[e], rtol=1e-9, atol=0) for e in ("PD", "SN", "NS"))
