"""Importing the packages is cheap: heavy dependencies load on first use of what needs them."""

import importlib
import subprocess
import sys

import pytest

PACKAGES = ("contcore", "contcore_po", "contcore_po.collocation", "contcore_ep")


def test_import_loads_no_heavy_dependency():
    code = ("import sys, contcore, contcore_po; "
            "print(' '.join(m for m in ('matplotlib', 'networkx', 'scipy.sparse', 'scipy.linalg', "
            "'scipy.integrate') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


@pytest.mark.parametrize("package", PACKAGES)
def test_every_export_resolves(package):
    module = importlib.import_module(package)
    for name in module.__all__:
        assert getattr(module, name) is not None
    assert set(module.__all__) <= set(dir(module))


def test_unknown_attribute_is_an_attribute_error():
    import contcore

    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        contcore.no_such_name  # noqa: B018
    assert contcore.atlas.Continuation is contcore.Continuation


def test_export_named_like_its_module_stays_the_export():
    import contcore_po.periodic_orbit  # noqa: F401  (the import sets the package attribute)
    from contcore_po import periodic_orbit

    assert callable(periodic_orbit) and periodic_orbit.__module__ == "contcore_po.periodic_orbit"
