"""Continuation problems composed of functions over one unknown vector ``u``.

A plugin adds *zero functions* (equations ``F(u) = 0``), *monitor functions* (whose values
define named continuation parameters) and *test functions* (whose sign changes are events)
to a :class:`ProblemBuilder`, each with the index set of ``u`` it reads.  ``build()`` gives a
frozen :class:`Problem` that the atlas continues.  Missing Jacobians are computed by sparse
forward differences with column grouping (:mod:`contcore.colouring`).
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Any, Callable, Mapping

import attrs
import numpy as np
import scipy.sparse as sp
from attrs import field, frozen

from contcore.adapter import check_adapter
from contcore.assembly import CscAssembly
from contcore.colouring import GroupedDifferences
from contcore.errors import ProblemSpecError
from contcore.rebuild import RebuildSpec
from contcore.special_points import point_type


def _boolean_flag(instance, attribute, value):
    if not isinstance(value, (bool, np.bool_)):
        raise ProblemSpecError(f"`{attribute.name}` of function {instance.name!r} must be True or False, "
                               f"got {value!r}")


def _index_array(idx) -> np.ndarray:
    arr = np.array(idx, dtype=np.int64).reshape(-1)
    arr.setflags(write=False)
    return arr


@frozen(kw_only=True)
class TestResult:
    """Values of a test function (one per event) and per-point columns to record.

    Parameters
    ----------
    values : (k,) array
        Test-function values; an event ``events[j]`` lies where ``values[j]`` changes sign.
    columns : dict
        Scalars or fixed-size arrays stored per point (e.g. ``n_unstable``, eigenvalues).
    """

    values: np.ndarray = field(converter=lambda v: np.atleast_1d(np.asarray(v, dtype=float)))
    columns: Mapping[str, Any] = field(factory=dict)


@frozen(kw_only=True, eq=False)
class Function:
    """One function of a problem (see :class:`ProblemBuilder` for the meaning of fields)."""

    name: str
    kind: str
    fn: Callable
    idx: np.ndarray = field(converter=_index_array)
    dim: int
    jac: Callable | None = None
    data: Any = None
    update: Callable | None = None
    params: tuple = ()
    events: tuple = ()
    classify: Callable | None = None
    differences: GroupedDifferences | None = None
    jvp: Callable | None = None
    preconditioner: Callable | None = None
    remesh: Callable | None = None
    rebuild: RebuildSpec | None = None
    extension: bool = False
    linear: bool = field(default=False, validator=_boolean_flag)
    # the entries of a linear function's Jacobian, computed at its first call (its ``data`` is
    # fixed: an update or a remesh makes a new Function, whose memo starts empty)
    _entries: list = field(init=False, factory=list, repr=False)

    def evaluate(self, u: np.ndarray):
        """``fn(u[idx], data)``."""
        return self.fn(u[self.idx], self.data)

    def value(self, u: np.ndarray) -> np.ndarray:
        """Evaluation as a checked float vector of length ``dim``."""
        out = np.asarray(self.evaluate(u))
        if out.dtype.kind not in "biuf":
            # casting would drop an imaginary part silently (or fail on objects)
            raise ProblemSpecError(
                f"function {self.name!r} returned dtype {out.dtype}; functions of a continuation "
                "problem return real values (split a complex equation into real and imaginary parts)")
        out = out.astype(float).reshape(-1)
        if out.shape[0] != self.dim:
            raise ProblemSpecError(
                f"function {self.name!r} returned {out.shape[0]} values, declared dim={self.dim}"
            )
        return out

    def jacobian(self, u: np.ndarray, f0: np.ndarray | None = None):
        """``d fn / d u[idx]`` as a sparse ``(dim, len(idx))`` matrix."""
        v = u[self.idx]
        if self.jvp is not None:
            raise ProblemSpecError(
                f"zero function {self.name!r} is matrix-free (it gives `jvp`, no Jacobian); its "
                "Jacobian is applied by the atlas's Krylov solver and cannot be assembled")
        if self.jac is not None:
            jac = self.jac(v, self.data)
            jac = sp.csr_array(jac) if sp.issparse(jac) else sp.csr_array(np.atleast_2d(jac))
            if jac.dtype.kind not in "biuf":
                raise ProblemSpecError(f"Jacobian of {self.name!r} has dtype {jac.dtype}; pass a real matrix")
            if jac.shape != (self.dim, self.idx.size):
                raise ProblemSpecError(
                    f"Jacobian of {self.name!r} has shape {jac.shape}, expected "
                    f"({self.dim}, {self.idx.size})"
                )
            return jac
        f0 = self.value(u) if f0 is None else f0
        return self.differences(
            lambda w: np.asarray(self.fn(w, self.data), dtype=float).reshape(-1), v.astype(float), f0
        )

    def jacobian_entries(self, u: np.ndarray, f0: np.ndarray | None = None):
        """``(rows, cols, vals)`` of the nonzero entries of :meth:`jacobian`, row by row.

        A dense Jacobian (the small blocks of boundary, phase and monitor functions) gives its
        entries directly, the same ones in the same order as through the sparse matrix: two
        scipy constructors per function and Jacobian are most of the cost of such blocks.  A
        CSR Jacobian gives its stored entries in storage order (what ``tocoo`` gives, without
        constructing a COO matrix), and a COO Jacobian its triplets as they are: a function
        whose Jacobian has a fixed pattern builds the rows and columns once and only fills the
        values (duplicates are summed by every assembly, :mod:`contcore.assembly`).

        A ``linear`` function (affine in ``u``: periodicity, an integral phase condition, the
        identity of :meth:`ProblemBuilder.add_parameters`) has a Jacobian that depends on its
        ``data`` only: its entries are computed once and returned (read-only) at every call.
        """
        if self._entries:
            return self._entries[0]
        entries = self._jacobian_entries(u, f0)
        if self.linear:
            # copies: the entries may be views of the Jacobian the function keeps and returns
            entries = tuple(np.array(part) for part in entries)
            for part in entries:
                part.setflags(write=False)
            self._entries.append(entries)
        return entries

    def _jacobian_entries(self, u: np.ndarray, f0: np.ndarray | None):
        if self.jac is not None and self.jvp is None:
            jac = self.jac(u[self.idx], self.data)
            jac = jac if sp.issparse(jac) else np.atleast_2d(np.asarray(jac, dtype=float))
            if jac.shape != (self.dim, self.idx.size):
                raise ProblemSpecError(
                    f"Jacobian of {self.name!r} has shape {jac.shape}, expected "
                    f"({self.dim}, {self.idx.size})"
                )
            if not sp.issparse(jac):
                rows, cols = np.nonzero(jac)
                return rows, cols, jac[rows, cols]
            if jac.dtype.kind not in "biuf":
                raise ProblemSpecError(f"Jacobian of {self.name!r} has dtype {jac.dtype}; pass a real matrix")
            if jac.format == "coo":
                return jac.row, jac.col, jac.data
            block = jac if jac.format == "csr" else sp.csr_array(jac)
        else:
            block = self.jacobian(u, f0)
        return _csr_entries(block)

    def updated(self, u: np.ndarray) -> "Function":
        """Copy with ``data = update(u[idx], data)`` (no-op without an update)."""
        if self.update is None:
            return self
        return attrs.evolve(self, data=self.update(u[self.idx], self.data))

    def remeshed(self, problem: "Problem") -> "Function":
        """This function re-created for ``problem`` (a new mesh) by its ``remesh`` behaviour.

        ``remesh(problem, data) -> (idx, data)`` gives the indices it reads in the new
        problem's unknowns and its data there (COCO's remesh handler).
        """
        if self.remesh is None:
            raise ProblemSpecError(
                f"function {self.name!r} was added to an adapting problem without `remesh`; give "
                "remesh=lambda problem, data: (indices in problem, data) so that it survives a remesh")
        idx, data = self.remesh(problem, self.data)
        idx = _index_array(idx)
        if idx.size and (idx.min() < 0 or idx.max() >= problem.dim):
            raise ProblemSpecError(
                f"remesh of function {self.name!r} returned indices outside the {problem.dim} unknowns")
        differences = self.differences
        if differences is not None and idx.size != self.idx.size:
            differences = GroupedDifferences(np.ones((self.dim, idx.size), dtype=bool))
        return attrs.evolve(self, idx=idx, data=data, differences=differences)


@frozen(kw_only=True, eq=False)
class Adapter:
    """``fn(problem, u, t) -> (problem, u, t) | None`` called every ``every`` steps."""

    fn: Callable
    every: int = 1


@frozen(kw_only=True, eq=False)
class Problem:
    """A frozen composition of zero, monitor and test functions over ``u``.

    The continuation parameters are the outputs of the monitor functions, in order.
    ``linear_solver`` is the problem's own factorisation of the bordered Jacobian
    (:mod:`contcore.linear_solver`), ``None`` for the kernel's sparse LU; ``assembly`` keeps the
    triplet pattern of that Jacobian (:mod:`contcore.assembly`), shared by the copies that
    :meth:`updated` makes along a run.
    """

    name: str
    u0: np.ndarray
    zeros: tuple
    monitors: tuple
    tests: tuple
    adapters: tuple = ()
    metadata: Mapping[str, np.ndarray] = field(factory=dict)
    slices: Mapping[str, np.ndarray] = field(factory=dict)
    rebuild: RebuildSpec | None = None
    outputs: tuple = ()
    linear_solver: Any = None
    assembly: CscAssembly = field(factory=CscAssembly, repr=False)

    @property
    def dim(self) -> int:
        """Number of unknowns."""
        return self.u0.shape[0]

    @property
    def n_equations(self) -> int:
        """Number of zero-function rows."""
        return sum(f.dim for f in self.zeros)

    @property
    def matrix_free(self) -> bool:
        """Whether a zero function gives only Jacobian-vector products (Krylov corrector)."""
        return any(f.jvp is not None for f in self.zeros)

    @property
    def parameters(self) -> tuple:
        """Names of all continuation parameters, in order."""
        return tuple(name for mon in self.monitors for name in mon.params)

    @property
    def parameter_unknowns(self) -> Mapping:
        """``{name: index in u}`` of the parameters that are unknowns of ``u``, their monitors the
        identity (:meth:`ProblemBuilder.add_parameters`)."""
        return MappingProxyType({name: int(i) for mon in self.monitors if mon.fn is _identity
                                 for name, i in zip(mon.params, mon.idx)})

    @property
    def events(self) -> tuple:
        """Event codes of all test functions, in order of their values."""
        return tuple(e for t in self.tests for e in t.events)

    @property
    def output_names(self) -> tuple:
        """Names of the recorded outputs, in order (:meth:`ProblemBuilder.add_output`)."""
        return tuple(name for f in self.outputs for name in f.params)

    def output_values(self, u: np.ndarray) -> dict:
        """``{name: value}`` of every output at ``u``."""
        return {name: float(value) for f in self.outputs for name, value in zip(f.params, f.value(u))}

    @property
    def functions(self) -> tuple:
        """Every zero, monitor, test and output function, in that order."""
        return self.zeros + self.monitors + self.tests + self.outputs

    def rebuild_specs(self) -> tuple | None:
        """How to rebuild this problem at a labelled point: the base spec, then one spec per
        function added to it (:mod:`contcore.rebuild`); ``None`` where a piece has none."""
        added = [f for f in self.functions if f.extension]
        if self.rebuild is None or any(f.rebuild is None for f in added):
            return None
        return (self.rebuild, *(f.rebuild for f in added))

    def carrying(self, previous: "Problem") -> "Problem":
        """This problem (a remeshed base) with the functions added to ``previous`` re-created.

        Every function that was added to ``previous`` with :meth:`ProblemBuilder.extend` and
        is not in this problem is re-created by its ``remesh`` behaviour and appended in its
        original order, so recipe and user functions survive mesh adaptation.
        """
        present = {f.name for f in self.functions}
        carried = {kind: [] for kind in ("zero", "monitor", "test", "output")}
        for f in previous.functions:
            if f.extension and f.name not in present:
                carried[f.kind].append(f.remeshed(self))
        if not any(carried.values()):
            return self
        return attrs.evolve(self, zeros=self.zeros + tuple(carried["zero"]),
                            monitors=self.monitors + tuple(carried["monitor"]),
                            tests=self.tests + tuple(carried["test"]),
                            outputs=self.outputs + tuple(carried["output"]))

    def residual(self, u: np.ndarray) -> np.ndarray:
        """Stacked zero functions ``F(u)``."""
        if not self.zeros:
            return np.zeros(0)
        return np.concatenate([f.value(u) for f in self.zeros])

    def jacobian(self, u: np.ndarray, residual: np.ndarray | None = None) -> sp.csr_array:
        """Sparse ``dF/du`` assembled from the functions' blocks."""
        return _assemble(self.zeros, u, self.dim, residual)

    def monitor_values(self, u: np.ndarray) -> np.ndarray:
        """Values of every continuation parameter's monitor at ``u``."""
        if not self.monitors:
            return np.zeros(0)
        return np.concatenate([m.value(u) for m in self.monitors])

    def monitor_jacobian(self, u: np.ndarray) -> sp.csr_array:
        """Sparse derivative of the monitor values."""
        return _assemble(self.monitors, u, self.dim, None)

    def parameter_values(self, u: np.ndarray) -> dict:
        """``{name: value}`` of all continuation parameters at ``u``."""
        return dict(zip(self.parameters, self.monitor_values(u).tolist()))

    def test_results(self, u: np.ndarray) -> list:
        """:class:`TestResult` of every test function at ``u``."""
        results = []
        for test in self.tests:
            res = test.evaluate(u)
            if not isinstance(res, TestResult):
                res = TestResult(values=res)
            if res.values.shape[0] != len(test.events):
                raise ProblemSpecError(
                    f"test function {test.name!r} returned {res.values.shape[0]} values for "
                    f"{len(test.events)} events {test.events}"
                )
            results.append(res)
        return results

    def updated(self, u: np.ndarray) -> "Problem":
        """Copy with every function's data updated at the accepted point ``u``."""
        return attrs.evolve(
            self,
            zeros=tuple(f.updated(u) for f in self.zeros),
            monitors=tuple(f.updated(u) for f in self.monitors),
            tests=tuple(f.updated(u) for f in self.tests),
            outputs=tuple(f.updated(u) for f in self.outputs),
        )

    def check_finite(self, u: np.ndarray) -> None:
        """Raise ProblemSpecError naming the first function returning NaN/inf at ``u``."""
        for f in self.zeros + self.monitors:
            val = f.value(u)
            if not np.all(np.isfinite(val)):
                raise ProblemSpecError(
                    f"function {f.name!r} returned NaN or inf at the start point; "
                    "check the vector field and the initial solution"
                )


