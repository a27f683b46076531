"""contcore_ssm: spectral-submanifold reduction of forced mechanical systems."""

from contcore_ssm.mechanical_system import HarmonicForcing, MechanicalSystem, PolynomialTensor

__all__ = ["HarmonicForcing", "MechanicalSystem", "PolynomialTensor"]
