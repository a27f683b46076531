"""A study: a folder of runs and the branch graph that connects them.

Runs are written while they progress (every ``save_every`` points, at every labelled point
and when the run ends, is interrupted or fails), each file atomically, so a study folder is
consistent at any time and can be resumed from any labelled point.
"""

from __future__ import annotations

import datetime as _dt
import logging
import re
import signal
import threading
import time
from pathlib import Path

import attrs
import networkx as nx
import numpy as np

from contcore.atlas import Continuation, Settings
from contcore.branch import Branch, SpecialPoint
from contcore.errors import ProblemSpecError, StorageError
from contcore.plugin_manager import get_plugin_manager
from contcore.problem import Problem
from contcore.rebuild import RebuildSpec, rebuild_problem
from contcore.storage import SCHEMA, read_json, read_npz, write_json, write_npz

log = logging.getLogger(__name__)

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")


class RunTerminated(KeyboardInterrupt):
    """Raised inside a run when the process receives SIGTERM (the run is saved first)."""


class Study:
    """A folder of runs.

    Parameters
    ----------
    folder : path
        Created if missing; an existing study is opened (its graph is loaded).
    save_every : int
        Save the branch after this many new points (and at every labelled point).
    progress : callable or None
        Default ``progress(run, point)`` callback of :meth:`run`.
    """

    def __init__(self, folder, save_every: int = 100, progress=None):
        self.folder = Path(folder)
        self.save_every = int(save_every)
        self.progress = progress
        self.folder.mkdir(parents=True, exist_ok=True)
        self.graph = nx.DiGraph()
        if (self.folder / "study.json").exists():
            read_json(self.folder / "study.json")
            self.graph = self._read_graph()
        else:
            self._write_index()

    # -- index and graph --------------------------------------------------------------
    def _write_index(self):
        write_json(self.folder / "study.json", {"schema": SCHEMA, "runs": sorted(self.graph.nodes)})
        write_json(self.folder / "graph.json", {"schema": SCHEMA, **nx.node_link_data(self.graph, edges="edges")})

    def _read_graph(self) -> nx.DiGraph:
        data = read_json(self.folder / "graph.json")
        data.pop("schema")
        try:
            return nx.node_link_graph(data, directed=True, edges="edges")
        except (KeyError, TypeError, AttributeError, ValueError, nx.NetworkXError) as exc:
            raise StorageError(f"{self.folder / 'graph.json'}: not a branch graph ({exc})") from None

    @property
    def runs(self) -> list:
        """Names of the runs in the study."""
        return sorted(self.graph.nodes)

    def _run_dir(self, name: str) -> Path:
        if not isinstance(name, str) or not _NAME.match(name):
            raise ProblemSpecError(
                f"run name {name!r} must start with a letter or digit and contain only letters, "
                "digits, '_', '-' and '.'"
            )
        return self.folder / name

    # -- running ------------------------------------------------------------------------
    def run(self, name, problem: Problem, active, *, overwrite=False, progress=None, **kwargs) -> Branch:
        """Run a continuation (see :class:`contcore.atlas.Continuation`) and save it here.

        Every accepted point is on disk when the run ends, fails, is interrupted by Ctrl-C
        or receives SIGTERM (the exception is re-raised after saving).  ``progress(run,
        point)`` is called after every accepted point (the CLI draws its progress line).
        """
        progress = progress or self.progress
        folder = self._run_dir(name)
        if name in self.graph and not overwrite:
            raise ProblemSpecError(f"study {self.folder} already has a run {name!r}; pick another name or pass overwrite=True")
        run = Continuation(problem, active, name=name, **kwargs)
        self._register(run, problem)
        return self._drive(run, problem, folder, progress)

    def _register(self, run, problem):
        self.graph.add_node(run.name, problem=problem.name, status="running")
        if run.parent is not None:
            parent, label = run.parent
            if parent in self.graph:
                kind = self._label_kind(parent, label)
                self.graph.add_edge(parent, run.name, label=int(label), kind=kind)
        self._write_index()

    def _label_kind(self, run_name, label):
        try:
            manifest = read_json(self.folder / run_name / "run.json")
        except StorageError:
            return ""
        for sp_ in manifest.get("special_points", []):
            if sp_.get("label") == label:
                return sp_.get("type", "")
        return ""

    def _drive(self, run, problem, folder, progress) -> Branch:
        previous = _install_sigterm()
        saved_at, saved_labels, last_save = 0, 0, time.monotonic()
        try:
            for count, point in enumerate(run, start=1):
                if progress is not None:
                    progress(run, point)
                if (count - saved_at >= self.save_every or len(run._specials) != saved_labels
                        or time.monotonic() - last_save > 10.0):
                    self._save(run.branch(), problem, folder)
                    saved_at, saved_labels, last_save = count, len(run._specials), time.monotonic()
        except KeyboardInterrupt as exc:
            run.interrupted("terminated by SIGTERM" if isinstance(exc, RunTerminated) else "interrupted by the user (Ctrl-C)")
            raise
        except Exception as exc:
            # an error raised by user code mid-run: the saved run must not read "ok"
            run.status = "failed"
            run.message = "; ".join(filter(None, [run.message, f"stopped by {type(exc).__name__}: {exc}"]))
            raise
        finally:
            _restore_sigterm(previous)
            branch = run.branch()
            self._save(branch, problem, folder)
        return branch

    def _save(self, branch: Branch, problem: Problem, folder: Path):
        save_branch(folder, branch, problem)
        self.graph.nodes[branch.name]["status"] = branch.status
        self._write_index()

    # -- reading ------------------------------------------------------------------------
    def load(self, name: str) -> Branch:
        """Load run ``name`` from disk."""
        if name not in self.graph:
            raise StorageError(f"study {self.folder} has no run {name!r}; runs: {self.runs}")
        return load_branch(self._run_dir(name))

    def add_columns(self, name: str, columns: dict) -> Branch:
        """Add post-processed per-point columns (e.g. output amplitudes) to a saved run."""
        branch = self.load(name)
        for key, value in columns.items():
            if np.shape(value)[:1] != (branch.n_points,):
                raise ProblemSpecError(
                    f"column {key!r} has {np.shape(value)[:1]} values; run {name!r} has {branch.n_points} points"
                )
        branch = attrs.evolve(branch, columns={**branch.columns, **columns})
        manifest = self.manifest(name)
        save_branch(self._run_dir(name), branch, None, manifest.get("rebuild"), manifest.get("parameters"))
        return branch

    def manifest(self, name: str) -> dict:
        """The run's ``run.json`` as a dict."""
        return read_json(self._run_dir(name) / "run.json")

    def resume(self, name: str, label: int, problem=None, new_name=None, plugins=None, **overrides) -> Branch:
        """Continue run ``name`` from its labelled point ``label`` in the saved direction.

        The resumed run ``new_name`` (default ``f"{name}-from{label}"``) has the problem of the
        original run (every test and output column, rebuilt at the point), its bounds, user
        values and settings; its start is the labelled point, not labelled again as a new
        special point.

        Parameters
        ----------
        problem : Problem, callable or None
            The problem of the run (its start vector is replaced by the point's solution),
            or ``problem(point) -> Problem``; ``None`` rebuilds it with the rebuilders that
            installed plugins register (:mod:`contcore.rebuild`) from the run's saved
            ``rebuild`` specification.
        plugins : pluggy.PluginManager or None
            Where the rebuilders are looked up (default :func:`contcore.get_plugin_manager`).
        overrides : dict
            Replace settings fields (``max_steps``, ``hmax``, ...) or ``bounds``/``uz``.
        """
        branch = self.load(name)
        point = branch.point(int(label))
        manifest = self.manifest(name)
        problem = self._problem_at(problem, point, manifest, plugins)
        saved = dict(manifest["settings"])
        bounds = overrides.pop("bounds", saved.pop("bounds", {}))
        uz = overrides.pop("uz", saved.pop("uz", {}))
        saved.pop("work", None)
        step = point.step if np.isfinite(point.step) and point.step > 0 else float(saved.get("h0", 1e-2))
        fields = {f.name for f in attrs.fields(Settings)}
        unknown = sorted(set(overrides) - fields)
        if unknown:
            raise ProblemSpecError(
                f"resume: unknown setting(s) {unknown}; overrides are `bounds`, `uz` or fields of "
                f"Settings: {sorted(fields)}"
            )
        settings = Settings(**{**{k: v for k, v in saved.items() if k in fields},
                               "directions": (1,), **overrides})
        return self.run(new_name or f"{name}-from{label}", problem, tuple(manifest["active"]),
                        bounds=bounds, uz=uz, settings=settings, parent=(name, int(label)),
                        start_tangent=point.tangent, start_step=min(max(step, settings.hmin), settings.hmax),
                        extrema=tuple(saved.get("extrema", ())), skip_start_events=True, overwrite=True)

    def _problem_at(self, problem, point: SpecialPoint, manifest, plugins=None) -> Problem:
        if isinstance(problem, Problem):
            if problem.dim != point.u.size:
                raise ProblemSpecError(
                    f"the problem has {problem.dim} unknowns but label {point.label} has {point.u.size}; "
                    "pass a callable problem(point) that rebuilds it"
                )
            return attrs.evolve(problem, u0=point.u)
        if callable(problem):
            return problem(point)
        where = str(self._run_dir(manifest["name"]) / "run.json")
        spec = manifest.get("rebuild")
        if not spec:
            raise ProblemSpecError(
                f"run {manifest['name']!r} saved no rebuild specification (a function added to its "
                "problem has no `rebuild` spec, or its toolbox registers no rebuilder); pass the "
                "problem (or a callable point -> Problem) to resume it"
            )
        if not isinstance(spec, list):
            # e.g. {"function": "module:name"}: a manifest is data, and a module it names is
            # never imported (it could be one shipped in the study folder)
            raise StorageError(
                f"{where}: rebuild entry {spec!r} is not a list of registered rebuilders "
                "[{'name': ..., 'kwargs': {...}}]; modules named in a study are never imported. "
                "Pass the problem to resume")
        specs = [RebuildSpec.from_json(entry, where) for entry in spec]
        rebuilt = rebuild_problem(plugins if plugins is not None else get_plugin_manager(), specs, point)
        return attrs.evolve(rebuilt, u0=point.u)

    def _repr_html_(self) -> str:
        from contcore.report import study_html

        return study_html(self)


