"""The recipes registered for a problem and their settings."""

import numpy as np
import pytest

from contcore import Study
from contcore.errors import ProblemSpecError
from contcore_oscillators.two_dof import two_dof
from contcore_model import ProblemDefaults
from contcore_recipes.registry import RECIPE_OPTIONS, recipe_entries, recipe_option

NAMES = ("frc-po", "frc-qo", "pd-curves", "sn-curves", "cascade", "tinf", "isolas", "attractors",
         "frc-po-full", "validate")


@pytest.fixture(scope="module")
def entries():
    defaults = ProblemDefaults(problem="two-dof", build=two_dof, parameters={"eps": 0.01},
                               outputs=("x1", "x2"))
    return {e.name: e for e in recipe_entries(defaults)}


def test_all_paper_recipes_are_registered(entries):
    assert tuple(entries) == NAMES
    assert set(RECIPE_OPTIONS) >= set(NAMES) - {"frc-po", "frc-qo"}


def test_recipe_option_of_another_recipe_is_refused(entries, tmp_path):
    with pytest.raises(ProblemSpecError, match="depth"):
        entries["frc-po-full"].run(Study(tmp_path), depth=3)


def test_bad_option_value_is_named():
    with pytest.raises(ProblemSpecError, match="`depth`"):
        recipe_option({"depth": "two"}, "depth", 2, int)


@pytest.mark.slow
def test_full_system_recipe_runs_through_the_entry(entries, tmp_path):
    study = Study(tmp_path, save_every=1000)
    runs = entries["frc-po-full"].run(study, Omega=(1.02, 1.1), ntst=20)
    assert runs == ["frc_po_full.up", "frc_po_full.down"]
    down = study.load("frc_po_full.down")
    assert {p.kind for p in down.special_points} >= {"SN"}  # the right fold near 1.0378 / 1.0782


def test_full_system_recipe_uses_the_problems_own_method(tmp_path):
    calls = []

    def shooting(study, system, omega_range, *, source, max_steps):
        calls.append((system.name, omega_range, source.as_json()))
        return ["by_shooting"]

    defaults = ProblemDefaults(problem="two-dof", build=two_dof, parameters={"eps": 0.01},
                               outputs=("x1", "x2"), full_frc=shooting)
    entry = {e.name: e for e in recipe_entries(defaults)}["frc-po-full"]
    assert entry.run(Study(tmp_path), Omega=(1.0, 1.1)) == ["by_shooting"]
    # with the source of the system, so that the problem's runs can be rebuilt at a label
    assert calls == [(two_dof().name, (1.0, 1.1), {"name": "recipes.full-system",
                                                    "kwargs": {"problem": "two-dof", "parameters": {"eps": 0.01}}})]


@pytest.mark.parametrize(("settings", "harmonics"), [({}, None), ({"harmonics": "5"}, 5)])
def test_harmonic_balance_recipe_uses_the_problems_own_setting(tmp_path, settings, harmonics):
    calls = []

    def balance(study, system, omega_range, *, source, harmonics, max_steps):
        calls.append((omega_range, harmonics, max_steps, source.as_json()["name"]))
        return ["by_balance"]

    defaults = ProblemDefaults(problem="two-dof", build=two_dof, parameters={"eps": 0.01},
                               outputs=("x1", "x2"), full_hb=balance)
    entry = {e.name: e for e in recipe_entries(defaults)}["frc-po-full"]
    assert entry.run(Study(tmp_path), Omega=(1.0, 1.1), method="hb", **settings) == ["by_balance"]
    # the problem's own H unless the user gives one
    assert calls == [((1.0, 1.1), harmonics, None, "recipes.full-system")]


class _Reduced(Exception):
    """Raised by the spy once ``reduce`` was called (nothing after it matters here)."""


