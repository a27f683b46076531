"""A study: a folder of runs and the branch graph that connects them.

A run is written while it progresses (every ``save_every`` points, at every labelled point,
every 10 s and when it ends, is stopped or fails).  Each save appends the new points as one
chunk file and then commits the run's manifest ``run.json`` by one atomic rename, so a save
costs the new points only and a process killed at any instant leaves every run loadable with
every point of its last completed save.  The manifest says ``running`` until the run ends
``ok``, ``stopped`` or ``failed``; one process at a time writes a study (``study.lock``).
The format is described in ``docs/storage.md``.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import logging
import os
import re
import secrets
import shutil
import signal
import threading
import time
from pathlib import Path

import attrs
import networkx as nx
import numpy as np

from contcore.atlas import Continuation
from contcore.branch import Branch, SpecialPoint, point_columns
from contcore.errors import ProblemSpecError, StorageError
from contcore.plugin_manager import get_plugin_manager
from contcore.problem import Problem
from contcore.rebuild import RebuildSpec, rebuild_problem
from contcore.restart import resumed_direction
from contcore.settings import Settings
from contcore.storage import SCHEMA, inside, read_json, read_npz, write_error, write_json, write_npz
from contcore.study_lock import LOCK_NAME, StudyLock

log = logging.getLogger(__name__)

_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.\-]{0,99}")
#: names of the study's own files and folders, never run names (compared case-insensitively)
RESERVED_NAMES = ("study.json", "graph.json", LOCK_NAME, "figures")
_DATA = re.compile(r"data-[0-9a-f]{12}")
_CHUNK = re.compile(r"chunk-[0-9]{6}\.npz")


class RunTerminated(KeyboardInterrupt):
    """Raised inside a run when the process receives SIGTERM (the run is saved first)."""


class Study:
    """A folder of runs.

    Parameters
    ----------
    folder : path
        Created if missing; an existing study is opened (its graph is loaded).  A study of
        schema 1 (older contcore) opens read-only: see :func:`convert_study`.
    save_every : int
        Save the new points after this many (and at every labelled point, every 10 s).
    progress : callable or None
        Default ``progress(run, point)`` callback of :meth:`run`.

    Writing (:meth:`run`, :meth:`resume`, :meth:`add_columns`) takes the study's writer
    lock for the duration of the call; ``with study.writing():`` holds it across several
    calls.  A second process writing the same study gets
    :class:`contcore.errors.StudyLockedError` naming the holder's pid and host.
    """

    def __init__(self, folder, save_every: int = 100, progress=None, recipe: str | None = None):
        if not isinstance(folder, (str, os.PathLike)):
            raise ProblemSpecError(f"Study: `folder` = {folder!r} must be a path (str or pathlib.Path)")
        if isinstance(save_every, bool) or not isinstance(save_every, (int, np.integer)) or save_every < 1:
            raise ProblemSpecError(f"Study: `save_every` = {save_every!r} must be an integer >= 1")
        if progress is not None and not callable(progress):
            raise ProblemSpecError(f"Study: `progress` = {progress!r} must be a callable progress(run, point) or None")
        if recipe is not None and not isinstance(recipe, str):
            raise ProblemSpecError(f"Study: `recipe` = {recipe!r} must be the name of an analysis (str) or None")
        self.folder = Path(folder)
        self.save_every = int(save_every)
        self.progress = progress
        self.recipe = recipe
        if self.folder.exists() and not self.folder.is_dir():
            raise StorageError(f"{self.folder}: is a file, not a study folder; pass the path of a folder "
                               "(it is created if missing)")
        self.lock = StudyLock(self.folder)
        self.graph = nx.DiGraph()
        self.schema = SCHEMA
        if (self.folder / "study.json").exists():
            self._read_index()
        else:
            try:
                self.folder.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise write_error(self.folder, exc) from None
            with self.writing():
                if not (self.folder / "study.json").exists():
                    self._write_index()

    # -- the writer lock -----------------------------------------------------------------
    @contextlib.contextmanager
    def writing(self):
        """Hold the study's writer lock (re-entrant); the index is re-read on taking it."""
        if self.schema != SCHEMA:
            raise StorageError(
                f"study {self.folder} is in the format of schema {self.schema} (an older contcore), "
                f"which is read, not written: convert it with contcore.study.convert_study"
                f"({str(self.folder)!r}, 'new-folder') and write there")
        first = not self.lock.held
        self.lock.acquire()
        try:
            if first and (self.folder / "study.json").exists():
                self._read_index()  # another process may have added runs since this was opened
            yield self
        finally:
            self.lock.release()

    def close(self) -> None:
        """Release the writer lock if this object still holds it."""
        while self.lock.held:
            self.lock.release()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- index and graph --------------------------------------------------------------
    def _read_index(self):
        index = read_json(self.folder / "study.json")
        self.schema = index["schema"]
        self.graph = self._read_graph()

    def _write_index(self):
        # the graph is the list of runs readers use; study.json is its summary for people
        write_json(self.folder / "graph.json", {"schema": SCHEMA, **nx.node_link_data(self.graph, edges="edges")})
        write_json(self.folder / "study.json", {"schema": SCHEMA, "runs": sorted(self.graph.nodes)})

    def _read_graph(self) -> nx.DiGraph:
        path = self.folder / "graph.json"
        data = read_json(path)
        data.pop("schema")
        try:
            graph = nx.node_link_graph(data, directed=True, edges="edges")
        except (KeyError, TypeError, AttributeError, ValueError, nx.NetworkXError) as exc:
            raise StorageError(f"{path}: not a branch graph ({exc})") from None
        bad = [n for n in graph.nodes if not _valid_name(n)]
        if bad:
            raise StorageError(f"{path}: names runs {bad!r}, which are not run names; the file was edited")
        return graph

    @property
    def runs(self) -> list:
        """Names of the runs in the study."""
        return sorted(self.graph.nodes)

    def _run_dir(self, name: str) -> Path:
        if not _valid_name(name):
            if isinstance(name, str) and name.lower() in RESERVED_NAMES:
                raise ProblemSpecError(f"run name {name!r} is reserved for the study's own files "
                                       f"{list(RESERVED_NAMES)}; pick another name")
            raise ProblemSpecError(
                f"run name {name!r} must start with a letter or digit and contain only letters, "
                "digits, '_', '-' and '.' (at most 100 characters)"
            )
        folder = self.folder / name
        if os.path.lexists(folder):
            inside(self.folder, folder)
        return folder

    # -- running ------------------------------------------------------------------------
    def run(self, name, problem: Problem, active, *, overwrite=False, progress=None, recipe=None,
            **kwargs) -> Branch:
        """Run a continuation (see :class:`contcore.atlas.Continuation`) and save it here.

        Every accepted point is on disk when the run ends, fails, is interrupted by Ctrl-C
        or receives SIGTERM (the exception is re-raised after saving).  ``progress(run,
        point)`` is called after every accepted point (the CLI draws its progress line).
        ``overwrite=True`` replaces a run of that name and removes its files.  ``recipe``
        (default: the study's) is the analysis recorded as the run's writer.
        """
        progress = progress or self.progress
        folder = self._run_dir(name)
        run = Continuation(problem, active, name=name, **kwargs)
        with self.writing():
            known = name in self.graph or (folder / "run.json").exists()
            if known and not overwrite:
                raise ProblemSpecError(f"study {self.folder} already has a run {name!r}; pick another name or pass overwrite=True")
            if not known and os.path.lexists(folder):
                raise ProblemSpecError(f"study folder {self.folder} holds {name!r}, which is not a run; "
                                       "pick another run name")
            writer = RunWriter(folder, run, problem, recipe=recipe or self.recipe)
            writer.begin()
            self._register(run, problem)
            return self._drive(run, writer, progress)

    def adopt(self, source, name: str) -> Branch:
        """Move run ``name`` of the study folder ``source`` into this study, as :meth:`run` would
        have written it here.

        For runs computed elsewhere, e.g. by a worker process into a scratch study of its own
        (``contcore_recipes.concurrent_runs``): the run folder is moved (the same file system
        keeps it one rename), registered in the branch graph with its problem and status, and
        its ``parent = (run, label)`` becomes an edge where that run is in this study.  Raises
        :class:`ProblemSpecError` if this study already has a run ``name``.
        """
        origin = Path(source) / name
        if not (origin / "run.json").exists():
            raise StorageError(f"{origin}: holds no run to adopt (no run.json)")
        folder = self._run_dir(name)
        with self.writing():
            if name in self.graph or os.path.lexists(folder):
                raise ProblemSpecError(f"study {self.folder} already has {name!r}; pick another name")
            try:
                shutil.move(str(origin), str(folder))
            except OSError as exc:
                raise write_error(folder, exc) from None
            manifest = self.manifest(name)
            if self.recipe is not None and manifest.get("recipe") is None:
                # a worker's scratch study does not know the analysis it computes for
                manifest["recipe"] = self.recipe
                write_json(folder / "run.json", manifest)
            if name in self.graph:
                self.graph.remove_edges_from(list(self.graph.in_edges(name)))
            self.graph.add_node(name, problem=manifest["problem"], status=manifest["status"])
            if manifest.get("parent"):
                parent, label = manifest["parent"]
                if parent in self.graph:
                    self.graph.add_edge(parent, name, label=int(label), kind=self._label_kind(parent, label))
            self._write_index()
        return self.load(name)

    def _register(self, run, problem):
        if run.name in self.graph:
            self.graph.remove_edges_from(list(self.graph.in_edges(run.name)))
        self.graph.add_node(run.name, problem=problem.name, status="running")
        if run.parent is not None:
            parent, label = run.parent
            if parent in self.graph:
                kind = self._label_kind(parent, label)
                self.graph.add_edge(parent, run.name, label=int(label), kind=kind)
        self._write_index()

    def _label_kind(self, run_name, label):
        try:
            manifest = self.manifest(run_name)
        except (StorageError, ProblemSpecError):
            return ""
        for sp_ in manifest.get("special_points", []):
            if sp_.get("label") == label:
                return sp_.get("type", "")
        return ""

    def _drive(self, run, writer, progress) -> Branch:
        previous = _install_run_handlers()
        try:
            saved_at, saved_labels, last_save = 0, 0, time.monotonic()
            try:
                for count, point in enumerate(run, start=1):
                    if progress is not None:
                        progress(run, point)
                    if (count - saved_at >= self.save_every or len(run.special_points) != saved_labels
                            or time.monotonic() - last_save > 10.0):
                        self._save(writer)
                        saved_at, saved_labels, last_save = count, len(run.special_points), time.monotonic()
            except KeyboardInterrupt as exc:
                if isinstance(exc, RunTerminated):
                    run.interrupted("terminated by SIGTERM", "SIGTERM")
                else:
                    run.interrupted("interrupted by the user (Ctrl-C)", "SIGINT")
                self._final_save(writer, stopping=True)
                raise
            except Exception as exc:
                if "error" not in run.ends:  # raised outside the iterator (progress, a save)
                    run.error(exc)
                self._final_save(writer, stopping=True)
                raise
            self._final_save(writer, stopping=False)
        finally:
            _restore_handlers(previous)
        return run.branch()

    def _save(self, writer):
        with _deferred_signals() as received:
            writer.save()
            self._set_status(writer.run)
        _raise_deferred(received)

    def _final_save(self, writer, stopping: bool):
        """Commit the run's end; a second signal meanwhile waits until the files are written.

        When the points cannot be written (a full disk), the manifest alone is committed as
        ``failed`` over the points of the last save, and the error is raised.
        """
        with _deferred_signals() as received:
            error = None
            try:
                writer.save()
            except StorageError as exc:
                error = exc
                if "error" not in writer.run.ends:
                    writer.run.error(exc)
                try:
                    writer.commit()
                except StorageError:
                    log.error("run %s: not even its manifest can be written (%s); the last save "
                              "on disk says 'running'", writer.run.name, exc)
            try:
                self._set_status(writer.run)
            except StorageError as exc:
                log.error("study %s: the index cannot be written (%s)", self.folder, exc)
                error = error or exc
        if not stopping:
            if error is not None:
                raise error
            _raise_deferred(received)

    def _set_status(self, run):
        if self.graph.nodes[run.name].get("status") != run.status:
            self.graph.nodes[run.name]["status"] = run.status
            self._write_index()

    # -- reading ------------------------------------------------------------------------
    def load(self, name: str) -> Branch:
        """Load run ``name`` from disk (its last committed save)."""
        if name not in self.graph and not self.lock.held:
            self._read_index()  # a run another process added since this study was opened
        if name not in self.graph:
            raise StorageError(f"study {self.folder} has no run {name!r}; runs: {self.runs}")
        return load_branch(self._run_dir(name))

    def add_columns(self, name: str, columns: dict) -> Branch:
        """Add post-processed per-point columns (e.g. output amplitudes) to a saved run."""
        with self.writing():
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
        folder = self._run_dir(name)
        return read_json(inside(self.folder, folder / "run.json"))

    def status_text(self, name: str) -> str:
        """The run's status in words, e.g. ``stopped (bound, SIGINT)``; a ``running`` run
        whose study no process writes says it was cut short."""
        manifest = self.manifest(name)
        status, ends = manifest.get("status"), manifest.get("ends") or []
        if status == "running":
            holder = self.lock.holder()
            if holder is not None:
                return f"running (written by {holder})"
            return ("running, but no process writes the study: the run was cut short (killed or "
                    "crashed) after its last save; resume it from its last label")
        if manifest.get("schema") == 1:
            return f"{status} (schema 1: an older contcore wrote 'ok' from the first step on)"
        return f"{status} ({', '.join(ends)})" if ends else str(status)

    def resume(self, name: str, label: int, problem=None, new_name=None, plugins=None, **overrides) -> Branch:
        """Continue run ``name`` from its labelled point ``label`` in the saved direction (the
        direction of the point's sweep; from the start of a run that went backward only, backward:
        :func:`contcore.restart.resumed_direction`).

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
            Replace settings fields (``max_steps``, ``hmax``, ...) or ``bounds``/``uz``/``stop``/
            ``parameter_weights`` (each kept from the run otherwise).
        """
        branch = self.load(name)
        point = branch.point(int(label))
        manifest = self.manifest(name)
        problem = self._problem_at(problem, point, manifest, plugins)
        saved = dict(manifest["settings"])
        bounds = overrides.pop("bounds", saved.pop("bounds", {}))
        uz = overrides.pop("uz", saved.pop("uz", {}))
        stop = overrides.pop("stop", saved.pop("stop", {}))
        weights = overrides.pop("parameter_weights", saved.pop("parameter_weights", {}))
        saved.pop("work", None)
        step = point.step if np.isfinite(point.step) and point.step > 0 else float(saved.get("h0", 1e-2))
        fields = {f.name for f in attrs.fields(Settings)}
        unknown = sorted(set(overrides) - fields)
        if unknown:
            raise ProblemSpecError(
                f"resume: unknown setting(s) {unknown}; overrides are `bounds`, `uz`, `stop`, "
                f"`parameter_weights` or fields of Settings: {sorted(fields)}"
            )
        settings = Settings(**{**{k: v for k, v in saved.items() if k in fields},
                               "directions": (resumed_direction(point, saved.get("directions")),), **overrides})
        return self.run(new_name or f"{name}-from{label}", problem, tuple(manifest["active"]),
                        bounds=bounds, uz=uz, stop=stop, parameter_weights=weights, settings=settings,
                        parent=(name, int(label)),
                        start_tangent=point.tangent, start_step=min(max(step, settings.hmin), settings.hmax),
                        extrema=tuple(saved.get("extrema", ())), skip_start_events=True, overwrite=True,
                        recipe=manifest.get("recipe"))

    def continue_from(self, run: str, label: int, **kwargs) -> Branch:
        """Continue from label ``label`` of ``run`` in one call, branch switching included:
        :func:`contcore.restart.continue_from` (plain continuation through the registered
        rebuilders, or the branch a plugin's ``contcore_branch_switch`` starts there)."""
        from contcore.restart import continue_from

        return continue_from(self, run, label, **kwargs)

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
                "problem has no `rebuild` spec, or its base problem was built from a field or model "
                "without one), so `contcore resume` cannot rebuild it; resume it in Python with the "
                f"problem: study.resume({manifest['name']!r}, {point.label}, problem=lambda point: ...) "
                "(a Problem, or a callable point -> Problem)"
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