def save_branch(folder: Path, branch: Branch, problem: Problem | None = None, rebuild=None,
                parameters=None) -> None:
    """Write a branch as ``run.json``, ``branch.npz`` and ``points/<label>.npz``."""
    folder = Path(folder)
    arrays = {f"col:{k}": v for k, v in branch.columns.items()}
    sols = branch.solutions
    arrays["offsets"] = np.cumsum([0] + [s.size for s in sols])
    arrays["solutions"] = np.concatenate(sols) if sols else np.zeros(0)
    write_npz(folder / "branch.npz", arrays)
    for sp_ in branch.special_points:
        path = folder / "points" / f"{sp_.label}.npz"
        if path.exists():
            continue
        point_arrays = {"u": sp_.u, "tangent": sp_.tangent}
        point_arrays.update({f"col:{k}": np.asarray(v) for k, v in sp_.columns.items()})
        point_arrays.update({f"meta:{k}": np.asarray(v) for k, v in sp_.metadata.items()})
        write_npz(path, point_arrays)
    if problem is not None:
        specs = problem.rebuild_specs()
        rebuild = None if specs is None else [spec.as_json() for spec in specs]
    write_json(folder / "run.json", {
        "schema": SCHEMA,
        "name": branch.name,
        "problem": branch.problem,
        "active": list(branch.active),
        "parameters": list(problem.parameters) if problem is not None else list(parameters or ()),
        "status": branch.status,
        "message": branch.message,
        "parent": list(branch.parent) if branch.parent else None,
        "n_points": branch.n_points,
        "settings": branch.settings,
        "rebuild": rebuild,
        "saved": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "special_points": [
sp_.summary() for sp_ in branch.special_points
        ],
    })


