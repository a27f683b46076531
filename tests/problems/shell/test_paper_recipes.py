"""The paper-scale recipes on the shell: PD / SN curves of tori, the PD cascade, attractors.

All on the paper's full mesh (``shell()``, 1320 DOF, eps = 0.03) with the O(5) SSM ROM of
modes 1-2 in 1:2 resonance; one module-scoped study holds FRC-PO over [144, 153] and FRC-QO
from HB1 (12 PD, 6 SN, ends where the cycle collapses near HB2).  Measured on the shared
2-core machine: ROM 7 s, FRC-PO 13 s, FRC-QO 30 s, each curve (40 steps per direction) 10 s,
cascade (depth 2, 40 steps each) 9 s.

Independent checks: the critical Floquet multiplier of the curve's end point is recomputed by
integrating the variational equation along the stored cycle (DOP853), not from the
collocation matrices the continuation used; the doubled branch's period is compared with the
parent PD point's period; the attractor simulated at a stable point of the period-2 branch
(from the ROM fixed point, through a transient) has the maxima of that continued cycle.
"""

import attrs
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contcore.study import Study
from contcore_recipes import frc_po, frc_qo
from contcore_recipes.attractors import rom_attractors
from contcore_recipes.cascade import CASCADE_SETTINGS, period_doubling_cascade
from contcore_recipes.curves import CURVE_SETTINGS, bifurcation_curves
from contcore_ssm import reduce

OUTPUTS = ("z_out1", "z_out2")
EPS = 0.03
CURVE_STEPS = attrs.evolve(CURVE_SETTINGS, max_steps=40)
CASCADE_STEPS = attrs.evolve(CASCADE_SETTINGS, max_steps=40)
ATTRACTOR_OMEGA = np.linspace(149.388, 149.438, 5)


@pytest.fixture(scope="module")
def paper_rom(paper_system):
    return reduce(paper_system, master=(0, 1), order=5, resonance=(1, 2))


@pytest.fixture(scope="module")
def qo_study(tmp_path_factory, paper_rom):
    study = Study(tmp_path_factory.mktemp("shell_paper_recipes"), save_every=10_000)
    frc_po(study, paper_rom, (144.0, 153.0), outputs=OUTPUTS)
    frc_qo(study, paper_rom, "frc_po", outputs=OUTPUTS)
    return study


def _curve(study, rom, kind):
    label = study.load("frc_qo").special(kind)[0].label
    (name,) = bifurcation_curves(study, rom, "frc_qo", kind, labels=[label], eps_range=(1e-4, 0.06),
                                 settings=CURVE_STEPS, outputs=OUTPUTS)
    return study.load(name)


@pytest.fixture(scope="module")
def pd_run(qo_study, paper_rom):
    return _curve(qo_study, paper_rom, "PD")


@pytest.fixture(scope="module")
def sn_run(qo_study, paper_rom):
    return _curve(qo_study, paper_rom, "SN")


def _multipliers_at_end(branch, field):
    """Eigenvalues of ``Phi(T)``, ``Phi' = f_x(x(t), p) Phi``, integrated with the cycle's first state."""
    n = field.dim
    x0, period = branch.solutions[-1][:n], branch.column("T")[-1]
    p = np.array([branch.column("Omega")[-1], branch.column("eps")[-1]])

    def rhs(t, y):
        phi = y[n:].reshape(n, n)
        return np.concatenate([field.f(y[:n], p), (field.dfdx(y[:n], p) @ phi).ravel()])

    sol = solve_ivp(rhs, (0.0, period), np.concatenate([x0, np.eye(n).ravel()]), method="DOP853",
                    rtol=1e-11, atol=1e-13)
    return np.linalg.eigvals(sol.y[n:, -1].reshape(n, n))


def _reaches_below_eps_with_an_end(branch):
    ends = [p for p in branch.special_points if p.kind in ("EX", "EP") and p.params["eps"] < EPS - 1e-6]
    return branch.column("eps").min() < EPS and bool(ends)


@pytest.mark.slow
def test_pd_curve_keeps_the_critical_multiplier_at_minus_one(pd_run):
    mu = np.asarray(pd_run.column("critical_multiplier"))
    assert np.max(np.abs(mu + 1)) < 1e-6
    assert np.max(pd_run.column("critical_error")) < 1e-6  # measured 1.6e-11


@pytest.mark.slow
def test_pd_curve_end_has_multiplier_minus_one_by_direct_integration(pd_run, paper_rom):
    mu = _multipliers_at_end(pd_run, paper_rom.cartesian)
    assert np.min(np.abs(mu + 1)) < 1e-6


