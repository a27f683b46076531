"""Executors: identical results whichever runs the jobs; clear errors for unpicklable jobs."""

import importlib.util
import math

import numpy as np
import pytest

from contcore.errors import ProblemSpecError
from contcore.plugin_manager import executors, get_plugin_manager
from contcore_dynamics import plugin
from contcore_dynamics.attractor_diagram import attractor_diagram
from contcore_dynamics.executors import (
    DaskExecutor,
    SerialExecutor,
    process_pool,
    run_batch,
)
from contcore_dynamics.observables import Observable
from contcore_dynamics.reference_systems import duffing
from contcore_model.vector_field import VectorField

HAVE_DASK = importlib.util.find_spec("distributed") is not None


def sweep(executor):
    return attractor_diagram(duffing(), [0.1, 1.0, 1.0, 1.0, 0.3], "Omega", [1.4, 1.7],
                             [[0.0, 0.0], [1.0, 0.0]], Observable.component(0, 2), n_transient=20,
                             n_record=2, max_step=0.5, rtol=1e-7, atol=1e-9, executor=executor)


def flat(diagram):
    return [(b.direction, s.value, tuple(s.points), tuple(s.final_state))
            for b in diagram.branches for s in b.samples]


@pytest.fixture(scope="module")
def serial_result():
    return flat(sweep(SerialExecutor()))


def test_process_pool_gives_the_serial_result(serial_result):
    with process_pool(2) as pool:
        assert flat(sweep(pool)) == serial_result


@pytest.mark.skipif(not HAVE_DASK, reason="dask.distributed is not installed (pip install contcore[dask])")
def test_dask_local_cluster_gives_the_serial_result(serial_result):
    with DaskExecutor(workers=2) as client:
        assert flat(sweep(client)) == serial_result


def test_results_come_back_in_job_order():
    with process_pool(2) as pool:
        assert run_batch(math.sqrt, [9.0, 1.0, 4.0], pool) == [3.0, 1.0, 2.0]


def test_field_built_from_a_closure_is_refused_with_a_clear_error():
    offset = 1.0
    field = VectorField(dim=1, parameters=("a",), f=lambda x, p: p[0] * x + offset)
    with process_pool(1) as pool, pytest.raises(ProblemSpecError, match="closures"):
        attractor_diagram(field, [-1.0], "a", [-1.0], [[1.0]], Observable.component(0, 1),
                          n_transient=1, n_record=1, executor=pool)


def test_serial_executor_carries_exceptions_in_the_future():
    future = SerialExecutor().submit(math.sqrt, -1.0)
    assert isinstance(future.exception(), ValueError)


def test_plugin_registers_the_three_executors():
    pm = get_plugin_manager(load_entry_points=False, plugins=[plugin])
    entries = executors(pm)
    assert set(entries) == {"serial", "process", "dask"}
    with entries["process"].make(1) as pool:
        assert pool.submit(abs, -2).result() == 2
    assert np.isclose(entries["serial"].make(1).submit(math.sqrt, 4.0).result(), 2.0)
