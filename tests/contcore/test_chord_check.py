"""The chord check (``Settings.chord_probes``, :mod:`contcore.chord_check`): a step that jumps a
narrow peak is refused and the peak's folds are found; a smooth curve is followed as without it."""

import numpy as np
import pytest

from contcore import Settings, continuation
from contcore.chord_check import allowed_offset, chord_check, chord_model
from contcore.errors import ProblemSpecError
from contcore.newton import NewtonResult, WorkCounters
from contcore.problem import ProblemBuilder
from contcore.step_norm import StepNorm

# the leaning peak x (1 + ((p - C x) / W)^2) = A: a Lorentzian of height A and half-width W
# in q = p - C x, sheared by C x (a hardening resonance peak); C A / W = 2 bends it past two folds
A, W, C = 1.0, 0.01, 0.02


def _leaning_peak(p0):
    b = ProblemBuilder("leaning peak")
    ix = b.add_unknowns("x", [0.0])
    ip = b.add_unknowns("p", [p0])

    def jac(v, d):
        x, q = v[0], v[1] - C * v[0]
        return np.array([[1 + (q / W) ** 2 - 2 * C * x * q / W ** 2, 2 * x * q / W ** 2]])

    b.add_zero("f", lambda v, d: [v[0] * (1 + ((v[1] - C * v[0]) / W) ** 2) - A], np.r_[ix, ip], dim=1, jac=jac)
    b.add_parameters(["p"], ip)
    b.add_test("fold", lambda v, d: [jac(v, d)[0, 0]], np.r_[ix, ip], events=["SN"])
    return b.build()


def _peak_folds():
    """``(p, x)`` of the two folds in closed form: on the curve ``x = A / (1 + r^2)``,
    ``p = W r + C x`` with ``r = q / W``, and ``F_x = 0`` reads ``(1 + r^2)^2 = 2 (C A / W) r``,
    ``r^4 + 2 r^2 - 4 r + 1 = (r - 1)(r^3 + r^2 + 3 r - 1) = 0``."""
    r = np.roots([1.0, 0.0, 2.0, -4.0, 1.0])
    r = np.sort(r[np.abs(r.imag) < 1e-12].real)
    x = A / (1 + r ** 2)
    return W * r + C * x, x


# U = (x, p, mu_p): a step of length sqrt(2) moves p by about 1; bounds far from the peak
STEP = np.sqrt(2.0)
BOUNDS = {"p": (-0.6, 1.5)}


def _run(p0, probes, weights=None):
    return continuation(_leaning_peak(p0), ["p"], bounds=BOUNDS, parameter_weights=weights,
                        settings=Settings(h0=STEP, hmax=STEP, directions=(1,), chord_probes=probes))


def _jumped(branch):
    p_folds, _ = _peak_folds()
    p = branch.columns["p"]
    return bool(np.any((p[:-1] < p_folds.min()) & (p[1:] > p_folds.max())))


@pytest.mark.parametrize("probes", [0, 1])
def test_a_step_across_a_narrow_peak_is_refused_by_its_midpoint(probes):
    # the first step's midpoint lies at p = 0, on the peak's flank (x = 0.5), its ends on the
    # background (x ~ 1e-4) with parallel tangents: nothing at the ends shows the peak
    branch = _run(-0.5, probes)
    p_folds, x_folds = _peak_folds()
    sn = sorted(branch.special("SN"), key=lambda s: s.params["p"])
    if probes:
        assert branch.settings["work"]["chord_refusals"] >= 1 and not _jumped(branch)
        np.testing.assert_allclose([s.params["p"] for s in sn], np.sort(p_folds), atol=1e-9)
        np.testing.assert_allclose([s.u[0] for s in sn], x_folds[np.argsort(p_folds)], atol=1e-7)
    else:  # the failure mode the check exists for
        assert sn == [] and _jumped(branch)


def test_in_a_weighted_step_norm_the_midpoint_probe_refuses_the_step_over_the_peak():
    # the weight 4 on p halves its motion per step: from p = -0.25 the first step's midpoint
    # is at p = 0 again, and the chord, the probe's hyperplane and its bound are those of the
    # weighted norm (contcore.step_norm)
    branch = _run(-0.25, 1, weights={"p": 4.0})
    p_folds, _ = _peak_folds()
    assert branch.settings["work"]["chord_refusals"] >= 1 and not _jumped(branch)
    np.testing.assert_allclose(sorted(s.params["p"] for s in branch.special("SN")), np.sort(p_folds), atol=1e-9)


