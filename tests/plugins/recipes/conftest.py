"""Shared two-dof studies for the recipe tests (O(3), eps = 0.01, a short FRC-QO from HB1)."""

import attrs
import pytest

from contcore import Study
from contcore_oscillators.two_dof import two_dof
from contcore_recipes import frc_po, frc_qo
from contcore_recipes.frc import QO_SETTINGS
from contcore_ssm import reduce


@pytest.fixture(scope="session")
def rom3():
    return reduce(two_dof(), master=(0, 1), order=3, resonance=(1, 2))


@pytest.fixture(scope="session")
def qo_study(tmp_path_factory, rom3):
    """FRC-PO and the first 150 steps of FRC-QO from HB1: SN (label 2), SN (3) and PD (4)."""
    study = Study(tmp_path_factory.mktemp("recipes_qo"), save_every=1000)
    frc_po(study, rom3, (0.7, 1.1))
    frc_qo(study, rom3, "frc_po", ntst=40, settings=attrs.evolve(QO_SETTINGS, max_steps=150))
    return study