@pytest.mark.parametrize(("settings", "gauge"), [({}, "ssmtool"), ({"gauge": "normal-form"}, "normal-form")])
def test_recipes_reduce_in_the_papers_gauge_unless_told(entries, tmp_path, monkeypatch, settings, gauge):
    import contcore_recipes.registry as registry

    real = registry.reduce

    def spy(*args, **kwargs):
        rom = real(*args, **kwargs)
        raise _Reduced(rom.ssm.gauge)

    monkeypatch.setattr(registry, "reduce", spy)
    for name in ("frc-po", "frc-qo", "pd-curves", "sn-curves", "tinf"):
        with pytest.raises(_Reduced, match=f"^{gauge}$"):
            entries[name].run(Study(tmp_path / name), **settings)


def test_unknown_gauge_setting_is_refused(entries, tmp_path):
    with pytest.raises(ProblemSpecError, match="gauge"):
        entries["frc-po"].run(Study(tmp_path), gauge="minimum")


def test_forcing_order_setting_reaches_the_reduced_model(entries, tmp_path):
    # the near fold of the FRC-PO at eps = 0.01: full system 0.957465 (forced collocation),
    # O(5) ROM 0.957942 at leading order and 0.957481 with the eps q^2 terms
    study = Study(tmp_path, save_every=1000)
    entries["frc-po"].run(study, order=5, forcing_order=2, Omega=(0.94, 0.97))
    folds = [p.params["Omega"] for p in study.load("frc_po").special("SN")]
    assert len(folds) == 1 and folds[0] == pytest.approx(0.957465, abs=5e-5)


def test_forcing_order_above_the_ssm_order_is_refused_before_any_work(entries, tmp_path):
    study = Study(tmp_path)
    with pytest.raises(ProblemSpecError, match="forcing_order"):
        entries["frc-po"].run(study, order=3, forcing_order=3)
    assert not study.runs


def test_full_system_recipe_by_harmonic_balance_matches_collocation(entries, tmp_path):
    """``method=hb``: the right fold pair of the two-dof FRC, as collocation finds it (to 1e-7)."""
    study = Study(tmp_path, save_every=1000)
    hb_runs = entries["frc-po-full"].run(study, Omega=(1.02, 1.1), method="hb", harmonics="7")
    assert hb_runs == ["frc_po_hb.up", "frc_po_hb.down"]
    coll_runs = entries["frc-po-full"].run(study, Omega=(1.02, 1.1), ntst=30)
    folds = {r: sorted(p.params["Omega"] for p in study.load(r).special("SN")) for r in hb_runs + coll_runs}
    assert len(folds["frc_po_hb.down"]) == 2 == len(folds["frc_po_full.down"])
    assert np.allclose(folds["frc_po_hb.down"], folds["frc_po_full.down"], rtol=1e-7, atol=0)


def test_unknown_full_system_method_is_named(entries, tmp_path):
    with pytest.raises(ProblemSpecError, match="`method`"):
        entries["frc-po-full"].run(Study(tmp_path), Omega=(1.02, 1.1), method="magic")


