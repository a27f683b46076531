"""Fixed-period runs and the Tinf event against the Stuart-Landau closed form.

The Stuart-Landau period is ``T = 2 pi / (omega - beta mu)``: a run at fixed ``T`` with
``(mu, beta)`` free must follow ``beta mu = omega - 2 pi / T``, and a run in ``beta`` at fixed
``mu`` must report ``Tinf`` where ``T`` crosses the threshold ``T*``, i.e. at
``beta* = (omega - 2 pi / T*) / mu``.
"""

import numpy as np
import pytest

from contcore.atlas import continuation
from contcore.settings import Settings
from contcore.study import Study
from contcore_po.collocation import MeshAdaptation
from contcore_po import periodic_orbit, periodic_orbit_at

P = {"mu": 0.5, "omega": 2.0, "beta": 1.0, "lam": 0.5}


def test_fixed_period_run_frees_two_system_parameters(sl_field, sl_samples):
    t, x = sl_samples(0.5, 2.0, 1.0)
    problem = periodic_orbit(sl_field, t, x, P, ntst=20)
    br = continuation(problem, active=("beta", "mu"), bounds={"beta": (0.5, 2.0)},
                      settings=Settings(h0=0.05, hmax=0.2))
    assert br.status == "ok" and br.columns["beta"].max() == pytest.approx(2.0)
    assert np.max(np.abs(br.columns["T"] - 2 * np.pi / 1.5)) < 1e-12  # fixed
    assert np.max(np.abs(br.columns["beta"] * br.columns["mu"] - 0.5)) < 1e-9


def test_tinf_where_the_period_crosses_the_threshold(sl_field, sl_samples):
    t, x = sl_samples(0.5, 2.0, 1.0)
    threshold = 50.0
    problem = periodic_orbit(sl_field, t, x, P, ntst=20, period_threshold=threshold)
    br = continuation(problem, active=("beta", "T"), bounds={"beta": (1.0, 3.9)},
                      settings=Settings(h0=0.05, hmax=2.0, directions=(1,)))
    tinf = br.special("Tinf")
    assert len(tinf) == 1
    assert abs(tinf[0].params["beta"] - (2.0 - 2 * np.pi / threshold) / 0.5) < 1e-8
    assert abs(tinf[0].params["T"] - threshold) < 1e-6


def test_resume_from_an_adapted_point_rebuilds_the_problem(sl_field, sl_samples, tmp_path):
    t, x = sl_samples(0.5, 2.0, 1.0)
    problem = periodic_orbit(sl_field, t, x, P, ntst=8, ncol=3,
                             adaptation=MeshAdaptation(tol=1e-9, ntst_min=4, ntst_max=100))
    study = Study(tmp_path / "study")
    first = study.run("first", problem, active=("mu", "T"), bounds={"mu": (0.5, 1.0)}, uz={"mu": (0.8,)},
                      settings=Settings(h0=0.05, hmax=0.2, directions=(1,)))
    uz = first.special("UZ")[0]
    assert uz.u.size != problem.dim  # the mesh was adapted
    rebuilt = periodic_orbit_at(sl_field, uz)
    assert np.array_equal(rebuilt.u0, uz.u) and np.max(np.abs(rebuilt.residual(rebuilt.u0))) < 1e-9
    resumed = study.resume("first", uz.label, problem=lambda point: periodic_orbit_at(sl_field, point),
                           bounds={"mu": (0.5, 1.2)})
    assert resumed.status == "ok" and resumed.columns["mu"][-1] == pytest.approx(1.2)
    assert np.max(np.abs(resumed.columns["T"] - 2 * np.pi / (2.0 - resumed.columns["mu"]))) < 1e-8
    assert study.graph.has_edge("first", resumed.name)
