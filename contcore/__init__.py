"""contcore: numerical continuation and bifurcation analysis of nonlinear vibrations."""

from contcore.hookspecs import hookimpl

__version__ = "0.1.0"

__all__ = ["hookimpl", "__version__"]
