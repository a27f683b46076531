"""The import graph between contcore's packages, and its description in docs/concepts.md.

Every module of the kernel, the plugins and the problem packages is parsed (``ast``: every
``import`` and ``from ... import``, at module level or inside a function) and each import of
another project package is an edge ``importer -> imported``.  The layers, from the bottom:

* the kernel ``contcore`` imports no other project package;
* the model layer ``contcore_model`` imports only the kernel;
* the plugins (toolboxes) import only the kernel and the model layer: never another plugin,
  the analyses layer or a problem package (a toolbox built on another's numerics holds them,
  as ``contcore_po`` holds its collocation in ``contcore_po.collocation``; a toolbox that
  leaves another's run reads the run's saved data through the kernel);
* the analyses layer ``contcore_recipes`` imports the kernel, the model layer and any plugin,
  never a problem package;
* problem packages import the kernel, the model layer and plugins, never another problem
  package nor the analyses layer (they declare their defaults through the
  ``contcore_problem_defaults`` hook and the analyses layer registers its recipes for them).
"""

from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "concepts.md"

KERNEL = "contcore"
MODEL = "contcore_model"
ANALYSES = "contcore_recipes"
PLUGINS = {"contcore_dynamics", "contcore_ep", "contcore_hb", "contcore_po", "contcore_ssm"}
PROBLEMS = {"contcore_beam", "contcore_oscillators", "contcore_shell"}

def _packages() -> dict:
    """``{package: directory}`` of the kernel, every plugin and every problem package."""
    found = {KERNEL: ROOT / KERNEL}
    for base in ("plugins", "problems"):
        for directory in sorted((ROOT / base).iterdir()):
            if (directory / "__init__.py").exists():
                found[directory.name] = directory
    return found


def _imported(tree: ast.AST) -> set:
    """Top-level names of the absolute imports in a module (relative imports stay in the package)."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def import_edges() -> dict:
    """``{(importer, imported): [module paths]}`` between the project's packages."""
    packages = _packages()
    edges = defaultdict(list)
    for package, directory in packages.items():
        for path in sorted(directory.rglob("*.py")):
            for name in _imported(ast.parse(path.read_text(), filename=str(path))):
                if name in packages and name != package:
                    edges[(package, name)].append(str(path.relative_to(ROOT)))
    return dict(edges)


def allowed(importer: str, imported: str) -> bool:
    """Whether the layering allows ``importer -> imported`` (module docstring)."""
    if importer == KERNEL:
        return False
    if importer == MODEL:
        return imported == KERNEL
    below = {KERNEL, MODEL}
    if importer in PLUGINS:
        return imported in below
    if importer in (ANALYSES, *PROBLEMS):
        return imported in below | PLUGINS
    return False


@pytest.fixture(scope="module")
def edges():
    return import_edges()


def test_every_package_has_a_layer():
    unknown = set(_packages()) - {KERNEL, MODEL, ANALYSES} - PLUGINS - PROBLEMS
    assert not unknown, f"new packages {sorted(unknown)}: give them a layer here and in docs/concepts.md"


def test_every_import_follows_the_layering(edges):
    bad = {edge: modules for edge, modules in edges.items() if not allowed(*edge)}
    assert not bad, "imports against the layering (docs/concepts.md, 'Import graph'): " + "; ".join(
        f"{a} -> {b} in {', '.join(modules)}" for (a, b), modules in sorted(bad.items()))


def _doc_section() -> str:
    import re

    match = re.search(r"^## Import graph\n(.*?)(?=^## |\Z)", DOC.read_text(), flags=re.S | re.M)
    assert match, "docs/concepts.md has no section '## Import graph'"
    return match.group(1)


@pytest.mark.parametrize("layer, packages", [("plugins", PLUGINS), ("problems", PROBLEMS)])
def test_the_documented_graph_names_every_package_of_a_layer(layer, packages):
    import re

    line = re.search(rf"{layer} \(([^)]*)\)", _doc_section())
    assert line, f"the diagram in docs/concepts.md has no '{layer} (...)' box"
    assert set(re.findall(r"contcore_\w+", line.group(1))) == packages
