"""The stages as packages, in order: a module imports only its own package and the
packages before it (generator/README.md). Read from the source, imports inside
functions included."""

from __future__ import annotations

import ast

import pytest

from conftest import ROOT

PACKAGE = ROOT / "generator"
# Each layer may import itself and the layers before it.
LAYERS = [
    {"generator", "errors", "files", "output"},     # the root's __version__, errors, file I/O
    {"spec"},
    {"algebra"},
    {"derive"},
    {"routines"},
    {"emit"},
    {"formulas"},
    {"stack"},
    {"pipeline"},
    {"commands"},
    {"cli", "__main__"},
]
LAYER = {name: k for k, names in enumerate(LAYERS) for name in names}


def _modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        yield path, parts


def _unit(parts: tuple[str, ...]) -> str:
    """The layer unit of a module below generator/: its package, or itself at the top."""
    if not parts or parts == ("__init__",):
        return "generator"
    return parts[0]


def _imports(path, parts):
    """(line, imported module's parts below generator) for every import of kinegen."""
    package = list(parts[:-1]) if parts[-1] != "__init__" else list(parts[:-1])
    tree = ast.parse(path.read_text(), str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - (node.level - 1)] if node.level > 1 else package
                target = base + (node.module.split(".") if node.module else [])
                if node.module is None:       # from . import a, b: each a module or a name
                    for alias in node.names:
                        yield node.lineno, tuple(target + [alias.name])
                else:
                    yield node.lineno, tuple(target)
            elif node.module and node.module.split(".")[0] == "generator":
                yield node.lineno, tuple(node.module.split(".")[1:])
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "generator":
                    yield node.lineno, tuple(alias.name.split(".")[1:])


def test_every_module_belongs_to_a_layer():
    units = {_unit(parts) for _, parts in _modules()}
    assert units <= set(LAYER), units - set(LAYER)


def test_a_module_imports_only_its_own_layer_and_those_before_it():
    upward = []
    for path, parts in _modules():
        own = LAYER[_unit(parts)]
        for line, target in _imports(path, parts):
            unit = _unit(target) if target and target != ("__version__",) else "generator"
            if unit in LAYER and LAYER[unit] > own:
                upward.append(f"{path.relative_to(ROOT)}:{line} imports {'.'.join(target)}")
    assert not upward


@pytest.mark.parametrize("package", ["spec", "algebra", "derive", "routines", "emit", "formulas",
                                     "commands"])
def test_each_stage_package_says_what_it_owns(package):
    doc = ast.get_docstring(ast.parse((PACKAGE / package / "__init__.py").read_text()))
    assert doc and "Imports" in doc


def test_the_layer_check_sees_an_upward_import(tmp_path):
    """The check itself: an import of emit from derive is found."""
    module = tmp_path / "bad.py"
    module.write_text("from ..emit import casadi\n\ndef f():\n    from ..pipeline import run\n")
    found = [target for _, target in _imports(module, ("derive", "bad"))]
    assert found == [("emit",), ("pipeline",)]


def test_every_package_is_installed():
    """Regression: the derive/ik package was left out of pyproject's package list,
    so `pip install .` (not editable) had no generator.derive.ik and every command
    failed. Every directory of generator/ with an __init__.py must be listed."""
    import tomllib
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "generator").rglob("__init__.py")}
    assert found - listed == set()
