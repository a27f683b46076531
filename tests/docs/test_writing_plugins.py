"""Every code block of docs/writing_plugins.md, run in order the way a reader would.

In one empty folder: ``# file: NAME`` python blocks are written as modules there,
``pyproject.toml`` blocks install them (a ``*.dist-info`` with their entry points, what
``pip install`` writes, on ``sys.path``), the other python blocks are executed in one
namespace and each line of a ``sh`` block is a ``contcore`` command, run by the command
line's ``main``.  The tests then check what the page claims about the results.
"""

from __future__ import annotations

import contextlib
import io
import re
import shlex
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import contcore
from contcore import Study
from contcore.cli import main
from contcore.plugin_manager import get_plugin_manager, problems, recipes

DOC = Path(__file__).resolve().parents[2] / "docs" / "writing_plugins.md"
BLOCK = re.compile(r"^```(\w+)\n(.*?)^```", flags=re.S | re.M)
TEN = {"frc-po", "frc-qo", "pd-curves", "sn-curves", "cascade", "tinf", "isolas", "attractors", "frc-po-full",
       "validate"}


def code_blocks(text: str) -> list:
    """``[(language, text)]`` of the fenced blocks, in order."""
    return BLOCK.findall(text)


def install(folder: Path, toml: str, number: int) -> None:
    """The entry points of a ``[project.entry-points.contcore]`` block as an installed distribution."""
    assert toml.startswith("[project.entry-points.contcore]\n"), toml
    points = re.findall(r'^([\w-]+) = "([\w.]+)"$', toml, flags=re.M)
    assert points, toml
    info = folder / f"contcore_doc_{number}-0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: contcore-doc-{number}\nVersion: 0\n")
    (info / "entry_points.txt").write_text("[contcore]\n" + "".join(f"{n} = {m}\n" for n, m in points))


def command(line: str) -> str:
    """Run one ``contcore ...`` line through the command line's ``main``; its printed output."""
    argv = shlex.split(line)
    assert argv[0] == "contcore", line
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv[1:])
    assert rc == 0, f"{line}: exit status {rc}\n{err.getvalue()}"
    return out.getvalue()


@pytest.fixture(scope="module")
def doc(tmp_path_factory):
    folder = tmp_path_factory.mktemp("writing_plugins")
    patch = pytest.MonkeyPatch()
    patch.syspath_prepend(str(folder))
    patch.chdir(folder)
    namespace, printed, modules, counts = {}, {}, [], {}
    try:
        for k, (language, text) in enumerate(code_blocks(DOC.read_text())):
            counts[language] = counts.get(language, 0) + 1
            named = re.match(r"# file: (\S+)\n", text)
            if language == "python" and named:
                (folder / named.group(1)).write_text(text)
                modules.append(named.group(1).removesuffix(".py"))
            elif language == "python":
                exec(compile(text, f"{DOC.name}, block {k}", "exec"), namespace)
            elif language == "toml":
                install(folder, text, k)
            elif language == "sh":
                for line in filter(str.strip, text.splitlines()):
                    printed[line] = command(line)
            else:
                raise AssertionError(f"block {k} of {DOC.name} is `{language}`, which this test does not run")
        yield SimpleNamespace(folder=folder, namespace=namespace, printed=printed, counts=counts,
                              module=sys.modules["contcore_cubic"], absorber=sys.modules["contcore_absorber"])
    finally:
        patch.undo()
        for name in modules:
            sys.modules.pop(name, None)


def test_every_block_of_the_page_ran(doc):
    # three modules, the use of one, three installs, the commands and three restart snippets
    assert doc.counts == {"python": 7, "toml": 3, "sh": 1}


def test_the_problem_is_registered_with_its_defaults(doc):
    pm = contcore.get_plugin_manager(load_entry_points=False, plugins=[doc.module])
    entry = problems(pm)["duffing"]
    assert entry.outputs == ("x",) and entry.parameters["gamma"] == 0.4
    assert entry.build().n == 1


def test_bad_parameter_names_the_argument(doc):
    with pytest.raises(contcore.ProblemSpecError, match="zeta"):
        doc.module.duffing(zeta=0.0)


def test_peak_amplitude_matches_first_order_averaging(doc):
    # averaging of x'' + 2 zeta x' + x + gamma x^3 = eps F cos: the peak response is
    # a = eps F / (2 zeta) = 0.5 at Omega = 1 + 3 gamma a^2 / 8 = 1.0375 (error O(a^2 gamma))
    branch = Study(doc.folder / "duffing-study").load("frc_level")
    k = int(np.argmax(branch.columns["amp.x"]))
    assert branch.columns["amp.x"][k] == pytest.approx(0.5, rel=0.03)
    assert branch.columns["Omega"][k] == pytest.approx(1.0 + 3 * 0.4 * 0.25 / 8, abs=3e-3)
    assert len(branch.special("SN")) == 2  # the hardening fold pair


def test_level_crossings_are_labelled_where_the_modal_amplitude_crosses(doc):
    branch = Study(doc.folder / "duffing-study").load("frc_level")
    labelled = {p.index for p in branch.special_points}
    radius = np.array([np.hypot(u[0], u[1]) for k, u in enumerate(branch.solutions) if k not in labelled])
    crossings = int(np.sum(np.diff(np.sign(radius - 0.3)) != 0))  # recounted on the plain points
    uz = branch.special("UZ")
    assert len(uz) == crossings >= 2
    for point in uz:
        assert np.hypot(point.u[0], point.u[1]) == pytest.approx(0.3, abs=1e-7)