def _valid_name(name) -> bool:
    return (isinstance(name, str) and _NAME.fullmatch(name) is not None
            and name.lower() not in RESERVED_NAMES)


def _order_key(point) -> int:
    """Position key of an accepted point: the backward sweep (reversed) before the forward one."""
    return point.index if point.direction == 1 else -(point.index + 1)


class RunWriter:
    """Writes one run of a study while it progresses.

    Each :meth:`save` appends the points accepted since the previous save as one chunk
    file and the new labelled points as point files (never rewritten), then commits the
    manifest by one atomic rename.  All files live in ``<run>/data-<token>/``, a folder
    made fresh for every (re)run, so an overwritten run's files are removed as a whole and
    a reader holding the old manifest never mixes the two.
    """

    def __init__(self, folder: Path, run: Continuation, problem: Problem, recipe: str | None = None):
        self.folder = Path(folder)
        self.run = run
        self.recipe = recipe
        self.data = "data-" + secrets.token_hex(6)
        self.chunks: list = []
        self.saved = {1: 0, -1: 0}
        self.labels: set = set()
        self.rebuild = _rebuild_spec(problem, None)
        self.parameters = list(problem.parameters)

    def begin(self) -> None:
        """Commit an empty ``running`` manifest and remove any earlier run's files."""
        self.commit()
        remove_stale_files(self.folder, self.data)

    def save(self) -> None:
        """Write the new points and labels, then commit the manifest."""
        run = self.run
        new = {d: run.state.sweep(d)[self.saved[d]:] for d in (1, -1)}
        points = list(new[1] + new[-1])
        if points:
            name = f"chunk-{len(self.chunks) + 1:06d}.npz"
            write_npz(self.folder / self.data / name, _chunk_arrays(
                point_columns(points), [p.u for p in points], [_order_key(p) for p in points]))
            self.chunks.append([name, len(points)])
            for d in (1, -1):
                self.saved[d] += len(new[d])
        for sp_ in run.special_points:
            if sp_.label not in self.labels:
                _write_point(self.folder / self.data, sp_)
                self.labels.add(sp_.label)
        self.commit()

    def commit(self) -> None:
        """Write the manifest of what is on disk (the commit point of a save)."""
        run, n_back = self.run, self.saved[-1]
        specials = [
            attrs.evolve(sp_, index=n_back - 1 - sp_.index if sp_.direction == -1 else n_back + sp_.index)
            for sp_ in run.special_points
            if sp_.label in self.labels and sp_.index < self.saved[sp_.direction]
        ]
        status = run.status
        message = run.message or ("not finished at this save" if status == "running" else "finished")
        write_json(self.folder / "run.json", _manifest(
            name=run.name, problem=run.problem.name, active=run.active, parameters=self.parameters,
            status=status, ends=run.ends, message=message, parent=run.parent,
            n_points=n_back + self.saved[1], settings=run.settings_record(), rebuild=self.rebuild,
            data=self.data, chunks=self.chunks, specials=specials, recipe=self.recipe))


