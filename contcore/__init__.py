"""contcore: numerical continuation and bifurcation analysis of nonlinear vibrations.

The kernel: problems of zero, monitor and test functions (:mod:`contcore.problem`), the
1-D atlas (:mod:`contcore.atlas`: a fixed :mod:`~contcore.run_spec`, a mutable
:mod:`~contcore.atlas_state`, the :mod:`~contcore.extended_system` it continues), branches
and labelled points (:mod:`contcore.branch`), studies on disk with their branch graph
(:mod:`contcore.study`), restarts from any label (:mod:`contcore.restart`), and the plugin
manager.
"""

from contcore.lazy_exports import lazy_exports

__version__ = "0.1.0"

_EXPORTS = {
    "Continuation": "contcore.atlas",
    "AtlasState": "contcore.atlas_state",
    "ExtendedSystem": "contcore.extended_system",
    "RunSpec": "contcore.run_spec",
    "Settings": "contcore.settings",
    "continuation": "contcore.atlas",
    "Branch": "contcore.branch",
    "CurveStart": "contcore.curve_start",
    "Point": "contcore.branch",
    "SpecialPoint": "contcore.branch",
    "ContcoreError": "contcore.errors",
    "ConvergenceError": "contcore.errors",
    "PluginError": "contcore.errors",
    "ProblemSpecError": "contcore.errors",
    "StartPointError": "contcore.errors",
    "StorageError": "contcore.errors",
    "StudyLockedError": "contcore.errors",
    "hookimpl": "contcore.hookspecs",
    "get_plugin_manager": "contcore.plugin_manager",
    "Problem": "contcore.problem",
    "ProblemBuilder": "contcore.problem",
    "TestResult": "contcore.problem",
    "PointType": "contcore.special_points",
    "Study": "contcore.study",
    "load_branch": "contcore.study",
}

__all__ = [
    "AtlasState", "Branch", "ContcoreError", "CurveStart", "Continuation", "ConvergenceError", "ExtendedSystem",
    "PluginError", "Point", "PointType", "Problem", "ProblemBuilder", "ProblemSpecError", "RunSpec",
    "Settings", "SpecialPoint",
    "StartPointError", "StorageError", "Study", "StudyLockedError", "TestResult", "__version__", "continuation",
    "get_plugin_manager", "hookimpl", "load_branch",
]

__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
