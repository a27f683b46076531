"""The pluggable pieces of the kernel: a minimal conforming corrector, adapter and executor plug
in; a non-conforming one is refused with a named error (contcore.corrector, contcore.adapter,
contcore.executor)."""

from concurrent.futures import Future

import numpy as np
import pytest

from contcore import PluginError, ProblemBuilder, ProblemSpecError, Settings, continuation, hookimpl
from contcore.executor import make_executor
from contcore.newton import NewtonResult
from contcore.plugin_manager import get_plugin_manager
from contcore.registry import ExecutorEntry


def _fold_problem(adapter=None):
    """``p - x^2 = 0``: a fold at p = 0 (the SN test is the tangent's p component)."""
    b = ProblemBuilder("fold")
    ix = b.add_unknowns("x", [1.0])
    ip = b.add_unknowns("p", [1.0])
    b.add_zero("f", lambda v, d: [v[1] - v[0] ** 2], np.r_[ix, ip], dim=1)
    b.add_parameters(["p"], ip)
    if adapter is not None:
        b.add_adapter(adapter, every=2)
    return b.build()


class DenseNewton:
    """A minimal corrector of the checklist: Newton with a dense solve of the bordered matrix."""

    def __init__(self):
        self.calls = 0

    def __call__(self, system, x0, row, target, counters, tol=1e-10, max_iter=10):
        self.calls += 1
        x = np.array(x0, float)
        history = []
        for it in range(1, max_iter + 1):
            res = np.concatenate([system.residual(x), [row @ x - target]])
            history.append(float(np.max(np.abs(res))))
            counters.residuals += 1
            matrix = system.bordered_jacobian(x, row).toarray()
            dx = np.linalg.solve(matrix, -res)
            counters.newton_iterations += 1
            x = x + dx
            if np.max(np.abs(dx)) <= tol * (1 + np.max(np.abs(x))):
                return NewtonResult(converged=True, x=x, iterations=it, history=tuple(history),
                                    message="converged", lu=system.bordered_solver(x, row))
        return NewtonResult(converged=False, x=x, iterations=max_iter, history=tuple(history),
                            message="no convergence")


def test_a_conforming_corrector_plugs_in_and_finds_the_same_curve():
    settings = Settings(h0=0.2, hmax=0.4, directions=(-1,))
    mine = DenseNewton()
    own = continuation(_fold_problem(), ["p"], bounds={"p": (-0.5, 1.5)}, settings=settings, corrector=mine)
    default = continuation(_fold_problem(), ["p"], bounds={"p": (-0.5, 1.5)}, settings=settings)
    assert mine.calls > 10
    x, p = np.array([u[0] for u in own.solutions]), own.columns["p"]
    assert np.max(np.abs(p - x ** 2)) < 1e-10  # on the curve p = x^2
    assert np.allclose(own.columns["p"], default.columns["p"], atol=1e-9)


@pytest.mark.parametrize("corrector, match", [
    ("newton", "not callable"),
    (lambda system, x0: None, "cannot be called as corrector"),
])
def test_a_non_conforming_corrector_is_refused_up_front(corrector, match):
    with pytest.raises(ProblemSpecError, match=match):
        continuation(_fold_problem(), ["p"], corrector=corrector)


def test_a_corrector_returning_something_else_is_named():
    def wrong(system, x0, row, target, counters, tol=1e-10, max_iter=10):
        return x0

    with pytest.raises(ProblemSpecError, match="returned ndarray, not a contcore.newton.NewtonResult"):
        continuation(_fold_problem(), ["p"], corrector=wrong)


def test_a_conforming_adapter_plugs_in_and_is_called():
    calls = []

    def rebuild_every_other_step(problem, u, t):
        calls.append(u.copy())
        # the same discretisation, rebuilt (as a remesh would)
        return _fold_problem(rebuild_every_other_step), u, t

    branch = continuation(_fold_problem(rebuild_every_other_step), ["p"], bounds={"p": (0.2, 2.0)},
                          settings=Settings(h0=0.1, hmax=0.1, directions=(-1,)))
    assert len(calls) >= 3 and branch.status == "ok"
    assert np.max(np.abs(branch.columns["p"] - np.array([u[0] for u in branch.solutions]) ** 2)) < 1e-10


def test_a_non_conforming_adapter_is_refused_when_added():
    with pytest.raises(ProblemSpecError, match=r"cannot be called as adapter\(problem, u, t\)"):
        _fold_problem(lambda problem: None)


def test_an_adapter_returning_something_else_fails_the_run_with_a_named_error():
    with pytest.raises(ProblemSpecError, match="returned list, not None or"):
        continuation(_fold_problem(lambda problem, u, t: [problem, u, t]), ["p"],
                     settings=Settings(h0=0.1, hmax=0.1, directions=(-1,)))


class Immediate:
    """A minimal executor of the checklist: runs each job at submission."""

    def submit(self, fn, /, *args, **kwargs):
        future = Future()
        future.set_result(fn(*args, **kwargs))
        return future

    def shutdown(self, wait=True):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.shutdown()


class Executors:
    @hookimpl
    def contcore_register_executors(self):
        return [ExecutorEntry(name="immediate", make=lambda workers: Immediate()),
                ExecutorEntry(name="broken", make=lambda workers: object())]


def test_a_conforming_executor_plugs_in_through_the_hook():
    pm = get_plugin_manager(load_entry_points=False, plugins=[Executors()])
    with make_executor(pm, "immediate", workers=2) as pool:
        assert [f.result() for f in [pool.submit(pow, 2, k) for k in range(4)]] == [1, 2, 4, 8]


def test_a_non_conforming_executor_is_named():
    pm = get_plugin_manager(load_entry_points=False, plugins=[Executors()])
    with pytest.raises(PluginError, match=r"executor 'broken' returned object, which lacks \['submit'"):
        make_executor(pm, "broken")
    with pytest.raises(PluginError, match="no installed plugin registers the executor 'gone'"):
        make_executor(pm, "gone")


def test_a_corrector_taking_reuse_gets_it_for_event_trials_only(make_fold):
    from contcore.event_location import TRIAL_REUSE
    from contcore.newton import bordered_newton

    seen = []

    def recording(system, x0, row, target, counters, tol=1e-10, max_iter=10, reuse=0.0):
        seen.append(reuse)
        return bordered_newton(system, x0, row, target, counters, tol=tol, max_iter=max_iter, reuse=reuse)

    settings = Settings(h0=0.2, hmax=0.4, directions=(-1,))
    own = continuation(make_fold(), ["p"], bounds={"p": (-0.5, 1.5)}, settings=settings, corrector=recording)
    default = continuation(make_fold(), ["p"], bounds={"p": (-0.5, 1.5)}, settings=settings)
    steps = own.n_points - len(own.special_points) + 1  # the start's correction and one per step
    assert seen.count(0.0) >= steps and seen.count(TRIAL_REUSE) > 0
    assert set(seen) == {0.0, TRIAL_REUSE}
    (fold,), (reference,) = own.special("SN"), default.special("SN")
    assert fold.params["p"] == pytest.approx(reference.params["p"], abs=1e-12)