def _manifest(*, name, problem, active, parameters, status, ends, message, parent, n_points,
              settings, rebuild, data, chunks, specials, recipe=None) -> dict:
    return {
        "schema": SCHEMA,
        "name": name,
        "problem": problem,
        "recipe": recipe,
        "active": list(active),
        "parameters": list(parameters),
        "status": status,
        "ends": list(ends),
        "message": message,
        "parent": list(parent) if parent else None,
        "n_points": int(n_points),
        "settings": settings,
        "rebuild": rebuild,
        "saved": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "data": data,
        "chunks": [list(c) for c in chunks],
        "special_points": [sp_.summary() for sp_ in specials],
    }


def _chunk_arrays(columns: dict, solutions, order) -> dict:
    arrays = {f"col:{k}": v for k, v in columns.items()}
    arrays["offsets"] = np.cumsum([0] + [s.size for s in solutions])
    arrays["solutions"] = np.concatenate(solutions) if solutions else np.zeros(0)
    arrays["order"] = np.asarray(order, dtype=np.int64)
    return arrays


def _write_point(data: Path, sp_: SpecialPoint) -> None:
    arrays = {"u": sp_.u, "tangent": sp_.tangent}
    arrays.update({f"col:{k}": np.asarray(v) for k, v in sp_.columns.items()})
    arrays.update({f"meta:{k}": np.asarray(v) for k, v in sp_.metadata.items()})
    write_npz(data / "points" / f"{sp_.label}.npz", arrays)