@pytest.mark.parametrize("probes", [1, 3])
def test_a_peak_between_the_probes_is_seen_only_by_denser_probes(probes):
    # the peak's flank at p = 0 lies a quarter into the first step: the midpoint (p = 0.25)
    # is on the background, the probe at tau = 1/4 on the flank (the limit stated in
    # contcore.chord_check: a feature narrower than the probes' spacing may lie between them)
    branch = _run(-0.25, probes)
    assert len(branch.special("SN")) == (2 if probes == 3 else 0)
    assert _jumped(branch) == (probes == 1)


def _circle():
    b = ProblemBuilder("circle")
    ix = b.add_unknowns("x", [1.0])
    ip = b.add_unknowns("p", [0.0])
    b.add_zero("f", lambda v, d: [v[0] ** 2 + v[1] ** 2 - 1.0], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[2 * v[0], 2 * v[1]]]))
    b.add_parameters(["p"], ip)
    return b.build()


def _inflection():
    b = ProblemBuilder("inflection")
    ix = b.add_unknowns("x", [-1.5])
    ip = b.add_unknowns("p", [-1.5 - 1.5 ** 3])
    b.add_zero("f", lambda v, d: [v[1] - v[0] - v[0] ** 3], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[-1.0 - 3 * v[0] ** 2, 1.0]]))
    b.add_parameters(["p"], ip)
    return b.build()


@pytest.mark.parametrize("make, bounds", [(_circle, {}), (_inflection, {"p": (-6.0, 6.0)})])
def test_on_a_smooth_curve_the_check_refuses_nothing_and_changes_nothing(make, bounds):
    settings = Settings(h0=0.1, hmax=1.0, directions=(1,), max_steps=200)
    plain = continuation(make(), ["p"], bounds=bounds, settings=settings)
    checked = continuation(make(), ["p"], bounds=bounds, settings=Settings(**{
        **{f: getattr(settings, f) for f in ("h0", "hmax", "directions", "max_steps")}, "chord_probes": 3}))
    work = checked.settings["work"]
    assert work["chord_probes"] >= 3 * (checked.n_points - 2) and work["chord_refusals"] == 0
    np.testing.assert_array_equal(np.array(checked.solutions), np.array(plain.solutions))


@pytest.mark.parametrize("theta", [0.05, 0.3])
def test_the_bend_bound_is_the_sagitta_of_an_arc_turning_by_max_angle(theta):
    # the unit circle's arc from angle pi/2 + theta/2 to pi/2 - theta/2: its chord lies at
    # height cos(theta/2), of length L = 2 sin(theta/2); the arc's height over the chord at the
    # fraction tau is the exact sagitta profile
    L = 2 * np.sin(theta / 2)
    tau = np.linspace(0.05, 0.95, 19)
    exact = np.sqrt(1 - (L * (tau - 0.5)) ** 2) - np.cos(theta / 2)
    bound = np.array([allowed_offset(L, t, theta) for t in tau])
    np.testing.assert_allclose(bound, exact, rtol=theta ** 2 / 10)
    # and the step's model, its cubic Hermite graph over the chord, bends the same way, to
    # within the cubic's error L^4 max|y''''| / 384 (y: the arc over its chord), L theta^3 / 128
    # to leading order, a little more with y'''' growing off the arc's middle
    U0, U1 = np.array([-np.sin(theta / 2), np.cos(theta / 2)]), np.array([np.sin(theta / 2), np.cos(theta / 2)])
    t0, t1 = np.array([np.cos(theta / 2), np.sin(theta / 2)]), np.array([np.cos(theta / 2), -np.sin(theta / 2)])
    length, e, model = chord_model(U0, t0, U1, t1, StepNorm())
    assert length == pytest.approx(L) and np.allclose(e, [1.0, 0.0])
    height = np.array([model(t)[0][1] for t in tau]) - np.cos(theta / 2)
    np.testing.assert_allclose(height, exact, rtol=0, atol=L * theta ** 3 / 100)


def test_a_probe_that_does_not_converge_refuses_the_step():
    def fails(system, x0, row, target):
        return NewtonResult(converged=False, x=x0, iterations=10, history=(1.0,), message="no convergence")

    counters = WorkCounters()
    t = np.array([1.0, 0.0])
    reason = chord_check(fails, None, StepNorm(), np.zeros(2), t, np.array([1.0, 0.0]), t,
                         Settings(chord_probes=2), counters)
    assert "found no curve point" in reason and "no convergence" in reason
    assert (counters.chord_probes, counters.chord_refusals) == (1, 1)  # the first failure decides


@pytest.mark.parametrize("value", [-1, True, 1.5])
def test_chord_probes_must_be_a_count(value):
    with pytest.raises(ProblemSpecError, match="chord_probes"):
        Settings(chord_probes=value)
