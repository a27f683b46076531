"""Stroboscopic and event sections against shooting orbits and known limit cycles."""

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore_dynamics.implicit_schemes import generalized_alpha, newmark
from contcore_dynamics.observables import Observable
from contcore_dynamics.poincare import (
    event_section,
    stroboscopic_section,
    stroboscopic_section_mechanical,
)
from contcore_dynamics.reference_systems import duffing as reference_duffing
from contcore_dynamics.reference_systems import van_der_pol
from contcore_dynamics.shooting import OdeShooting, StructuralShooting, shoot
from contcore_model.vector_field import VectorField

VDP_PERIOD = 6.6632868593  # mu = 1 (e.g. Strogatz; Grasman 1987)
VDP_AMPLITUDE = 2.00861986


def test_stroboscopic_points_of_a_stable_orbit_coincide_with_the_shooting_orbit():
    field, p = reference_duffing(), [0.1, 1.0, 1.0, 1.4, 0.3]
    orbit = shoot(OdeShooting(field=field, p=p, amplitude_parameter="F"), [0.0, 0.0], 1.4, 0.3)
    assert orbit.stable
    # transients decay like exp(-c t / 2) ~ 1e-10 after 100 periods
    section = stroboscopic_section(field, [0.0, 0.0], p, n_periods=20, n_transient=100)
    assert section.count == 20
    np.testing.assert_allclose(section.states, np.repeat(orbit.u[:, None], 20, axis=1), atol=1e-8)
    np.testing.assert_allclose(section.t, 2 * np.pi / 1.4 * np.arange(100, 120))


def test_newmark_stroboscopic_points_repeat_the_structural_shooting_orbit(chains):
    system = chains.nonlinear()
    orbit = shoot(StructuralShooting(system=system, steps_per_period=50, scheme=newmark()),
                  np.zeros(6), 1.3, 0.5)
    section = stroboscopic_section_mechanical(system, orbit.u[:3], orbit.u[3:], Omega=1.3,
                                              n_periods=5, steps_per_period=50, eps=0.5,
                                              scheme=newmark())
    np.testing.assert_allclose(section.states, np.repeat(orbit.u[:, None], 5, axis=1), atol=1e-9)


def test_maxima_of_van_der_pol_are_its_amplitude_one_period_apart():
    section = event_section(van_der_pol(), [2.0, 0.0], [1.0], Observable.component(0, 2),
                            t_record=60.0, t_transient=60.0)
    np.testing.assert_allclose(np.diff(section.t), VDP_PERIOD, atol=1e-7)
    np.testing.assert_allclose(section.values, VDP_AMPLITUDE, atol=1e-7)
    assert np.all(section.t >= 60.0)


def test_minima_are_the_mirror_image_of_the_maxima():
    section = event_section(van_der_pol(), [2.0, 0.0], [1.0], Observable.component(0, 2),
                            t_record=30.0, t_transient=60.0, kind="minimum")
    np.testing.assert_allclose(section.values, -VDP_AMPLITUDE, atol=1e-7)


def _rotation(x, p):
    """Polar ``rho' = 1 - rho``, ``theta' = omega``: the circle rho = 1 attracts."""
    return np.stack([1.0 - x[0], p[0] + 0.0 * x[1]])


def test_polar_cosine_section_finds_the_maxima_of_rho_cos_theta():
    field = VectorField(dim=2, parameters=("omega",), f=_rotation, state_names=("rho", "theta"))
    obs = Observable(kind="polar_cosine", rho_index=0, theta_index=1)
    # a linear angle lets the integrator take steps spanning several extrema: bound them
    section = event_section(field, [1.0, 0.5], [2.0], obs, t_record=10.0, max_step=0.5)
    # maxima of cos(0.5 + 2 t) at theta = 2 pi k
    np.testing.assert_allclose(np.mod(section.states[1], 2 * np.pi), 0.0, atol=1e-7)
    np.testing.assert_allclose(section.values, 1.0, atol=1e-9)
    assert section.count == 3


def test_mapped_points_have_one_column_per_section_point():
    section = event_section(van_der_pol(), [2.0, 0.0], [1.0], Observable.component(0, 2),
                            t_record=30.0)
    physical = section.mapped(lambda s: np.vstack([s[0], s[0] ** 2, s[1]]))
    assert physical.shape == (3, section.count)
    with pytest.raises(ProblemSpecError, match="to_physical"):
        section.mapped(lambda s: s[0])


def test_unknown_extremum_kind_is_rejected():
    with pytest.raises(ProblemSpecError, match="kind"):
        event_section(van_der_pol(), [2.0, 0.0], [1.0], Observable.component(0, 2),
                      t_record=1.0, kind="inflection")


def test_generalized_alpha_stroboscopic_points_depart_from_the_shooting_orbit_at_order_two(chains):
    # the run carries a_N (alpha-weighted balance) into the next period; shooting restarts
    # each period with the consistent acceleration
    system, scheme = chains.nonlinear(), generalized_alpha(0.8)
    gaps = []
    for steps in (50, 100):
        orbit = shoot(StructuralShooting(system=system, steps_per_period=steps, scheme=scheme),
                      np.zeros(6), 1.3, 0.5)
        section = stroboscopic_section_mechanical(system, orbit.u[:3], orbit.u[3:], Omega=1.3,
                                                  n_periods=3, steps_per_period=steps, eps=0.5,
                                                  scheme=scheme)
        gaps.append(np.max(np.abs(section.states - orbit.u[:, None]), axis=0))
    assert max(gaps[0][1], gaps[1][1]) < 1e-13  # the first period is the shooting period
    assert np.log2(gaps[0][2] / gaps[1][2]) == pytest.approx(2.0, abs=0.15)