def _rebuild_spec(problem, rebuild):
    """The manifest's ``rebuild`` entry: the problem's registered rebuilders (base first, then
    each added function's), ``None`` where a piece has none; ``rebuild`` for a saved run."""
    if problem is not None:
        specs = problem.rebuild_specs()
        return None if specs is None else [spec.as_json() for spec in specs]
    return rebuild


def remove_stale_files(folder: Path, keep: str) -> None:
    """Remove every data folder of ``folder`` but ``keep``, the schema-1 files of a run
    written there before and temporary files left by a killed process.  A link is removed,
    never followed."""
    try:
        entries = list(Path(folder).iterdir())
    except OSError as exc:
        raise write_error(Path(folder), exc) from None
    for entry in entries:
        stale = (entry.name != keep and _DATA.fullmatch(entry.name)) or entry.name in ("branch.npz", "points") \
            or (entry.name.startswith(".") and entry.name.endswith(".tmp"))
        if not stale:
            continue
        try:
            if entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry)
            else:
                entry.unlink()
        except OSError as exc:
            raise write_error(entry, exc) from None


def save_branch(folder: Path, branch: Branch, problem: Problem | None = None, rebuild=None,
                parameters=None) -> None:
    """Write a whole branch into the run folder ``folder`` (replacing what was there).

    The points go into one chunk of a fresh data folder, the manifest is committed by
    renaming it into place, and the files of the previous contents are removed afterwards.
    """
    folder = Path(folder)
    data = "data-" + secrets.token_hex(6)
    chunks = []
    if branch.n_points:
        write_npz(folder / data / "chunk-000001.npz",
                  _chunk_arrays(branch.columns, list(branch.solutions), np.arange(branch.n_points)))
        chunks.append(["chunk-000001.npz", branch.n_points])
    for sp_ in branch.special_points:
        _write_point(folder / data, sp_)
    write_json(folder / "run.json", _manifest(
        name=branch.name, problem=branch.problem, active=branch.active,
        parameters=list(problem.parameters) if problem is not None else list(parameters or ()),
        status=branch.status, ends=branch.ends, message=branch.message, parent=branch.parent,
        n_points=branch.n_points, settings=branch.settings, rebuild=_rebuild_spec(problem, rebuild),
        data=data, chunks=chunks, specials=branch.special_points))
    remove_stale_files(folder, data)


