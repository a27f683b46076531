"""contcore: numerical continuation and bifurcation analysis of nonlinear vibrations.

The kernel: problems of zero, monitor and test functions (:mod:`contcore.problem`), the
1-D atlas (:mod:`contcore.atlas`), branches and labelled points (:mod:`contcore.branch`),
studies on disk with their branch graph (:mod:`contcore.study`), and the plugin manager.
"""

from contcore.atlas import Continuation, Settings, continuation
from contcore.branch import Branch, Point, SpecialPoint
from contcore.errors import (
    ContcoreError,
    ConvergenceError,
    PluginError,
    ProblemSpecError,
    StartPointError,
    StorageError,
    StudyLockedError,
)
from contcore.hookspecs import hookimpl
from contcore.plugin_manager import get_plugin_manager
from contcore.problem import Problem, ProblemBuilder, TestResult
from contcore.special_points import PointType
from contcore.study import Study, load_branch

__version__ = "0.1.0"

__all__ = [
    "Branch", "ContcoreError", "Continuation", "ConvergenceError", "PluginError", "Point",
    "PointType", "Problem", "ProblemBuilder", "ProblemSpecError", "Settings", "SpecialPoint",
    "StartPointError", "StorageError", "Study", "StudyLockedError", "TestResult", "__version__", "continuation",
    "get_plugin_manager", "hookimpl", "load_branch",
]
