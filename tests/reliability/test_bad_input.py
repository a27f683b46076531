"""Bad input at every public entry point raises a named error naming the argument and value.

Each case is a row of docs/errors.md: the call, the exception class and a pattern of its
message (the argument and, where there is one, the offending value).
"""

import json
import os
import re
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from contcore import Settings, Study
from contcore.atlas import Continuation
from contcore.errors import ProblemSpecError, StartPointError, StorageError
from contcore.problem import ProblemBuilder
from contcore_beam import beam
from contcore_dynamics import process_pool, run_batch
from contcore_model import VectorField
from contcore_ep import equilibrium_problem
from contcore_oscillators import two_dof
from contcore_po import periodic_orbit
from contcore_model import HarmonicForcing, MechanicalSystem, PolynomialTensor
from contcore_ssm import ResonanceError, reduce

from tests.reliability.models import fold_problem, two_dof_rom

EYE = np.eye(2)


def _system(**changes):
    args = dict(M=EYE, C=0.01 * EYE, K=np.diag([1.0, 4.0]))
    args.update(changes)
    return MechanicalSystem(**args)


def _cubic(n=2, degree=3, rows=(0,)):
    return PolynomialTensor(n=n, rows=list(rows), cols=[[0] * degree], values=[1.0])


MECHANICAL = {
    "M-not-square": (lambda: _system(M=np.ones((2, 3))), r"`M` has shape \(2, 3\)"),
    "K-wrong-size": (lambda: _system(K=np.eye(3)), r"`K` has shape \(3, 3\), expected \(2, 2\)"),
    "C-complex": (lambda: _system(C=0.01j * EYE), r"`C` has dtype complex128"),
    "K-strings": (lambda: _system(K=[["a", "b"], ["c", "d"]]), r"`K` has dtype <U1"),
    "M-ragged": (lambda: _system(M=[[1.0, 0.0], [1.0]]), r"`M` is not a numeric matrix"),
    "K-nan": (lambda: _system(K=np.diag([1.0, np.nan])), r"`K` contains NaN or inf"),
    "M-nonsymmetric": (lambda: _system(M=np.array([[1.0, 0.5], [0.0, 1.0]])),
                       r"`M` is not symmetric \(max \|M - M\^T\| = 5\.000e-01\)"),
    "M-zero-mass": (lambda: _system(M=np.diag([1.0, 0.0])), r"`M` has non-positive diagonal entries at DOFs \[1\]"),
    "M-singular": (lambda: _system(M=np.ones((2, 2))), r"`M` is singular or not positive definite"),
    "M-indefinite": (lambda: _system(M=np.array([[1.0, 2.0], [2.0, 1.0]])),
                     r"`M` is singular or not positive definite"),
    "M-sparse-singular": (lambda: _system(M=sp.csr_array(np.ones((2, 2))), C=sp.csr_array(0.01 * EYE),
                                          K=sp.csr_array(EYE)), r"`M` is singular or not positive definite"),
    "tensor-wrong-n": (lambda: _system(nonlinearity=(_cubic(n=3),)), r"`nonlinearity\[0\]` has n=3"),
    "tensor-linear": (lambda: _system(nonlinearity=(_cubic(degree=1),)), r"`nonlinearity\[0\]` has n=2, degree 1"),
    "tensor-not-a-tensor": (lambda: _system(nonlinearity=(np.ones(3),)),
                            r"`nonlinearity\[0\]` is ndarray, expected PolynomialTensor"),
    "forcing-length": (lambda: _system(forcing=HarmonicForcing(amplitude_cos=np.ones(3))),
                       r"forcing has length 3, expected 2"),
    "forcing-complex": (lambda: _system(forcing=HarmonicForcing(amplitude_cos=[1j, 0.0])),
                        r"HarmonicForcing: `amplitude_cos` has dtype complex128"),
    "output-index": (lambda: _system(outputs={"x9": 9}), r"output 'x9' = 9 is not a DOF index"),
    "output-index-fraction": (lambda: _system(outputs={"x": 1.5}), r"output 'x' = 1\.5 is not a DOF index in \[0, 2\)"),
    "output-weights-nan": (lambda: _system(outputs={"w": [np.nan, 1.0]}), r"output 'w' contains NaN or inf"),
    "M-empty": (lambda: _system(M=np.zeros((0, 0)), C=np.zeros((0, 0)), K=np.zeros((0, 0))),
                r"`M` has shape \(0, 0\); pass an \(n, n\) mass matrix with n >= 1"),
    "C-scalar": (lambda: _system(C=0), r"`C` has shape \(\), expected \(2, 2\) like `M`"),
    "eps-string": (lambda: _system(eps="abc"), r"`eps` = 'abc' must be a real number"),
    "eps-nan": (lambda: _system(eps=np.nan), r"`eps` = nan must be finite"),
    "forcing-nan": (lambda: _system(forcing=HarmonicForcing(amplitude_cos=[np.nan, 0.0])),
                    r"HarmonicForcing: `amplitude_cos` contains NaN or inf"),
    "forcing-not-harmonic": (lambda: _system(forcing=np.ones(2)), r"`forcing` is ndarray, expected HarmonicForcing"),
}