def load_branch(folder: Path) -> Branch:
    """Read a branch written by :func:`save_branch`."""
    folder = Path(folder)
    manifest = read_json(folder / "run.json")
    for key in ("name", "problem", "active", "status", "message", "special_points"):
        if key not in manifest:
            raise StorageError(f"{folder / 'run.json'}: missing field {key!r}; the manifest was edited")
    arrays = read_npz(folder / "branch.npz", required=("offsets", "solutions"))
    offsets = arrays.pop("offsets")
    flat = arrays.pop("solutions")
    if offsets.ndim != 1 or offsets[-1] != flat.size:
        raise StorageError(f"{folder / 'branch.npz'}: solution offsets do not match the stored solutions")
    solutions = tuple(flat[a:b] for a, b in zip(offsets[:-1], offsets[1:]))
    columns = {k[4:]: v for k, v in arrays.items() if k.startswith("col:")}
    _check_consistent(folder, manifest, solutions, columns)
    specials = []
    for entry in manifest["special_points"]:
        try:
            label = int(entry["label"])
            kind, index, params = str(entry["type"]), int(entry["index"]), dict(entry["params"])
        except (KeyError, TypeError, ValueError) as exc:
            raise StorageError(f"{folder / 'run.json'}: malformed special point {entry!r} ({exc})") from None
        pt = read_npz(folder / "points" / f"{label}.npz", required=("u", "tangent"))
        cols = {k[4:]: v for k, v in pt.items() if k.startswith("col:")}
        specials.append(SpecialPoint(
            label=label, kind=kind, index=index, u=pt["u"], tangent=pt["tangent"], params=params,
            columns=cols, metadata={k[5:]: v for k, v in pt.items() if k.startswith("meta:")},
            direction=int(entry.get("direction", 1)), step=float(entry.get("step", np.nan)),
        ))
    parent = manifest.get("parent")
    return Branch(name=manifest["name"], problem=manifest["problem"], active=tuple(manifest["active"]),
                  columns=columns, solutions=solutions, special_points=tuple(specials),
                  status=manifest["status"], message=manifest["message"],
                  parent=tuple(parent) if parent else None, settings=manifest.get("settings", {}))


