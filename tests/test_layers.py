"""The package's import layers, checked on the source: a lower layer never imports a higher one.

Every module under ``src/wavebody`` is parsed (nothing is imported) and each of its imports of a
wavebody module, at module level or inside a function, is compared with the layer order below.
Imports under ``if TYPE_CHECKING:`` are exempt (they never run). ``from wavebody import name``
is resolved through the package's lazy front-door table (``wavebody._EXPORTS``) to the module
that really provides the name, and ``importlib.import_module("wavebody...")`` with a literal
name counts as an import.

Modules of the same layer may import one another. A known exception is listed in ``ALLOWED``
with the reason it is tolerated; any other upward import fails, naming the importing module, the
imported one and the two layers.
"""

from __future__ import annotations

import ast
import functools
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "wavebody"

# Lowest first. A module belongs to the layer of the longest prefix listed here.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("wavebody", "wavebody._numba", "wavebody.errors", "wavebody.dofs", "wavebody.modes", "wavebody.options",
     "wavebody.validation"),
    ("wavebody.waves",),
    ("wavebody.mesh",),
    ("wavebody.green",),
    ("wavebody.body", "wavebody.bodies", "wavebody.hydrostatics"),
    ("wavebody.bem",),
    ("wavebody.post", "wavebody.motion", "wavebody.checks"),
    ("wavebody.dataset",),
    ("wavebody.io", "wavebody.plots"),
    # the sweep writes its parts through io's atomic writer and builds datasets
    ("wavebody.sweep",),
    # the front door: solve() runs a sweep and returns a dataset
    ("wavebody.api", "wavebody.api_bodies", "wavebody.front_steps", "wavebody.floating_body", "wavebody.field"),
    ("wavebody.cli",),
)

# (importer, imported) -> why this upward import is tolerated for now. Each entry must still
# occur: a fixed one has to be removed from here (see test_allow_list_is_current).
ALLOWED: dict[tuple[str, str], str] = {
    ("wavebody.validation", "wavebody.mesh.mesh"):
        "the input checks take and return Mesh objects (mesh_for_solve, zero_area_panels)",
    ("wavebody.validation", "wavebody.mesh.quality"):
        "mesh_for_solve runs the mesh check (check_mesh) and refuses its findings that spoil a solve",
    ("wavebody.validation", "wavebody.mesh.quality.geometry"):
        "zero_area_panels uses the mesh check's area threshold AREA_RTOL, so both refuse the same panels",
    ("wavebody.body", "wavebody.motion"):
        "a body's mass matrix is built by motion.rigid_body_mass_matrix / inertia_from_radii_of_gyration",
}


@dataclass(frozen=True)
class Import:
    importer: str
    imported: str
    line: int


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def layer_of(module: str) -> int:
    best, rank = -1, None
    for index, prefixes in enumerate(LAYERS):
        for prefix in prefixes:
            if (module == prefix or module.startswith(prefix + ".")) and len(prefix) > best:
                best, rank = len(prefix), index
    if rank is None:
        raise AssertionError(f"{module} is in no layer of tests/test_layers.py: add it to LAYERS")
    return rank


def _front_door() -> dict[str, str]:
    """``wavebody``'s lazily exported names -> the module providing each (read from the source)."""
    tree = ast.parse((PACKAGE / "__init__.py").read_text(encoding="utf-8"))
    for node in tree.body:
        target = node.targets[0] if isinstance(node, ast.Assign) else getattr(node, "target", None)
        if isinstance(target, ast.Name) and target.id == "_EXPORTS":
            exports = ast.literal_eval(node.value)
            return {name: module for name, (module, _attribute) in exports.items()}
    return {}


FRONT_DOOR = _front_door()
MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _resolve_from(module: str, is_package: bool, node: ast.ImportFrom) -> list[str]:
    if node.level:
        base = module.split(".") if is_package else module.split(".")[:-1]
        base = base[: len(base) - (node.level - 1)]
        target = ".".join(base + ([node.module] if node.module else []))
    else:
        target = node.module or ""
    if not (target == "wavebody" or target.startswith("wavebody.")):
        return []
    names = []
    for alias in node.names:
        submodule = f"{target}.{alias.name}"
        if submodule in MODULES:
            names.append(submodule)
        elif target == "wavebody" and alias.name in FRONT_DOOR:
            names.append(FRONT_DOOR[alias.name])
        else:
            names.append(target)
    return names


@functools.cache
def _parsed(path: Path) -> ast.Module:
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def imports_of(module: str) -> list[Import]:
    """Every wavebody import in ``module``'s source, except those under ``if TYPE_CHECKING:``."""
    path = MODULES[module]
    is_package = path.name == "__init__.py"
    found: list[Import] = []

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.Import):
            found.extend(Import(module, a.name, node.lineno) for a in node.names
                         if a.name == "wavebody" or a.name.startswith("wavebody."))
        elif isinstance(node, ast.ImportFrom):
            found.extend(Import(module, name, node.lineno) for name in _resolve_from(module, is_package, node))
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
              and node.func.attr == "import_module" and node.args
              and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)
              and node.args[0].value.startswith("wavebody.")):
            found.append(Import(module, node.args[0].value, node.lineno))
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(_parsed(path))
    return list(dict.fromkeys(found))


def _layer_names(rank: int) -> str:
    return " / ".join(p.removeprefix("wavebody.") for p in LAYERS[rank])


def upward_imports() -> list[tuple[Import, int, int]]:
    bad = []
    for module in MODULES:
        for imp in imports_of(module):
            low, high = layer_of(module), layer_of(imp.imported)
            if high > low:
                bad.append((imp, low, high))
    return bad


def test_the_scan_sees_the_package():
    # a scan that finds nothing would pass every rule: the solver's own imports must be seen
    assert len(MODULES) > 50
    imported = {imp.imported for imp in imports_of("wavebody.bem.prepare")}
    assert any(name.startswith("wavebody.green") for name in imported)
    assert FRONT_DOOR["solve"] == "wavebody.api"


def test_every_module_has_a_layer():
    for module in MODULES:
        layer_of(module)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_upward_import(module):
    problems = []
    for imp in imports_of(module):
        low, high = layer_of(module), layer_of(imp.imported)
        if high > low and (module, imp.imported) not in ALLOWED:
            problems.append(
                f"{module} (line {imp.line}) imports {imp.imported}: layer '{_layer_names(low)}' "
                f"must not import the higher layer '{_layer_names(high)}'")
    assert not problems, "\n".join(problems)


def test_allow_list_is_current():
    seen = {(imp.importer, imp.imported) for imp, _low, _high in upward_imports()}
    stale = sorted(set(ALLOWED) - seen)
    assert not stale, f"allowed upward imports that no longer occur (remove them from ALLOWED): {stale}"


def test_the_rule_catches_an_upward_import(tmp_path, monkeypatch):
    # the checker itself: a mesh module importing the solver is reported, a TYPE_CHECKING one is not
    fake = tmp_path / "wavebody" / "mesh"
    fake.mkdir(parents=True)
    (fake / "bad.py").write_text(
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n    from wavebody.cli import main\n"
        "def f():\n    from ..bem import assembly\n    return assembly\n", encoding="utf-8")
    monkeypatch.setitem(MODULES, "wavebody.mesh.bad", fake / "bad.py")
    found = imports_of("wavebody.mesh.bad")
    assert [imp.imported for imp in found] == ["wavebody.bem.assembly"]
    assert layer_of("wavebody.bem.assembly") > layer_of("wavebody.mesh.bad")