def load_branch(folder: Path) -> Branch:
    """Read the last committed save of the run in ``folder`` (schema 2 or 1).

    A writer may replace the run while it is read (a new save removes nothing, but an
    overwrite removes the old data folder): the read is then retried on the new manifest.
    """
    folder = Path(folder)
    for attempt in range(5):
        manifest = read_json(inside(folder, folder / "run.json"))
        try:
            if manifest["schema"] == 1:
                return _load_schema_1(folder, manifest)
            return _load(folder, manifest)
        except StorageError:
            try:
                changed = read_json(folder / "run.json") != manifest
            except StorageError:
                changed = False
            if not changed or attempt == 4:
                raise
    raise AssertionError("unreachable")  # the loop returns or raises


def _required_fields(folder: Path, manifest: dict, keys) -> None:
    for key in keys:
        if key not in manifest:
            raise StorageError(f"{folder / 'run.json'}: missing field {key!r}; the manifest was edited")


def _load(folder: Path, manifest: dict) -> Branch:
    where = folder / "run.json"
    _required_fields(folder, manifest, ("name", "problem", "active", "status", "message",
                                        "special_points", "data", "chunks", "n_points"))
    data = manifest["data"]
    if not (isinstance(data, str) and _DATA.fullmatch(data)):
        raise StorageError(f"{where}: field 'data' = {data!r} is not a data folder name; the manifest was edited")
    chunks = manifest["chunks"]
    if not isinstance(chunks, list) or not all(
            isinstance(c, list) and len(c) == 2 and isinstance(c[0], str) and _CHUNK.fullmatch(c[0])
            and isinstance(c[1], int) for c in chunks):
        raise StorageError(f"{where}: field 'chunks' = {chunks!r} is not a list of [chunk file, points]")
    solutions, orders, parts = [], [], []
    for file, count in chunks:
        path = folder / data / file
        arrays = read_npz(inside(folder, path), required=("offsets", "solutions", "order"))
        offsets, flat, order = arrays.pop("offsets"), arrays.pop("solutions"), arrays.pop("order")
        if offsets.ndim != 1 or offsets.size != count + 1 or offsets[-1] != flat.size or order.shape != (count,):
            raise StorageError(f"{path}: holds {offsets.size - 1} points with {flat.size} values, "
                               f"the manifest says {count} points; the files do not belong together")
        columns = {k[4:]: v for k, v in arrays.items() if k.startswith("col:")}
        for name, col in columns.items():
            if col.shape[:1] != (count,):
                raise StorageError(f"{path}: column {name!r} has {col.shape[:1]} rows for {count} points")
        solutions.extend(flat[a:b] for a, b in zip(offsets[:-1], offsets[1:]))
        orders.append(order)
        parts.append((columns, count))
    perm = np.argsort(np.concatenate(orders), kind="stable") if orders else np.zeros(0, dtype=int)
    solutions = tuple(solutions[k] for k in perm)
    columns = {k: v[perm] for k, v in _concatenate_columns(parts).items()}
    _check_consistent(folder, manifest, solutions, columns, "the chunks of " + data)
    specials = _special_points(folder, manifest, folder / data / "points")
    parent = manifest.get("parent")
    return Branch(name=manifest["name"], problem=manifest["problem"], active=tuple(manifest["active"]),
                  columns=columns, solutions=solutions, special_points=tuple(specials),
                  status=manifest["status"], message=manifest["message"],
                  parent=tuple(parent) if parent else None, settings=manifest.get("settings", {}),
                  ends=tuple(manifest.get("ends") or ()), recipe=manifest.get("recipe"))


