"""A linear-solver failure in Hill's method ends the run as failed, its points kept (issue 19)."""

import types

import attrs
import pytest
import scipy.sparse.linalg as spla

import contcore_hb.hill as hill
import contcore_hb.linearisation as linearisation
from contcore import Settings, Study
from contcore_hb import frc_po_hb
from contcore_oscillators.two_dof import two_dof


@pytest.mark.slow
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
    settings = Settings(h0=0.01, hmin=0.01, hmax=0.01, max_steps=2)
    runs = frc_po_hb(study, two_dof(), (1.085, 1.1), harmonics=2, n_eigs=4, solver="matrix-free",
                     settings=attrs.evolve(settings), ends=("hi", "lo"))
    failed, other = (study.load(r) for r in runs)
    assert failed.status == "failed" and "GMRES" in failed.message
    assert failed.n_points == 2
    assert failed.special_points[-1].kind == "MX"
    assert failed.special_points[-1].params["Omega"] == seen[1]
    assert other.status == "stopped" and other.n_points == 3


def test_an_arnoldi_failure_in_hill_ends_the_run_failed_with_its_points_and_an_mx_label(tmp_path, monkeypatch):
    """The factorised solver's shift-invert Arnoldi is made not to converge at the third orbit."""
    armed = {"now": False}

    def eigs(*args, **kwargs):
        if armed["now"]:
            armed["now"] = False
            raise spla.ArpackNoConvergence("injected", [], [])
        return spla.eigs(*args, **kwargs)

    monkeypatch.setattr(hill, "spla", types.SimpleNamespace(
        LinearOperator=spla.LinearOperator, eigs=eigs, splu=spla.splu, ArpackNoConvergence=spla.ArpackNoConvergence))
    seen = []

    def progress(run, point):
        seen.append(point.params["Omega"])
        armed["now"] = len(seen) == 2

    study = Study(tmp_path / "s", progress=progress)
    runs = frc_po_hb(study, two_dof(), (1.085, 1.1), harmonics=2, n_eigs=4, solver="factorised",
                     settings=Settings(h0=0.01, hmin=0.01, hmax=0.01, max_steps=2), ends=("hi", "lo"))
    failed, other = (study.load(r) for r in runs)
    assert failed.status == "failed" and "Arnoldi" in failed.message
    assert failed.n_points == 2 and failed.special_points[-1].kind == "MX"
    assert failed.special_points[-1].params["Omega"] == seen[1]
    assert other.status == "stopped" and other.n_points == 3
