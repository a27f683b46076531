"""The periodic-orbit interface and its Floquet test (``contcore_model.periodic_orbit_method``).

A toy method whose multipliers are closed-form functions of one parameter ``a`` checks the
wiring into the kernel: the events are located where a multiplier crosses the unit circle.
"""

import numpy as np
import pytest

from contcore import Settings, continuation
from contcore.problem import ProblemBuilder
from contcore_model.periodic_orbit_method import PeriodicOrbitMethod


class _Toy(PeriodicOrbitMethod):
    """Multipliers ``a e^{+-0.3 i}`` (NS at ``a = 1``) and ``-a / 1.2`` (PD at ``a = 1.2``)."""

    method = "toy"

    def multipliers(self, v):
        a = v[0]
        return np.array([a * np.exp(0.3j), a * np.exp(-0.3j), -a / 1.2])

    def period(self, v):
        return 2 * np.pi

    def initial_state(self, v):
        return np.array([v[0]])


def test_a_method_missing_part_of_the_checklist_cannot_be_built():
    class Partial(PeriodicOrbitMethod):
        def multipliers(self, v):
            return np.zeros(0)

    with pytest.raises(TypeError, match="initial_state.*period|period.*initial_state"):
        Partial()


def test_the_shared_floquet_test_locates_the_crossings_of_any_method():
    b = ProblemBuilder(name="toy")
    ia = b.add_unknowns("a", [0.5])
    b.add_parameters(("a",), ia)
    _Toy().add_floquet_test(b, "toy.floquet", ia)
    branch = continuation(b.build(), ("a",), bounds={"a": (0.5, 1.5)},
                          settings=Settings(h0=0.05, hmax=0.05, directions=(1,)))
    assert [p.params["a"] for p in branch.special("NS")] == pytest.approx([1.0], abs=1e-8)
    assert [p.params["a"] for p in branch.special("PD")] == pytest.approx([1.2], abs=1e-8)
    assert list(branch.columns["n_unstable"][[0, -1]]) == [0, 3]