def _concatenate_columns(parts) -> dict:
    """Join the columns of consecutive chunks; a column missing from a chunk or narrower there
    is padded with NaN (as :func:`contcore.branch.stack_columns` pads ragged points)."""
    names = []
    for cols, _ in parts:
        names.extend(k for k in cols if k not in names)
    out = {}
    for name in names:
        present = [cols[name] for cols, _ in parts if name in cols]
        if len(present) == len(parts) and len({a.shape[1:] for a in present}) == 1:
            out[name] = np.concatenate(present)
            continue
        dtype = np.result_type(*present, np.float64)
        width = max((a.shape[1] if a.ndim > 1 else 1) for a in present)
        vector = any(a.ndim > 1 for a in present)
        pieces = []
        for cols, count in parts:
            piece = np.full((count, width), np.nan, dtype=dtype)
            if name in cols:
                arr = cols[name].reshape(count, -1)
                piece[:, : arr.shape[1]] = arr
            pieces.append(piece if vector else piece[:, 0])
        out[name] = np.concatenate(pieces)
    return out


def _special_points(folder: Path, manifest: dict, points: Path) -> list:
    specials = []
    for entry in manifest["special_points"]:
        try:
            label = int(entry["label"])
            kind, index, params = str(entry["type"]), int(entry["index"]), dict(entry["params"])
        except (KeyError, TypeError, ValueError) as exc:
            raise StorageError(f"{folder / 'run.json'}: malformed special point {entry!r} ({exc})") from None
        pt = read_npz(inside(folder, points / f"{label}.npz"), required=("u", "tangent"))
        cols = {k[4:]: v for k, v in pt.items() if k.startswith("col:")}
        specials.append(SpecialPoint(
            label=label, kind=kind, index=index, u=pt["u"], tangent=pt["tangent"], params=params,
            columns=cols, metadata={k[5:]: v for k, v in pt.items() if k.startswith("meta:")},
            direction=int(entry.get("direction", 1)), step=float(entry.get("step", np.nan)),
            uncertainty=float(entry.get("uncertainty", np.nan)),
        ))
    return specials


