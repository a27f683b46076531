"""contcore_oscillators: two coupled oscillators with a 1:2 internal resonance (paper Sect. 3)."""

from contcore_oscillators.two_dof import TwoDOFParameters, two_dof

__all__ = ["TwoDOFParameters", "two_dof"]