TENSORS = {
    "rows-out-of-range": (lambda: _cubic(rows=(2,)), r"`rows` must lie in \[0, 2\)"),
    "cols-out-of-range": (lambda: PolynomialTensor(n=2, rows=[0], cols=[[0, 4]], values=[1.0]),
                          r"`cols` must index z = \(x, x'\) in \[0, 4\)"),
    "lengths-differ": (lambda: PolynomialTensor(n=2, rows=[0, 1], cols=[[0, 0]], values=[1.0]),
                       r"must describe the same number of terms"),
    "values-nan": (lambda: PolynomialTensor(n=2, rows=[0], cols=[[0, 0]], values=[np.nan]),
                   r"`values` contains NaN or inf"),
    "values-complex": (lambda: PolynomialTensor(n=2, rows=[0], cols=[[0, 0]], values=[1j]),
                       r"`values` has dtype complex128; pass real numbers"),
    "cols-fractional": (lambda: PolynomialTensor(n=2, rows=[0], cols=[[0.5, 1]], values=[1.0]),
                        r"`cols` must hold integer indices, got dtype float64 \(e\.g\. \[0\.5, 1\.0\]\)"),
}


def _duffing(c):
    cubic = PolynomialTensor(n=1, rows=[0], cols=[[0, 0, 0]], values=[1.0])
    return MechanicalSystem(M=[[1.0]], C=[[c]], K=[[1.0]], nonlinearity=(cubic,),
                            forcing=HarmonicForcing(amplitude_cos=[1.0]), eps=0.01)


REDUCE = {
    "order-zero": (lambda: reduce(two_dof(), master=(0, 1), order=0, resonance=(1, 2)),
                   ProblemSpecError, r"`order` = 0 must be an integer >= 1"),
    "order-fraction": (lambda: reduce(two_dof(), master=(0, 1), order=2.5, resonance=(1, 2)),
                       ProblemSpecError, r"`order` = 2\.5 must be an integer >= 1"),
    "master-repeated": (lambda: reduce(two_dof(), master=(0, 0), order=3),
                        ProblemSpecError, r"`master` = \(0, 0\) must be distinct"),
    "master-negative": (lambda: reduce(two_dof(), master=(-1,), order=3),
                        ProblemSpecError, r"`master` = \(-1,\) must be distinct non-negative"),
    "master-beyond-spectrum": (lambda: reduce(two_dof(), master=(5,), order=3),
                               ProblemSpecError, r"`master` = \(5,\) but only 2 underdamped modes"),
    "resonance-length": (lambda: reduce(two_dof(), master=(0, 1), order=3, resonance=(1,)),
                         ProblemSpecError, r"`resonance` = \(1,\) must give one m_i per master mode"),
    "resonance-undriven": (lambda: reduce(two_dof(), master=(0, 1), order=3, resonance=(2, 4)),
                           ProblemSpecError, r"`resonance` = \(2, 4\) .* some m_i = 1"),
    "not-in-declared-resonance": (lambda: reduce(two_dof(), master=(0, 1), order=3, resonance=(1, 1)),
                                  ResonanceError, r"not in the declared resonance \(1, 1\): relative detuning 0\.333"),
    "wrong-integer-resonance": (lambda: reduce(two_dof(), master=(0, 1), order=3, resonance=(1, 3)),
                                ResonanceError, r"not in the declared resonance \(1, 3\)"),
    "unstable-origin": (lambda: reduce(_duffing(-0.02), master=(0,), order=3),
                        ProblemSpecError, r"origin is not asymptotically stable: mode 0 has eigenvalue 0\.01\+"),
}