def _check_consistent(folder: Path, manifest: dict, solutions, columns) -> None:
    """Raise :class:`StorageError` when ``run.json`` and ``branch.npz`` disagree."""
    n = len(solutions)
    where = folder / "run.json"
    if manifest.get("n_points", n) != n:
        raise StorageError(f"{where}: says n_points = {manifest.get('n_points')!r} but "
                           f"{folder / 'branch.npz'} holds {n} solutions; the files do not belong together")
    for name, col in columns.items():
        if col.shape[:1] != (n,):
            raise StorageError(f"{folder / 'branch.npz'}: column {name!r} has {col.shape[:1]} rows for {n} points")
    active = manifest["active"]
    if not (isinstance(active, list) and all(isinstance(a, str) for a in active)):
        raise StorageError(f"{where}: field 'active' = {active!r} is not a list of parameter names")
    for entry in manifest["special_points"]:
        index = entry.get("index") if isinstance(entry, dict) else None
        if not isinstance(index, int) or not 0 <= index < max(n, 1):
            raise StorageError(f"{where}: special point {entry!r} has index {index!r} outside the {n} points")


def _raise_terminated(signum, frame):
    raise RunTerminated("SIGTERM")


def _install_sigterm():
    if threading.current_thread() is not threading.main_thread():
        return None
    return signal.signal(signal.SIGTERM, _raise_terminated)


def _restore_sigterm(previous):
    if previous is not None:
        signal.signal(signal.SIGTERM, previous)
