"""A linear-solver failure in Hill's method ends the run as failed, its points kept (issue 19)."""

import types

import attrs
import scipy.sparse.linalg as spla

import contcore_hb.linearisation as linearisation
from contcore import Settings, Study
from contcore_hb import frc_po_hb
from contcore_oscillators.two_dof import two_dof


def test_a_gmres_failure_in_hill_ends_the_run_failed_with_its_points_and_an_mx_label(tmp_path, monkeypatch):
    """The second step's Hill GMRES is made to fail once: that run is failed (MX at its last point,
    every accepted point stored), and the run from the other end still runs."""
    armed = {"now": False}

    def gmres(*args, **kwargs):
        x, info = spla.gmres(*args, **kwargs)
        if armed["now"]:
            armed["now"] = False
            return x, 1
        return x, info

    monkeypatch.setattr(linearisation, "spla", types.SimpleNamespace(LinearOperator=spla.LinearOperator, gmres=gmres,
                                                                     splu=spla.splu))
    seen = []

    def progress(run, point):
        seen.append(point.params["Omega"])
        armed["now"] = run.name.endswith(".down") and len(seen) == 2

    study = Study(tmp_path / "s", progress=progress)
    settings = Settings(h0=0.01, hmin=0.01, hmax=0.01, max_steps=3)
    runs = frc_po_hb(study, two_dof(), (1.085, 1.1), harmonics=3, n_eigs=6, solver="matrix-free",
                     settings=attrs.evolve(settings), ends=("hi", "lo"))
    failed, other = (study.load(r) for r in runs)
    assert failed.status == "failed" and "GMRES" in failed.message
    assert failed.n_points == 2
    assert failed.special_points[-1].kind == "MX"
    assert failed.special_points[-1].params["Omega"] == seen[1]
    assert other.status == "ok" and other.column("Omega")[-1] == 1.1  # the window bound