@pytest.mark.parametrize("case", sorted(MECHANICAL))
def test_mechanical_system_rejects(case):
    make, pattern = MECHANICAL[case]
    with pytest.raises(ProblemSpecError, match=pattern):
        make()


@pytest.mark.parametrize("case", sorted(TENSORS))
def test_polynomial_tensor_rejects(case):
    make, pattern = TENSORS[case]
    with pytest.raises(ProblemSpecError, match=pattern):
        make()


@pytest.mark.parametrize("case", sorted(REDUCE))
def test_reduce_rejects(case):
    make, error, pattern = REDUCE[case]
    with pytest.raises(error, match=pattern):
        make()


def test_conservative_origin_is_admitted():
    # Re(lambda) = 0 is the backbone (Lyapunov subcentre) case, not an unstable origin
    rom = reduce(_duffing(0.0), master=(0,), order=3)
    assert rom.order == 3


@pytest.mark.parametrize("Omega", [3.0, 0.2, float("nan")])
def test_forcing_frequency_far_from_master_frequencies_is_refused(Omega):
    rom = two_dof_rom()
    with pytest.raises(ResonanceError, match=rf"`Omega` = {Omega!r} is far from the master frequencies"):
        rom.initial_fixed_point(Omega)


@pytest.mark.parametrize("factory, pattern", [
    (lambda: two_dof(zeta=0.1), r"unknown parameter\(s\) \['zeta'\] for TwoDOFParameters"),
    (lambda: two_dof(c1=-0.1), r"`c1` = -0.1 must be >= 0"),
    (lambda: two_dof(eps=float("inf")), r"`eps` = inf is not a finite real number"),
    (lambda: beam(kappa=-1.0), r"`kappa` = -1.0 must be > 0"),
    (lambda: beam(colour=1), r"unknown parameter\(s\) \['colour'\]"),
], ids=["two_dof-unknown", "two_dof-negative-damping", "two_dof-inf", "beam-negative-curvature", "beam-unknown"])
def test_problem_factories_reject(factory, pattern):
    with pytest.raises(ProblemSpecError, match=pattern):
        factory()


RUNS = {
    "unknown-active": (dict(active=("q",)), r"unknown active parameter 'q'; the problem's parameters are \('p',\)"),
    "two-active": (dict(active=("p", "p")), r"dimension of the solution set is 2, not 1; fix 1 of the active"),
    "no-active": (dict(active=()), r"dimension of the solution set is 0, not 1; free one more of \['p'\]"),
    "bounds-unknown": (dict(bounds={"q": (0, 1)}), r"`bounds` names unknown parameter 'q'"),
    "bounds-reversed": (dict(bounds={"p": (2, 1)}), r"bounds of 'p' must satisfy low < high, got \(2\.0, 1\.0\)"),
    "bounds-exclude-start": (dict(bounds={"p": (2, 3)}), r"start value p = 1 lies outside the bounds \(2\.0, 3\.0\)"),
    "uz-unknown": (dict(uz={"q": [1]}), r"`uz` names unknown parameter 'q'"),
    "extrema-inactive": (dict(extrema=("q",)), r"`extrema` names 'q', which is not an active parameter"),
}