def test_the_resumed_level_run_keeps_its_test_and_finds_the_next_crossing(doc):
    study = Study(doc.folder / "duffing-study")
    branch, resumed = study.load("frc_level"), study.load("frc_level-from2")
    assert [s["name"] for s in study.manifest("frc_level-from2")["rebuild"]] == ["ep.equilibrium", "cubic.level"]
    after = next(p for p in branch.special_points if p.index > branch.point(2).index)
    again = next(p for p in resumed.special_points if p.index > 0)  # past its start, not labelled again
    assert again.kind == after.kind and again.params["Omega"] == pytest.approx(after.params["Omega"], abs=1e-7)


def test_contcore_list_shows_the_ten_recipes_of_the_new_problem(doc):
    listed = set(re.findall(r"^  absorber (\S+)", doc.printed["contcore list"], flags=re.M))
    assert listed == TEN


def test_the_labels_the_page_names_are_those_of_the_run(doc):
    branch = Study(doc.folder / "absorber-study").load("frc_po")
    assert [p.kind for p in branch.special_points] == ["EP", "SN", "SN", "HB", "HB", "SN", "SN", "EP"]
    named = {2: 0.9656, 3: 0.9433, 4: 0.9920, 5: 1.0064}
    assert {k: round(branch.point(k).params["Omega"], 4) for k in named} == named


def test_the_cli_resume_of_a_middle_label_has_the_columns_and_next_special_point(doc):
    study = Study(doc.folder / "absorber-study")
    branch, resumed = study.load("frc_po"), study.load("frc_po-from2")
    assert set(resumed.columns) == set(branch.columns) and {"amp.x1", "amp.x2"} <= set(resumed.columns)
    assert study.manifest("frc_po-from2")["rebuild"] == study.manifest("frc_po")["rebuild"]
    again = next(p for p in resumed.special_points if p.index > 0)
    assert again.kind == "SN" and again.params["Omega"] == pytest.approx(branch.point(3).params["Omega"], abs=1e-7)
    assert again.columns["amp.x1"] == pytest.approx(branch.point(3).columns["amp.x1"], rel=1e-6)


def test_the_cli_continue_starts_the_cycles_with_its_switch_options(doc):
    study = Study(doc.folder / "absorber-study")
    hb, cycles = study.load("frc_po").point(4), study.load("frc_po-hb4")
    assert cycles.active == ("Omega", "T") and cycles.parent == ("frc_po", 4)
    meta = cycles.point(1).metadata
    ntst, ncol, dim = len(meta["coll.mesh"]) - 1, int(meta["coll.ncol"]), 4
    assert ntst == 12
    x = np.asarray(cycles.solutions[0][: (ntst * ncol + 1) * dim]).reshape(-1, dim)
    # near the Hopf point the first cycle's size is the amplitude asked for, to the corrector's O(1) factor
    assert np.max(np.linalg.norm(x - hb.u[:dim], axis=1)) == pytest.approx(2e-3, rel=0.25)


def test_the_restart_idiom_leaves_the_hopf_point_three_ways(doc):
    from contcore_ssm import reduce

    ns = doc.namespace
    hb = Study(doc.folder / "absorber-study").load("frc_po").point(4)
    cycles, hopf, same = ns["cycles"], ns["hopf"], ns["same"]
    rom = reduce(doc.absorber.absorber(), master=(0, 1), order=3, resonance=(1, 2), gauge="ssmtool")
    # the first cycle's period is that of the critical pair at the HB point, 2 pi / Im(lambda)
    lam = np.linalg.eigvals(rom.cartesian.jacobian_x(hb.u[:4], hb.u[4:]))
    omega = np.max(np.abs(lam[np.argsort(np.abs(lam.real))[:2]].imag))
    assert cycles.parent == ("frc_po", 4) and cycles.columns["T"][0] == pytest.approx(2 * np.pi / omega, rel=1e-2)
    # on the Hopf curve eps moves and every point has a pair of eigenvalues on the imaginary axis
    assert hopf.active == ("Omega", "eps") and np.ptp(hopf.columns["eps"]) > 1e-4
    for k in range(0, hopf.n_points, max(1, hopf.n_points // 5)):
        p = [hopf.columns["Omega"][k], hopf.columns["eps"][k]]
        lam = np.linalg.eigvals(rom.cartesian.jacobian_x(hopf.solutions[k][:4], p))
        assert np.min(np.abs(lam.real)) < 1e-7 * np.max(np.abs(lam))
    assert same.parent == ("frc_po", 2) and same.columns["Omega"][0] == pytest.approx(0.9656, abs=1e-4)


def test_the_own_branch_switch_follows_the_level_in_omega_and_eps(doc):
    from contcore_ssm import reduce

    curve = doc.namespace["curve"]
    rom = reduce(doc.module.duffing(), master=(0,), order=3, resonance=(1,))
    assert curve.active == ("Omega", "eps") and curve.n_points > 10 and np.ptp(curve.columns["eps"]) > 1e-4
    for u in curve.solutions:
        # every point is a fixed point of the reduced model, at the level 0.3
        assert np.hypot(u[0], u[1]) == pytest.approx(0.3, abs=1e-9)
        assert np.max(np.abs(rom.cartesian.rhs(u[:2], u[2:]))) < 1e-9