def triplets(functions, u, residual=None, row_offset: int = 0):
    """COO triplets ``(rows, cols, vals)`` of the stacked Jacobian blocks of ``functions``."""
    rows, cols, vals = [], [], []
    offset = row_offset
    for f in functions:
        f0 = None
        if residual is not None and f.jac is None:
            f0 = residual[offset - row_offset : offset - row_offset + f.dim]
        r, c, v = f.jacobian_entries(u, f0)
        rows.append(r + offset)
        cols.append(f.idx[c])
        vals.append(v)
        offset += f.dim
    if not functions:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty, np.zeros(0)
    return np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)


def _csr_entries(block):
    """``(rows, cols, vals)`` of the stored entries of a CSR matrix, in storage order."""
    indptr = block.indptr
    rows = np.repeat(np.arange(indptr.size - 1), np.diff(indptr))
    return rows, block.indices, block.data


def _assemble(functions, u, dim, residual) -> sp.csr_array:
    rows, cols, vals = triplets(functions, u, residual)
    return sp.csr_array((vals, (rows, cols)), shape=(sum(f.dim for f in functions), dim))


class ProblemBuilder:
    """Compose a :class:`Problem` function by function.

    Every ``add_*`` method takes ``idx``, the indices of ``u`` that the function reads; its
    callable receives ``v = u[idx]`` and the function's ``data``.
    """

    def __init__(self, name: str = "problem"):
        self.name = name
        self._u0: list[np.ndarray] = []
        self._size = 0
        self._slices: dict[str, np.ndarray] = {}
        self._functions: dict[str, list[Function]] = {"zero": [], "monitor": [], "test": [], "output": []}
        self._names: set[str] = set()
        self._adapters: list[Adapter] = []
        self._metadata: dict[str, np.ndarray] = {}
        self._rebuild = None
        self._extending = False
        self._linear_solver = None

    @classmethod
    def extend(cls, problem: Problem) -> "ProblemBuilder":
        """A builder holding every piece of ``problem``, to add functions to it.

        Functions added through it are *extensions*: where the problem adapts its mesh, the
        adapter rebuilds the base problem and the kernel re-creates every extension from its
        ``remesh`` behaviour (required then); where a run is resumed from a saved point, the
        base is rebuilt by its registered rebuilder and every extension by its ``rebuild``
        spec (:mod:`contcore.rebuild`).
        """
        b = cls(problem.name)
        b._u0 = [np.array(problem.u0)]
        b._size = problem.dim
        b._slices = dict(problem.slices)
        b._functions = {"zero": list(problem.zeros), "monitor": list(problem.monitors),
                        "test": list(problem.tests), "output": list(problem.outputs)}
        b._names = {f.name for f in problem.functions}
        b._extending = True
        b._adapters = list(problem.adapters)
        b._metadata = dict(problem.metadata)
        b._rebuild = problem.rebuild
        b._linear_solver = problem.linear_solver
        return b

    def add_unknowns(self, name: str, u0) -> np.ndarray:
        """Append unknowns with initial values ``u0``; return their indices into ``u``."""
        values = np.atleast_1d(np.asarray(u0, dtype=float)).reshape(-1)
        if name in self._slices:
            raise ProblemSpecError(f"unknowns {name!r} were already added to problem {self.name!r}")
        if not np.all(np.isfinite(values)):
            raise ProblemSpecError(f"initial values of unknowns {name!r} contain NaN or inf")
        idx = np.arange(self._size, self._size + values.size)
        idx.setflags(write=False)
        self._u0.append(values)
        self._size += values.size
        self._slices[name] = idx
        return idx

    def _check(self, name, idx):
        if name in self._names:
            raise ProblemSpecError(f"a function named {name!r} is already in problem {self.name!r}")
        idx = _index_array(idx)
        if idx.size and (idx.min() < 0 or idx.max() >= self._size):
            raise ProblemSpecError(
                f"function {name!r} reads indices outside the {self._size} unknowns added so far"
            )
        self._names.add(name)
        return idx

    def _differences(self, name, idx, dim, jac, sparsity):
        if jac is not None:
            return None
        if sparsity is None:
            sparsity = np.ones((dim, idx.size), dtype=bool)
        if sparsity.shape != (dim, idx.size):
            raise ProblemSpecError(
                f"sparsity of {name!r} has shape {sparsity.shape}, expected ({dim}, {idx.size})"
            )
        return GroupedDifferences(sparsity)

    def add_zero(self, name, fn, idx, dim, jac=None, sparsity=None, data=None, update=None,
                 jvp=None, preconditioner=None, remesh=None, rebuild=None, linear=False):
        """Add ``dim`` equations ``fn(u[idx], data) = 0``.

        ``jac(v, data)`` returns ``(dim, len(idx))`` (dense or sparse); without it a forward
        difference Jacobian with column grouping of ``sparsity`` (default dense) is used.
        ``update(v, data)`` returns new data after every accepted point.  ``linear=True``
        declares ``fn`` affine in ``v`` (its Jacobian depends on ``data`` only): the entries
        are computed once per ``data`` instead of at every Newton iteration.

        A *matrix-free* function gives instead ``jvp(v, w, data) -> (dim,)``, the product
        ``(d fn / d v) w``, and ``preconditioner(v, data) -> (columns, solve)``: ``dim`` positions
        in ``v`` whose square Jacobian block ``solve(r)`` approximately inverts. The atlas
        then corrects by GMRES (:mod:`contcore.krylov`) and never assembles this block.

        Every ``add_*`` method also takes ``remesh(problem, data) -> (idx, data)``, how the
        function is re-created on a remeshed problem, and ``rebuild``, a
        :class:`~contcore.rebuild.RebuildSpec` naming the registered rebuilder that re-adds it
        to a problem rebuilt from a saved point (both matter for functions added with
        :meth:`extend`).
        """
        idx = self._check(name, idx)
        if jvp is not None and (jac is not None or preconditioner is None):
            raise ProblemSpecError(
                f"zero function {name!r}: a matrix-free function gives `jvp` and `preconditioner` "
                "and no `jac`")
        differences = None if jvp is not None else self._differences(name, idx, int(dim), jac, sparsity)
        self._functions["zero"].append(
            Function(name=name, kind="zero", fn=fn, idx=idx, dim=int(dim), jac=jac, data=data,
                     update=update, differences=differences, jvp=jvp, preconditioner=preconditioner,
                     linear=linear, **self._pieces(remesh, rebuild))
        )

    def _pieces(self, remesh, rebuild) -> dict:
        if rebuild is not None and not isinstance(rebuild, RebuildSpec):
            raise ProblemSpecError(f"`rebuild` must be a contcore.rebuild.RebuildSpec, got {rebuild!r}")
        return {"remesh": remesh, "rebuild": rebuild, "extension": self._extending}

    def add_monitor(self, name, fn, idx, params, jac=None, data=None, update=None, remesh=None,
                    rebuild=None, linear=False):
        """Add a monitor whose outputs define the continuation parameters ``params``
        (``linear``: as for :meth:`add_zero`)."""
        params = tuple(params)
        idx = self._check(name, idx)
        taken = {p for f in self._functions["monitor"] for p in f.params}
        clash = taken.intersection(params)
        if clash or len(set(params)) != len(params):
            raise ProblemSpecError(f"parameter names {sorted(clash) or params} are defined twice")
        self._functions["monitor"].append(
            Function(name=name, kind="monitor", fn=fn, idx=idx, dim=len(params), jac=jac,
                     data=data, update=update, params=params,
                     differences=self._differences(name, idx, len(params), jac, None),
                     linear=linear, **self._pieces(remesh, rebuild))
        )

    def add_parameters(self, params, idx):
        """Parameters that are components of ``u``: ``params[j] = u[idx[j]]``."""
        idx = _index_array(idx)
        params = tuple(params)
        if idx.size != len(params):
            raise ProblemSpecError(f"{len(params)} parameter names for {idx.size} indices")
        # dense: its entries go straight to triplets (a scipy constructor per problem costs more)
        eye = np.eye(idx.size)
        self.add_monitor(
            "parameters:" + ",".join(params), _identity, idx, params, jac=lambda v, d: eye, linear=True
        )

    def add_test(self, name, fn, idx, events, data=None, classify=None, update=None, remesh=None,
                 rebuild=None):
        """Add a test function ``fn(v, data) -> TestResult`` with one value per event code.

        ``classify(v, data, event)`` may rename a located event or discard it (return None).
        """
        idx = self._check(name, idx)
        events = tuple(point_type(e) for e in events)
        self._functions["test"].append(
            Function(name=name, kind="test", fn=fn, idx=idx, dim=len(events), data=data,
                     update=update, events=events, classify=classify, **self._pieces(remesh, rebuild))
        )

    def add_output(self, name, fn, idx, names, data=None, update=None, remesh=None, rebuild=None):
        """Add outputs ``fn(v, data) -> (len(names),)`` recorded at every point of a run.

        Outputs (amplitudes, norms: BifurcationKit's ``record_from_solution``) do not
        constrain the solution: each name becomes a per-point column of the branch, saved
        and restored with the run, and may be given to a run's ``uz`` (a ``UZ`` point where
        the output takes a value) like a continuation parameter.
        """
        names = tuple(names)
        idx = self._check(name, idx)
        taken = {p for f in self._functions["monitor"] + self._functions["output"] for p in f.params}
        clash = taken.intersection(names)
        if clash or len(set(names)) != len(names):
            raise ProblemSpecError(f"output names {sorted(clash) or names} are defined twice")
        self._functions["output"].append(
            Function(name=name, kind="output", fn=fn, idx=idx, dim=len(names), data=data, update=update,
                     params=names, **self._pieces(remesh, rebuild)))

    def add_adapter(self, fn, every: int = 1):
        """Call ``fn(problem, u, t)`` every ``every`` accepted steps (e.g. to remesh); ``fn``
        follows the checklist of :mod:`contcore.adapter`."""
        self._adapters.append(Adapter(fn=check_adapter(fn), every=max(1, int(every))))

    def set_metadata(self, key: str, value):
        """Arrays saved with every labelled point (plugins rebuild problems from them)."""
        arr = np.array(value)
        arr.setflags(write=False)
        self._metadata[key] = arr

    def set_rebuild(self, rebuilder: str, /, **kwargs):
        """How to rebuild this problem at a saved point: the registered ``rebuilder`` called
        with the JSON keyword arguments ``kwargs`` (:mod:`contcore.rebuild`)."""
        self._rebuild = RebuildSpec(name=rebuilder, kwargs=kwargs)

    def set_linear_solver(self, factory):
        """Solve the bordered Jacobian with ``factory`` instead of sparse LU.

        ``factory`` follows the checklist of :mod:`contcore.linear_solver`; it must handle every
        function of the built problem, also those added later through :meth:`extend`.
        """
        self._linear_solver = factory

    def build(self) -> Problem:
        """The frozen problem."""
        u0 = np.concatenate(self._u0) if self._u0 else np.zeros(0)
        u0.setflags(write=False)
        return Problem(
            name=self.name,
            u0=u0,
            zeros=tuple(self._functions["zero"]),
            monitors=tuple(self._functions["monitor"]),
            tests=tuple(self._functions["test"]),
            outputs=tuple(self._functions["output"]),
            adapters=tuple(self._adapters),
            metadata=dict(self._metadata),
            slices=dict(self._slices),
            rebuild=self._rebuild,
            linear_solver=self._linear_solver,
        )


def _identity(v, data):
    return v