@pytest.mark.parametrize("case", sorted(RUNS))
def test_continuation_rejects(case):
    kwargs, pattern = RUNS[case]
    kwargs = {"active": ("p",), **kwargs}
    with pytest.raises(ProblemSpecError, match=pattern):
        Continuation(fold_problem(), **kwargs)


@pytest.mark.parametrize("kwargs, pattern", [
    (dict(h0=1.0, hmax=0.1), r"hmin <= h0 <= hmax; got hmin=1e-08, h0=1.0, hmax=0.1"),
    (dict(directions=(2,)), r"`directions` must be a tuple of \+1/-1, got \(2,\)"),
    (dict(hmax=float("nan")), r"Settings: `hmax` = nan must be a finite number > 0"),
    (dict(h0="abc"), r"Settings: `h0` = 'abc' must be a finite number > 0"),
    (dict(max_steps=1.5), r"Settings: `max_steps` = 1\.5 must be an integer >= 0"),
    (dict(detect_bp="yes"), r"Settings: `detect_bp` = 'yes' must be True or False"),
    (dict(detect_tests=1), r"Settings: `detect_tests` = 1 must be True or False"),
    (dict(directions=1), r"`directions` must be a tuple of \+1/-1, got 1"),
], ids=["steps", "directions", "hmax-nan", "h0-string", "max-steps-fraction", "detect-bp-string", "detect-tests-int",
        "directions-scalar"])
def test_settings_reject(kwargs, pattern):
    with pytest.raises(ProblemSpecError, match=pattern):
        Settings(**kwargs)


def test_nan_from_user_vector_field_is_named():
    field = VectorField(dim=1, parameters=("p",), f=lambda x, p: np.sqrt(x - 2.0) + p, name="bad")
    with np.errstate(invalid="ignore"), pytest.raises(ProblemSpecError, match=r"function 'ep\.f' returned NaN or inf"):
        Continuation(equilibrium_problem(field, [1.0], [0.0]), ("p",))


def test_function_returning_wrong_length_is_named():
    b = ProblemBuilder("wrong")
    ix = b.add_unknowns("x", [1.0, 1.0, 1.0])
    b.add_zero("g", lambda v, d: [v[0]], ix, dim=2)
    b.add_parameters(["p"], ix[2:])
    with pytest.raises(ProblemSpecError, match=r"function 'g' returned 1 values, declared dim=2"):
        Continuation(b.build(), ("p",))


@pytest.mark.parametrize("build, pattern", [
    (lambda b: (b.add_unknowns("x", [1.0]), b.add_unknowns("x", [2.0])), r"unknowns 'x' were already added"),
    (lambda b: b.add_unknowns("x", [np.inf]), r"initial values of unknowns 'x' contain NaN or inf"),
    (lambda b: (b.add_unknowns("x", [1.0]), b.add_zero("g", lambda v, d: v, [3], dim=1)),
     r"function 'g' reads indices outside the 1 unknowns"),
    (lambda b: (b.add_unknowns("x", [1.0]), b.add_parameters(["a", "b"], [0])),
     r"2 parameter names for 1 indices"),
], ids=["duplicate-unknowns", "inf-initial", "index-out-of-range", "parameter-count"])
def test_problem_builder_rejects(build, pattern):
    with pytest.raises(ProblemSpecError, match=pattern):
        build(ProblemBuilder("p"))


def test_start_point_that_does_not_converge_raises_with_history():
    b = ProblemBuilder("no-root")
    ix = b.add_unknowns("x", [0.0])
    ip = b.add_unknowns("p", [0.0])
    b.add_zero("f", lambda v, d: [v[0] ** 2 + 1.0], np.r_[ix, ip], dim=1)  # no real root
    b.add_parameters(["p"], ip)
    run = Continuation(b.build(), ("p",), name="r")
    with pytest.raises(StartPointError, match=r"start point of run 'r' did not converge") as info:
        next(iter(run))
    assert len(info.value.history) >= 2