@pytest.mark.slow
def test_pd_curve_reaches_below_the_run_level_with_an_end_point(pd_run):
    assert _reaches_below_eps_with_an_end(pd_run)  # measured eps down to 0.01744 (EP)


@pytest.mark.slow
def test_sn_curve_keeps_the_critical_multiplier_at_plus_one(sn_run):
    mu = np.asarray(sn_run.column("critical_multiplier"))
    assert np.max(np.abs(mu - 1)) < 1e-6
    assert np.max(sn_run.column("critical_error")) < 1e-6  # measured 1.2e-10


@pytest.mark.slow
def test_sn_curve_end_has_a_double_multiplier_one_by_direct_integration(sn_run, paper_rom):
    near_one = np.sort(np.abs(_multipliers_at_end(sn_run, paper_rom.cartesian) - 1))
    assert near_one[1] < 1e-3  # trivial multiplier and the fold's (a Jordan block splits ~ sqrt(error))


@pytest.mark.slow
def test_sn_curve_reaches_below_the_run_level_with_an_end_point(sn_run):
    assert _reaches_below_eps_with_an_end(sn_run)  # measured EX at eps 0.013735


@pytest.fixture(scope="module")
def cascade(qo_study, paper_rom):
    pd = min(qo_study.load("frc_qo").special("PD"), key=lambda p: abs(p.params["Omega"] - 149.4))
    names = period_doubling_cascade(qo_study, paper_rom, "frc_qo", pd.label, depth=2, max_branches=1,
                                    settings=CASCADE_STEPS, outputs=OUTPUTS)
    return pd, [qo_study.load(n) for n in names]


@pytest.mark.slow
def test_cascade_doubled_branch_starts_at_twice_the_period(cascade):
    pd, (p2, _) = cascade
    assert p2.column("T")[0] == pytest.approx(2 * pd.params["T"], rel=1e-4)  # measured 1.7e-8
    assert p2.column("Omega")[0] == pytest.approx(pd.params["Omega"], abs=1e-6)


@pytest.mark.slow
def test_cascade_period_two_branch_has_its_own_pd_and_starts_period_four(cascade):
    _, (p2, p4) = cascade
    pd2 = p2.special("PD")
    assert pd2, "period-2 branch has PD points (measured at Omega 149.40418, 149.42555)"
    assert p4.column("T")[0] == pytest.approx(2 * pd2[0].params["T"], rel=1e-4)
    assert p4.special("PD"), "period-4 branch has PD points (measured at 149.40767, 149.42176)"


@pytest.fixture(scope="module")
def attractor_points(paper_rom):
    return rom_attractors(paper_rom, ATTRACTOR_OMEGA, n_transient=300.0, n_record=200.0, n_strobe=16,
                          workers=2, outputs=OUTPUTS)


@pytest.mark.slow
def test_attractor_diagram_has_finite_section_points_at_every_omega(attractor_points):
    for omega in ATTRACTOR_OMEGA:
        section = attractor_points.section[np.isclose(attractor_points.omega, omega)]
        assert section.size > 0 and np.all(np.isfinite(section)), f"Omega = {omega}"
    for values in attractor_points.strobe.values():
        assert values.size > 0 and np.all(np.isfinite(values))


def _cycle_maxima(branch, k, field):
    """Maxima of ``Re z_1`` along the continued cycle ``k``, integrated over one period (DOP853)."""
    p = np.array([branch.column("Omega")[k], branch.column("eps")[k]])
    period = branch.column("T")[k]
    sol = solve_ivp(lambda t, y: field.f(y, p), (0.0, period), branch.solutions[k][: field.dim],
                    method="DOP853", rtol=1e-11, atol=1e-13, dense_output=True)
    q = sol.sol(np.linspace(0.0, period, 20001))[0]
    return q[1:-1][(q[1:-1] > q[:-2]) & (q[1:-1] > q[2:])]


@pytest.mark.slow
def test_attractor_at_a_stable_period_two_cycle_has_that_cycles_maxima(cascade, paper_rom):
    """Simulation (transient from the ROM fixed point) against continuation: the same three maxima."""
    _, (p2, _) = cascade
    omega = p2.column("Omega")
    k = int(np.argmin(np.abs(omega - 149.4005)))
    assert p2.column("n_unstable")[k] == 0
    expected = _cycle_maxima(p2, k, paper_rom.cartesian)
    points = rom_attractors(paper_rom, [omega[k]], n_transient=300.0, n_record=200.0, n_strobe=2,
                            outputs=OUTPUTS)
    distance = np.abs(points.section[:, None] - expected[None, :])
    assert np.max(np.min(distance, axis=1)) < 1e-5  # measured < 1e-6 (3 maxima at 149.39980)
    assert np.all(np.min(distance, axis=0) < 1e-5)