def _load_schema_1(folder: Path, manifest: dict) -> Branch:
    """A run of schema 1: ``branch.npz`` (all points) and ``points/<label>.npz``.

    Schema 1 wrote ``ok`` from a run's first step and ``interrupted`` for a signal; the
    latter is read as ``stopped``.
    """
    _required_fields(folder, manifest, ("name", "problem", "active", "status", "message", "special_points"))
    arrays = read_npz(inside(folder, folder / "branch.npz"), required=("offsets", "solutions"))
    offsets = arrays.pop("offsets")
    flat = arrays.pop("solutions")
    if offsets.ndim != 1 or offsets[-1] != flat.size:
        raise StorageError(f"{folder / 'branch.npz'}: solution offsets do not match the stored solutions")
    solutions = tuple(flat[a:b] for a, b in zip(offsets[:-1], offsets[1:]))
    columns = {k[4:]: v for k, v in arrays.items() if k.startswith("col:")}
    _check_consistent(folder, manifest, solutions, columns, folder / "branch.npz")
    specials = _special_points(folder, manifest, folder / "points")
    status, ends = manifest["status"], ()
    if status == "interrupted":
        status, ends = "stopped", ("SIGTERM" if "SIGTERM" in manifest["message"] else "SIGINT",)
    parent = manifest.get("parent")
    return Branch(name=manifest["name"], problem=manifest["problem"], active=tuple(manifest["active"]),
                  columns=columns, solutions=solutions, special_points=tuple(specials),
                  status=status, message=manifest["message"], ends=ends,
                  parent=tuple(parent) if parent else None, settings=manifest.get("settings", {}))