@pytest.mark.parametrize("call, pattern", [
    (lambda s: s.run("../escape", fold_problem(), ("p",)), r"run name '\.\./escape' must start with a letter"),
    (lambda s: s.resume("a", 1, problem=fold_problem(), hmax_typo=1.0), r"unknown setting\(s\) \['hmax_typo'\]"),
    (lambda s: s.resume("a", 99, problem=fold_problem()), r"run 'a' has no label 99; its labels are 1 \(EP\)"),
    (lambda s: s.add_columns("a", {"c": np.zeros(1)}), r"column 'c' has \(1,\) values; run 'a' has \d+ points"),
], ids=["run-name", "resume-unknown-setting", "resume-unknown-label", "column-length"])
def test_study_rejects(tmp_path, call, pattern):
    study = Study(tmp_path / "s")
    study.run("a", fold_problem(), ("p",), bounds={"p": (0.5, 2)}, settings=Settings(h0=0.1, hmax=0.2))
    with pytest.raises(ProblemSpecError, match=pattern):
        call(study)


def _zero(x, p):
    return 0.0 * x


def _field(f=_zero, **kwargs):
    return VectorField(dim=1, parameters=("p",), f=f, name="bad", **kwargs)


@pytest.mark.parametrize("call, pattern", [
    (lambda: VectorField(dim=1.5, parameters=("p",), f=_zero), r"VectorField: `dim` = 1\.5 must be an integer >= 1"),
    (lambda: VectorField(dim=1, parameters=("p",), f="x**2"), r"VectorField: `f` = 'x\*\*2' is not callable"),
    (lambda: VectorField(dim=1, parameters=(1,), f=_zero), r"VectorField: `parameters` = \(1,\) must be names"),
    (lambda: equilibrium_problem(_field(), [1j], [0.0]), r"`x0` has dtype complex128; pass real numbers"),
    (lambda: Continuation(equilibrium_problem(_field(f=lambda x, p: x - p + 0j), [0.0], [0.0]), ("p",)),
     r"VectorField 'bad': `f` returned dtype complex128; a real vector field must return real numbers"),
    (lambda: next(iter(Continuation(equilibrium_problem(_field(dfdx=lambda x, p: np.ones(3)), [0.0], [0.0]), ("p",)))),
     r"VectorField 'bad': `dfdx` returned shape \(3,\), expected \(1, 1\)"),
    (lambda: VectorField(dim=0, parameters=(), f=_zero), r"`dim` = 0 must be >= 1"),
    (lambda: VectorField(dim=1, parameters=("a", "a"), f=_zero), r"duplicate parameter names in \('a', 'a'\)"),
    (lambda: equilibrium_problem(VectorField(dim=2, parameters=("p",), f=_zero), [0.0], [0.0]),
     r"`x0` has shape \(1,\), expected \(2,\)"),
    (lambda: equilibrium_problem(VectorField(dim=1, parameters=("p",), f=_zero), [0.0], {"p": 0.0, "q": 1.0}),
     r"`p0` names unknown parameters \['q'\]; vector field has parameters \('p',\)"),
    (lambda: periodic_orbit(VectorField(dim=2, parameters=("p",), f=_zero), [0, 1, 2], np.zeros((2, 4)), [0.0]),
     r"`x` must have shape \(dim, len\(t\)\) = \(2, 3\)"),
    (lambda: periodic_orbit(VectorField(dim=1, parameters=("p",), f=_zero), [0, 2, 1], np.zeros((1, 3)), [0.0]),
     r"`t` must increase strictly"),
], ids=["field-dim-fraction", "field-f-not-callable", "field-parameter-not-a-name", "equilibrium-x0-complex",
        "field-complex-values", "field-jacobian-shape", "field-dim", "field-duplicate-parameters", "equilibrium-x0-shape", "equilibrium-unknown-parameter",
        "orbit-x-shape", "orbit-t-order"])
