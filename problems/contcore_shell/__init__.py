"""contcore_shell: the finite-element shallow shell of the paper (Sect. 5, Appendix C).

A cylindrical panel of flat triangular facets (ANDES membrane with drilling rotations,
Allman plate bending, lumped mass with rotational inertia), von Karman strains per facet,
assembled into sparse ``M, C, K`` and quadratic/cubic force tensors.
"""

from contcore_shell.fe_model import ShellFEModel
from contcore_shell.mesh import PanelMesh, cylindrical_panel
from contcore_shell.rayleigh_damping import modal_damping_ratios, rayleigh_coefficients
from contcore_shell.rise_tuning import frequency_ratio, tune_rise
from contcore_shell.shell_model import ShellParameters, ShellSystem, shell, shell_fe_model

__all__ = [
    "PanelMesh",
    "ShellFEModel",
    "ShellParameters",
    "ShellSystem",
    "cylindrical_panel",
    "frequency_ratio",
    "modal_damping_ratios",
    "rayleigh_coefficients",
    "shell",
    "shell_fe_model",
    "tune_rise",
]
