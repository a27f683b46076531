import numpy as np
import pytest

from contcore import ProblemSpecError, Settings, continuation
from contcore.switching import switch_at_branch_point
from contcore_ep import equilibrium_problem
from contcore_model import hopf_data

from tests.plugins.ep.models import FOLD, ISOLA, PITCHFORK, TRANSCRITICAL, brusselator, predator_prey

S = Settings(h0=0.05, hmax=0.1)


def test_fold_of_p_minus_x_squared():
    br = continuation(equilibrium_problem(FOLD, [1.0], [1.0]), ["p"], bounds={"p": (-1, 2)}, settings=S)
    sn = br.special("SN")
    assert len(sn) == 1 and abs(sn[0].params["p"]) < 1e-9
    stable = br.columns["n_unstable"]
    x = np.array(br.solutions)[:, 0]
    assert np.all(stable[x > 1e-6] == 0) and np.all(stable[x < -1e-6] == 1)


@pytest.mark.parametrize("field, other", [(TRANSCRITICAL, lambda p: p), (PITCHFORK, lambda p: np.sqrt(p))])
def test_branch_point_found_and_switched(field, other):
    prob = equilibrium_problem(field, [0.0], [-0.5])
    br = continuation(prob, ["p"], bounds={"p": (-0.5, 0.5)}, settings=S)
    bp = br.special("BP")
    assert len(bp) == 1 and abs(bp[0].params["p"]) < 1e-8 and not br.special("SN")
    start, tangent = switch_at_branch_point(prob, bp[0], ["p"], step=0.05)
    new = continuation(start, ["p"], bounds={"p": (-0.5, 0.5)}, start_tangent=tangent, settings=S)
    x, p = np.array(new.solutions).T
    assert np.ptp(x) > 0.3
    on = p > 1e-6
    np.testing.assert_allclose(np.abs(x[on]), other(p[on]), atol=1e-8)


@pytest.mark.parametrize("A", [0.5, 1.0, 2.0])
def test_brusselator_hopf_point_and_frequency(A):
    vf = brusselator()
    B0 = 0.5 + A * A
    br = continuation(equilibrium_problem(vf, [A, B0 / A], [A, B0]), ["B"],
                      bounds={"B": (0.5 + A * A, 2 + A * A)}, settings=S)
    hb = br.special("HB")
    assert len(hb) == 1
    assert hb[0].params["B"] == pytest.approx(1 + A * A, abs=1e-8)
    x = hb[0].u[:2]
    data = hopf_data(vf, x, [A, hb[0].params["B"]])
    assert data.omega == pytest.approx(A, rel=1e-7)
    assert br.columns["n_unstable"][-1] == 2


def test_isola_of_equilibria_is_a_closed_loop():
    br = continuation(equilibrium_problem(ISOLA, [1.0], [0.0]), ["p"], settings=Settings(h0=0.05, hmax=0.1, max_steps=500))
    assert "closed loop" in br.message
    assert len(br.special("SN")) == 2
    np.testing.assert_allclose(sorted(abs(s.params["p"]) for s in br.special("SN")), [1, 1], atol=1e-9)


def test_wrong_start_shapes_are_reported():
    with pytest.raises(ProblemSpecError, match="`x0` has shape"):
        equilibrium_problem(brusselator(), [1.0], [1.0, 2.0])
    with pytest.raises(ProblemSpecError, match="missing for \\['B'\\]"):
        equilibrium_problem(brusselator(), [1.0, 2.0], {"A": 1.0})


@pytest.mark.parametrize("detect_bp", [False, True])
def test_transcritical_point_of_pp2_is_one_bp_on_both_branches(detect_bp):
    # along the fish branch the SN test vanishes at the crossing with the trivial branch too;
    # the corrector is ill-conditioned there, so the zero is located to ~1e-5 only and an
    # absolute rank test called it a fold
    field = predator_prey()
    settings = Settings(h0=0.02, hmin=0.01, hmax=0.06, max_steps=100, detect_bp=detect_bp)
    trivial = continuation(equilibrium_problem(field, np.zeros(2), [0.0, 3.0, 5.0, 3.0]), ("quota",),
                           bounds={"quota": (0.0, 1.0)}, settings=settings, name="trivial")
    bp = trivial.special("BP")
    assert len(bp) == 1 and bp[0].params["quota"] == pytest.approx(0.6, abs=1e-8)
    problem, tangent = switch_at_branch_point(equilibrium_problem(field, np.zeros(2), [0.0, 3.0, 5.0, 3.0]),
                                              bp[0], ("quota",), step=0.02)
    fish = continuation(problem, ("quota",), bounds={"quota": (0.0, 1.0)}, start_tangent=tangent,
                        settings=settings, name="fish")
    near = [s for s in fish.special_points if abs(s.params["quota"] - 0.6) < 1e-3 and s.kind != "EP"]
    assert [s.kind for s in near] == ["BP"]
    assert not [s for s in fish.special("SN") if s.params["quota"] < 0.8]