def _check_consistent(folder: Path, manifest: dict, solutions, columns, source) -> None:
    """Raise :class:`StorageError` when ``run.json`` and the stored points disagree."""
    n = len(solutions)
    where = folder / "run.json"
    if manifest.get("n_points", n) != n:
        raise StorageError(f"{where}: says n_points = {manifest.get('n_points')!r} but "
                           f"{source} hold {n} solutions; the files do not belong together")
    for name, col in columns.items():
        if col.shape[:1] != (n,):
            raise StorageError(f"{source}: column {name!r} has {col.shape[:1]} rows for {n} points")
    active = manifest["active"]
    if not (isinstance(active, list) and all(isinstance(a, str) for a in active)):
        raise StorageError(f"{where}: field 'active' = {active!r} is not a list of parameter names")
    if not isinstance(manifest["special_points"], list):
        raise StorageError(f"{where}: field 'special_points' is not a list")
    for entry in manifest["special_points"]:
        index = entry.get("index") if isinstance(entry, dict) else None
        if not isinstance(index, int) or not 0 <= index < max(n, 1):
            raise StorageError(f"{where}: special point {entry!r} has index {index!r} outside the {n} points")


def convert_study(source, target) -> Study:
    """Copy every run and the graph of the study ``source`` (any readable schema) into a new
    study ``target`` in the current format; ``source`` is not changed."""
    old = Study(source)
    if os.path.lexists(Path(target) / "study.json"):
        raise ProblemSpecError(f"convert_study: {target} already holds a study; pass a new folder")
    new = Study(target)
    with new.writing():
        for name in old.runs:
            manifest = old.manifest(name)
            save_branch(new._run_dir(name), old.load(name), None, manifest.get("rebuild"),
                        manifest.get("parameters"))
        new.graph = old.graph.copy()
        for name in new.graph.nodes:
            new.graph.nodes[name]["status"] = new.manifest(name)["status"]
        new._write_index()
    return new


# -- signals ---------------------------------------------------------------------------
def _raise_terminated(signum, frame):
    raise RunTerminated("SIGTERM")


def _in_main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


def _install_run_handlers():
    """SIGTERM raises :class:`RunTerminated` during a run (it is saved, then re-raised);
    SIGXFSZ (a file-size limit) is ignored so that the write fails with an error the run
    records, instead of killing the process mid-save."""
    if not _in_main_thread():
        return None
    previous = {signal.SIGTERM: signal.signal(signal.SIGTERM, _raise_terminated)}
    if hasattr(signal, "SIGXFSZ"):
        previous[signal.SIGXFSZ] = signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    return previous


def _restore_handlers(previous):
    for signum, handler in (previous or {}).items():
        signal.signal(signum, handler if handler is not None else signal.SIG_DFL)


@contextlib.contextmanager
def _deferred_signals():
    """Hold SIGINT and SIGTERM while a save commits; the list yielded collects them."""
    received: list = []
    if not _in_main_thread():
        yield received
        return
    previous = {s: signal.signal(s, lambda signum, frame: received.append(signum))
                for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield received
    finally:
        _restore_handlers(previous)


def _raise_deferred(received) -> None:
    if signal.SIGINT in received:
        raise KeyboardInterrupt
    if signal.SIGTERM in received:
        raise RunTerminated("SIGTERM")
