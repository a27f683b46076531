"""Harmonic balance of a forced first-order VectorField: the mechanical balance, and collocation."""

import numpy as np
import pytest

from contcore import Settings, Study
from contcore.atlas import continuation
from contcore.errors import ProblemSpecError
from contcore_hb.first_order import first_order_orbit
from contcore_hb.orbit import harmonic_balance_orbit
from contcore_oscillators.two_dof import two_dof
from contcore_recipes.full_system import frc_po_full


def test_first_order_balance_of_a_mechanical_system_is_its_mechanical_balance():
    """Two-dof at Omega = 1.05, H = 5: the same orbit (v = Omega D x) and the same Floquet multipliers."""
    system = two_dof()
    field = system.first_order_field()
    settings = Settings(max_steps=1, directions=(1,))
    mech = continuation(harmonic_balance_orbit(system, 1.05, harmonics=5), ("Omega",), settings=settings)
    first = continuation(first_order_orbit(field, [1.05, system.eps], harmonics=5), ("Omega",), settings=settings)
    n, m = system.n, 11
    X = np.asarray(mech.solutions[0][: m * n]).reshape(m, n)
    Z = np.asarray(first.solutions[0][: m * 2 * n]).reshape(m, 2 * n)
    D = np.zeros((m, m))
    k = np.arange(1, 6)
    D[2 * k - 1, 2 * k], D[2 * k, 2 * k - 1] = k, -k
    assert np.allclose(Z[:, :n], X, atol=1e-12, rtol=0)
    assert np.allclose(Z[:, n:], 1.05 * D @ X, atol=1e-12, rtol=0)
    mu_mech, mu_first = mech.column("multipliers")[0], first.column("multipliers")[0]
    assert mu_first.size == mu_mech.size == 2 * n
    assert np.max(np.min(np.abs(mu_first[:, None] - mu_mech[None, :]), axis=1)) < 1e-10
    assert first.column("hill.residual")[0] < 1e-12


def test_an_autonomous_field_is_refused():
    field = two_dof().first_order_field()
    import attrs
    with pytest.raises(ProblemSpecError, match="forced field"):
        first_order_orbit(attrs.evolve(field, autonomous=False, period_parameter=None), [1.0, 0.01])


@pytest.mark.slow
def test_first_order_folds_agree_with_collocation_to_1e_7(tmp_path):
    """Two-dof FRC from 1.1 down to 1.02 by first-order HB (H = 7): both SN within 1e-7 of collocation (ntst 30)."""
    system = two_dof()
    study = Study(tmp_path, save_every=1000)
    problem = first_order_orbit(system.first_order_field(), [1.1, system.eps], harmonics=7)
    hb = study.run("hb", problem, ("Omega",), bounds={"Omega": (1.02, 1.1)},
                   settings=Settings(h0=1e-2, hmin=1e-9, hmax=0.5, max_steps=3000, directions=(-1,)))
    coll = study.load(frc_po_full(study, system, (1.02, 1.1), ntst=30, ends=("hi",))[0])
    folds = [np.sort([p.params["Omega"] for p in b.special("SN")]) for b in (hb, coll)]
    assert folds[0].size == folds[1].size == 2
    assert np.allclose(folds[0], folds[1], rtol=1e-7, atol=0)
