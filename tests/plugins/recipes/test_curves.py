"""PD and fold curves of tori in (Omega, eps) from a short two-dof FRC-QO (O(3), eps = 0.01)."""

import attrs
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore.errors import ProblemSpecError
from contcore_recipes.curves import CURVE_SETTINGS, pd_curves, sn_curves

SHORT = attrs.evolve(CURVE_SETTINGS, h0=1e-2, hmax=0.5, max_steps=12)


def monodromy_by_integration(field, x0, p, period):
    """``Phi(T)`` of ``Phi' = f_x(x(t), p) Phi``, ``Phi(0) = I``, integrated with the orbit (DOP853)."""
    n = field.dim

    def rhs(t, y):
        phi = y[n:].reshape(n, n)
        return np.concatenate([field.f(y[:n], p), (field.dfdx(y[:n], p) @ phi).ravel()])

    sol = solve_ivp(rhs, (0.0, period), np.concatenate([x0, np.eye(n).ravel()]), method="DOP853",
                    rtol=1e-11, atol=1e-13)
    return sol.y[n:, -1].reshape(n, n)


def _multipliers_at_end(branch, field):
    u, period = branch.solutions[-1], branch.column("T")[-1]
    p = np.array([branch.column("Omega")[-1], branch.column("eps")[-1]])
    return np.linalg.eigvals(monodromy_by_integration(field, u[: field.dim], p, period))


@pytest.fixture(scope="module")
def pd_run(qo_study, rom3):
    (name,) = pd_curves(qo_study, rom3, "frc_qo", settings=SHORT)
    return qo_study.load(name)


@pytest.fixture(scope="module")
def sn_run(qo_study, rom3):
    (name,) = sn_curves(qo_study, rom3, "frc_qo", labels=[2], settings=SHORT)
    return qo_study.load(name)


def test_pd_curve_leaves_the_eps_level_and_keeps_a_multiplier_minus_one(pd_run):
    eps = pd_run.column("eps")
    assert np.ptp(eps) > 1e-4
    assert np.max(pd_run.column("critical_error")) < 1e-6  # measured 7e-10


def test_pd_curve_end_has_multiplier_minus_one_by_direct_integration(pd_run, rom3):
    mu = _multipliers_at_end(pd_run, rom3.cartesian)
    assert np.min(np.abs(mu + 1)) < 1e-6


def test_fold_curve_end_has_a_double_multiplier_one_by_direct_integration(sn_run, rom3):
    mu = _multipliers_at_end(sn_run, rom3.cartesian)
    near_one = np.sort(np.abs(mu - 1))
    assert near_one[1] < 1e-3  # trivial multiplier and the fold's (a Jordan block splits ~ sqrt(error))


def test_curves_are_graph_edges_with_torus_amplitudes(qo_study, pd_run, sn_run):
    assert qo_study.graph.edges["frc_qo", "pd_curve_4"]["kind"] == "PD"
    assert qo_study.graph.edges["frc_qo", "sn_curve_2"]["kind"] == "SN"
    assert np.all(np.isfinite(pd_run.column("amp.x1"))) and np.all(pd_run.column("amp.x1") > 0)


def test_unknown_label_is_named(qo_study, rom3):
    with pytest.raises(ProblemSpecError, match="label"):
        pd_curves(qo_study, rom3, "frc_qo", labels=[99])


def test_torus_amplitude_at_the_start_equals_the_frc_qo_value_at_the_pd_point(qo_study, pd_run):
    """Same cycle, two runs: the curve's amplitude column at eps = 0.01 is the FRC-QO's at PD4."""
    pd = [p for p in qo_study.load("frc_qo").special("PD") if p.label == 4][0]
    k = int(np.argmin(np.abs(pd_run.column("eps") - 0.01) + np.abs(pd_run.column("Omega") - pd.params["Omega"])))
    qo = qo_study.load("frc_qo")
    assert pd_run.column("amp.x1")[k] == pytest.approx(qo.column("amp.x1")[pd.index], rel=1e-8)  # measured 1e-11


@pytest.mark.slow
def test_pd_curve_crosses_eps_level_where_a_one_parameter_run_finds_the_pd(pd_run, tmp_path):
    """At an eps level between 0.01 and the curve's largest eps, the FRC-QO (an independent
    one-parameter run) has its first PD where the PD curve crosses that level."""
    from contcore import Study
    from contcore_oscillators.two_dof import two_dof
    from contcore_recipes import frc_po, frc_qo
    from contcore_recipes.curves import level_crossings
    from contcore_recipes.frc import QO_SETTINGS
    from contcore_ssm import reduce

    level = 0.5 * (0.01 + pd_run.column("eps").max())
    (omega,) = level_crossings(pd_run, level)
    rom = reduce(two_dof(eps=level), master=(0, 1), order=3, resonance=(1, 2))
    study = Study(tmp_path, save_every=10_000)
    frc_po(study, rom, (0.7, 1.1))
    qo = frc_qo(study, rom, "frc_po", ntst=40, settings=attrs.evolve(QO_SETTINGS, max_steps=200))
    assert qo.special("PD")[0].params["Omega"] == pytest.approx(omega, abs=1e-6)