@pytest.mark.slow
def test_a_uz_at_an_amplitude_from_the_command_line_is_located_and_resumed(tmp_path):
    """``--set uz=amp.x1:0.3 --set stop=Omega:1.05``: a UZ wherever the recorded amplitude crosses
    0.3 between two stored points, the run ends at Omega = 1.05, and ``contcore resume`` keeps both."""
    from contcore.cli import main

    folder = tmp_path / "study"
    assert main(["run", "two-dof", "frc-po", "--set", "uz=amp.x1:0.3", "--set", "stop=Omega:1.05",
                 "--out", str(folder)]) == 0
    study = Study(folder)
    branch = study.load("frc_po")
    amp, omega = branch.column("amp.x1"), branch.column("Omega")
    uz = branch.special("UZ")
    located = {p.index for p in branch.special_points}
    steps = np.array([k for k in range(branch.n_points) if k not in located])  # the points of the steps
    crossings = np.flatnonzero(np.diff(np.sign(amp[steps] - 0.3)) != 0)
    assert len(uz) == len(crossings) == 3
    for point, k in zip(uz, crossings):
        assert amp[point.index] == pytest.approx(0.3, abs=1e-7)
        assert steps[k] < point.index < steps[k + 1]  # located between the two points across the crossing
        assert min(omega[steps[k]], omega[steps[k + 1]]) <= point.params["Omega"] <= max(omega[steps[k]],
                                                                                      omega[steps[k + 1]])
    assert branch.special_points[-1].params["Omega"] == pytest.approx(1.05, abs=1e-9)
    # from the second SN (the far left fold): the two UZ after it and the stop are found again
    start = branch.special("SN")[1]
    assert main(["resume", f"{folder}/frc_po", "--label", str(start.label), "--name", "again"]) == 0
    again = Study(folder).load("again")
    assert [p.params["Omega"] for p in again.special("UZ")] == pytest.approx(
        [p.params["Omega"] for p in uz if p.index > start.index], abs=1e-7)
    assert again.special_points[-1].params["Omega"] == pytest.approx(1.05, abs=1e-9)


@pytest.mark.slow
def test_harmonic_balance_runs_resume_from_the_command_line(tmp_path):
    """``method=hb`` runs carry ``hb.orbit`` with the model's source: ``contcore resume`` from the NS
    rebuilds the same problem (specs, columns) and continues to the window's end."""
    from contcore.cli import main

    folder = tmp_path / "study"
    assert main(["run", "two-dof", "frc-po-full", "--set", "method=hb", "--set", "harmonics=3",
                 "--set", "Omega=1.0:1.06", "--out", str(folder)]) == 0
    study = Study(folder)
    original = study.load("frc_po_hb.up")
    ns = original.special("NS")[0]
    assert main(["resume", f"{folder}/frc_po_hb.up", "--label", str(ns.label), "--name", "again"]) == 0
    again = Study(folder).load("again")
    assert study.manifest("again")["rebuild"] == study.manifest("frc_po_hb.up")["rebuild"]
    assert study.manifest("again")["rebuild"][0]["name"] == "hb.orbit"
    assert set(again.columns) == set(original.columns)
    assert again.special_points[-1].params["Omega"] == pytest.approx(1.06, abs=1e-9)
    # the resumed run passes through the original's points beyond the NS
    assert again.column("amp.x1")[-1] == pytest.approx(original.column("amp.x1")[-1], rel=1e-6)


def test_an_analysis_starts_from_its_own_defaults_where_the_problem_declares_them(tmp_path):
    """``per_analysis`` (two-dof tinf at the paper's eps = 0.03, Sect. 3.3): the recipe's help
    shows them, its run gets them unless set, and the other recipes keep the problem's."""
    seen = {}

    def build(**params):
        seen.update(params)
        raise ProblemSpecError("stop here")  # the ROM is not needed: only what the run receives

    defaults = ProblemDefaults(problem="two-dof", build=build, parameters={"eps": 0.01}, outputs=("x1", "x2"),
                               per_analysis={"tinf": {"parameters": {"eps": 0.03}, "omega_range": (0.8, 1.3)}})
    entries = {e.name: e for e in recipe_entries(defaults)}
    assert "eps = 0.03" in entries["tinf"].help and "default 0.8:1.3" in entries["tinf"].help
    assert "eps = 0.01" in entries["frc-qo"].help and "default 0.7:1.1" in entries["frc-qo"].help
    with pytest.raises(ProblemSpecError, match="stop here"):
        entries["tinf"].run(Study(tmp_path / "a"))
    assert seen == {"eps": 0.03}
    with pytest.raises(ProblemSpecError, match="stop here"):
        entries["tinf"].run(Study(tmp_path / "b"), eps="0.025")
    assert seen == {"eps": 0.025}
    seen.clear()
    with pytest.raises(ProblemSpecError, match="stop here"):
        entries["frc-qo"].run(Study(tmp_path / "c"))
    assert seen == {}