def test_vector_field_problems_reject(call, pattern):
    with pytest.raises(ProblemSpecError, match=pattern):
        call()


def test_complex_values_from_a_field_mid_run_are_refused(tmp_path):
    field = _field(f=lambda x, p: x - p + (1e-3j if p[0] > 0.3 else 0.0))
    study = Study(tmp_path / "s")
    with pytest.raises(ProblemSpecError, match=r"`f` returned dtype complex128"):
        study.run("r", equilibrium_problem(field, [0.0], [0.0]), ("p",), bounds={"p": (-1, 1)},
                  settings=Settings(h0=0.1, hmax=0.1, directions=(1,)))
    branch = Study(tmp_path / "s").load("r")
    assert branch.status == "failed" and branch.ends == ("error",) and branch.n_points >= 3
    assert np.all(branch.columns["p"] <= 0.3)


@pytest.mark.parametrize("call, error, pattern", [
    (lambda tmp: Study(tmp / "file.txt"), StorageError, r"file\.txt: is a file, not a study folder"),
    (lambda tmp: Study(tmp / "s", save_every=0), ProblemSpecError, r"Study: `save_every` = 0 must be an integer >= 1"),
    (lambda tmp: Study(42), ProblemSpecError, r"Study: `folder` = 42 must be a path"),
], ids=["existing-file", "save-every", "folder-type"])
def test_study_folder_rejects(tmp_path, call, error, pattern):
    (tmp_path / "file.txt").write_text("x")
    with pytest.raises(error, match=pattern):
        call(tmp_path)


READ_ONLY = {
    "read-only-parent": (lambda base: Study(base / "read-only" / "s"),
                         r"read-only/s: cannot be written \(Permission denied\); the folder is not writable"),
    "read-only-study": (lambda base: Study(base / "study").run("r", fold_problem(), ("p",)),
                        r"study\.lock: cannot be written \(Permission denied\); the folder is not writable"),
}


def test_read_only_folders_are_a_named_error():
    """Writing where the user may not: a StorageError saying so (as root the writes are tried
    by a child process that drops to the user ``nobody``)."""
    base = Path(tempfile.mkdtemp())
    try:
        base.chmod(0o755)
        Study(base / "study")
        os.remove(base / "study" / "study.lock")
        (base / "read-only").mkdir()
        for folder in (base / "read-only", base / "study"):
            folder.chmod(0o555)
        read_end, write_end = os.pipe()
        pid = os.fork()
        if pid == 0:
            messages = {}
            try:
                if os.geteuid() == 0:
                    os.setuid(65534)
                for case, (call, _) in READ_ONLY.items():
                    try:
                        call(base)
                        messages[case] = "no error"
                    except StorageError as exc:
                        messages[case] = f"StorageError: {exc}"
                    except Exception as exc:  # noqa: BLE001 - reported to the parent
                        messages[case] = f"{type(exc).__name__}: {exc}"
                os.write(write_end, json.dumps(messages).encode())
            finally:
                os._exit(0)
        os.close(write_end)
        with os.fdopen(read_end) as pipe:
            messages = json.loads(pipe.read() or "{}")
        os.waitpid(pid, 0)
        assert sorted(messages) == sorted(READ_ONLY)
        for case, (_, pattern) in READ_ONLY.items():
            assert messages[case].startswith("StorageError: ") and re.search(pattern, messages[case]), messages[case]
    finally:
        for folder in (base / "read-only", base / "study"):
            if folder.exists():
                folder.chmod(0o755)
        shutil.rmtree(base)


def test_executor_worker_count_is_checked():
    with pytest.raises(ProblemSpecError, match=r"`workers` = 0 must be >= 1"):
        process_pool(0)


def test_unpicklable_job_function_is_named():
    with process_pool(1) as pool, pytest.raises(ProblemSpecError, match=r"the job function cannot be sent"):
        run_batch(lambda x: x, [1, 2], pool)
