"""Cycles of a fixed period in (Omega, eps): the homoclinic (Tinf) recipe on the two-dof ROM."""

import attrs
import numpy as np
import pytest

from contcore import Study
from contcore.errors import ProblemSpecError
from contcore_dynamics import integrate
from contcore_oscillators.two_dof import two_dof
from contcore_recipes.homoclinic import (
    APPROACH_SETTINGS,
    FAMILY_SETTINGS,
    TINF_ADAPTATION,
    critical_eps,
    frc_po_from_above,
    large_period_cycles,
    tinf_curve,
)
from contcore_ssm import reduce


@pytest.fixture(scope="module")
def family(qo_study, rom3):
    approach = large_period_cycles(qo_study, rom3, "frc_po", period=220.0, ntst=40,
                                   settings=attrs.evolve(APPROACH_SETTINGS, hmax=5.0, max_steps=200))
    curve = tinf_curve(qo_study, rom3, "tinf_approach", settings=attrs.evolve(FAMILY_SETTINGS, max_steps=8))
    return approach, curve


def test_approach_ends_on_the_period_bound(family):
    approach, _ = family
    end = approach.special_points[-1]
    assert end.kind == "EP" and end.params["T"] == pytest.approx(220.0, rel=1e-12)
    assert any(p.kind == "Tinf" for p in approach.special_points)


def test_family_cycles_return_after_the_fixed_period_by_direct_integration(family, rom3):
    _, curve = family
    assert np.ptp(curve.column("eps")) > 1e-5
    for k in (0, curve.n_points - 1):
        u = curve.solutions[k]
        p = [curve.column("Omega")[k], curve.column("eps")[k]]
        traj = integrate(rom3.cartesian, u[:4], p, (0.0, 220.0))
        assert np.linalg.norm(traj.state[:, -1] - u[:4]) < 1e-6 * np.linalg.norm(u[:4])


def test_period_below_the_hopf_period_is_named(qo_study, rom3):
    with pytest.raises(ProblemSpecError, match="period"):
        large_period_cycles(qo_study, rom3, "frc_po", period=10.0, name="tinf_bad")


@pytest.mark.slow  # about 5 minutes on 2 busy cores: the approach to T = 5000 and its family, adapted meshes
def test_homoclinic_limit_has_the_papers_omega_and_critical_eps_in_the_papers_gauge(tmp_path):
    """Paper Fig. poTinf_x2 / homo_x1 (O(3), eps = 0.03, T = 5000): Omega_homo = 0.9963, eps_crit = 0.0232.

    Both are sensitive to the gauge of the resonant solves (normal-form gauge: 0.99733 and
    0.02785, docs/fidelity.md); the paper's numbers are SSMTool's, i.e. gauge "ssmtool".
    Near a homoclinic orbit the period grows without bound, so the family of cycles of one
    large period has an eps minimum, the critical eps.  Measured: 0.996399 and 0.023246.
    """
    rom = reduce(two_dof(eps=0.03), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    study = Study(tmp_path, save_every=1000)
    po = frc_po_from_above(study, rom, (0.8, 1.3))
    hb1 = int(np.argmin([p.params["Omega"] for p in po.special("HB")]))
    approach = large_period_cycles(study, rom, "frc_po", hb=hb1, period=5000.0, ntst=80,
                                   adaptation=TINF_ADAPTATION)
    assert approach.special_points[-1].params["Omega"] == pytest.approx(0.9963, abs=2e-4)
    curve = tinf_curve(study, rom, "tinf_approach", adaptation=TINF_ADAPTATION)
    assert min(critical_eps(curve)) == pytest.approx(0.0232, abs=5e-4)


def test_torus_amplitudes_refuse_a_run_that_adapted_its_mesh(qo_study, rom3):
    from contcore_recipes import add_torus_amplitudes

    large_period_cycles(qo_study, rom3, "frc_po", period=220.0, ntst=40, adaptation=TINF_ADAPTATION,
                        settings=attrs.evolve(APPROACH_SETTINGS, hmax=5.0, max_steps=200), name="adapted")
    with pytest.raises(ProblemSpecError, match="adapted its collocation mesh"):
        add_torus_amplitudes(qo_study, "adapted", rom3)
