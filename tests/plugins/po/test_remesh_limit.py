"""A mesh that cannot meet its tolerance within ntst_max ends the run with MX, unless the
number of intervals is fixed (ntst_min = ntst_max: AUTO's IAD at a fixed NTST)."""

import numpy as np
import pytest

from contcore import Settings, continuation
from contcore_po.collocation.mesh_adaptation import MeshAdaptation
from contcore_po import periodic_orbit

P = {"mu": 0.5, "omega": 2.0, "beta": 1.0, "lam": 1.0}


def test_unreachable_tolerance_ends_with_mx(sl_field, sl_samples):
    t, x = sl_samples(0.5, 2.0, 1.0)
    problem = periodic_orbit(sl_field, t, x, P, ntst=4, ncol=2,
                             adaptation=MeshAdaptation(tol=1e-14, ntst_min=2, ntst_max=4))
    br = continuation(problem, ("mu", "T"), bounds={"mu": (0.5, 1.0)},
                      settings=Settings(h0=0.05, hmax=0.1, directions=(1,)))
    assert br.status == "failed" and br.special_points[-1].kind == "MX"
    assert "mesh cannot be adapted" in br.message and "ntst_max = 4" in br.message


def test_fixed_ntst_redistributes_without_giving_up(sl_field, sl_samples):
    t, x = sl_samples(0.5, 2.0, 1.0)
    problem = periodic_orbit(sl_field, t, x, P, ntst=4, ncol=2,
                             adaptation=MeshAdaptation(tol=1e-14, ntst_min=4, ntst_max=4))
    br = continuation(problem, ("mu", "T"), bounds={"mu": (0.5, 1.0)},
                      settings=Settings(h0=0.05, hmax=0.1, directions=(1,)))
    assert br.status == "ok" and br.columns["mu"][-1] == pytest.approx(1.0)
    assert {len(np.asarray(sp_.metadata["coll.mesh"])) for sp_ in br.special_points} == {5}
