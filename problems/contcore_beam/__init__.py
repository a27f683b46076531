"""contcore_beam: Galerkin model of the pinned-pinned shallow curved beam (paper Sect. 4)."""

from contcore_beam.curvature_tuning import crossing_a0, linear_frequencies, tune_a0
from contcore_beam.curved_beam import BeamParameters, beam, nonlinear_tensors

__all__ = ["BeamParameters", "beam", "crossing_a0", "linear_frequencies", "nonlinear_tensors", "tune_a0"]
