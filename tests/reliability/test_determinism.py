"""Determinism: a run repeated gives a bit-identical branch; a sweep gives bit-identical
results whichever executor and however many workers run it."""

import numpy as np
import pytest

from contcore import Settings, Study
from contcore.atlas import continuation
from contcore_dynamics import SerialExecutor, dask_executor, process_pool, run_batch
from contcore_ep import equilibrium_problem

from tests.reliability.models import duffing_final_state, fold_problem, hopf_cycles, two_dof_rom


def _rom_equilibria():
    rom = two_dof_rom()
    x0 = rom.initial_fixed_point(0.95)
    return equilibrium_problem(rom.cartesian, x0, [0.95, rom.eps], name="rom-ep")


RUNS = {
    "fold": lambda: continuation(fold_problem(), ("p",), bounds={"p": (0.01, 2.0)}, uz={"p": [0.5]},
                                 settings=Settings(h0=0.1, hmax=0.2)),
    "hopf-cycles": lambda: continuation(hopf_cycles(), ("mu", "T"), bounds={"mu": (0.01, 0.3)},
                                        uz={"mu": [0.1, 0.2]}, settings=Settings(h0=0.05, hmax=0.1)),
    "two-dof-rom": lambda: continuation(_rom_equilibria(), ("Omega",), bounds={"Omega": (0.95, 1.0)},
                                        settings=Settings(h0=1e-2, hmax=5e-2, directions=(1,))),
}


def _assert_identical(a, b):
    assert (a.status, a.message, a.labels) == (b.status, b.message, b.labels)
    assert sorted(a.columns) == sorted(b.columns)
    for name in a.columns:
        np.testing.assert_array_equal(a.columns[name], b.columns[name], err_msg=name, strict=True)
    assert len(a.solutions) == len(b.solutions)
    for x, y in zip(a.solutions, b.solutions):
        np.testing.assert_array_equal(x, y, strict=True)
    for s, t in zip(a.special_points, b.special_points):
        assert (s.kind, s.index, s.params) == (t.kind, t.index, t.params)
        np.testing.assert_array_equal(s.u, t.u, strict=True)
        np.testing.assert_array_equal(s.tangent, t.tangent, strict=True)


@pytest.mark.parametrize("run", sorted(RUNS))
def test_a_repeated_run_is_bit_identical(run):
    first, second = RUNS[run](), RUNS[run]()
    assert first.n_points > 5
    _assert_identical(first, second)


def test_the_repeated_rom_run_contains_its_fold():
    # from Omega = 0.95 the ROM response folds at SN1 = 0.958009 (the ROM FRC-PO fold of the SSM validation) and returns to
    # the bound, so the bit-identical comparison above includes a located event
    branch = RUNS["two-dof-rom"]()
    assert [s.kind for s in branch.special_points] == ["EP", "SN", "EP"]
    assert branch.special("SN")[0].params["Omega"] == pytest.approx(0.958009, abs=1e-6)


def test_a_saved_run_reloads_bit_identical(tmp_path):
    branch = Study(tmp_path / "s").run("c", hopf_cycles(), ("mu", "T"), bounds={"mu": (0.01, 0.3)},
                                       uz={"mu": [0.1, 0.2]}, settings=Settings(h0=0.05, hmax=0.1))
    _assert_identical(branch, Study(tmp_path / "s").load("c"))


OMEGAS = np.linspace(0.8, 1.6, 6)


@pytest.fixture(scope="module")
def serial_sweep():
    return run_batch(duffing_final_state, OMEGAS, SerialExecutor())


@pytest.mark.parametrize("workers", [1, 3])
def test_process_pool_sweep_is_bit_identical_to_serial(serial_sweep, workers):
    with process_pool(workers) as pool:
        results = run_batch(duffing_final_state, OMEGAS, pool)
    for a, b in zip(results, serial_sweep):
        np.testing.assert_array_equal(a, b, strict=True)


def test_dask_sweep_with_one_worker_is_bit_identical_to_serial(serial_sweep):
    pytest.importorskip("distributed")
    with dask_executor(1) as client:
        results = run_batch(duffing_final_state, OMEGAS, client)
    for a, b in zip(results, serial_sweep):
        np.testing.assert_array_equal(a, b, strict=True)
