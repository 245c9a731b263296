"""Imports run one way: cli -> studies (check, simulate, workspace, control, identification, and bench, which
composes ``icaro bench`` of theirs) -> (validation, codegen, the I.Ca.Ro. tenant icaro_robot) -> (paper, multibody)
-> params and the private helpers; the paper's model and the engines never import each other; and
no two modules of a package import each other in a circle (lazy imports inside functions count)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import icaro

ROOT = Path(icaro.__file__).resolve().parent

LAYER = {"cli": 4, "bench": 3, "check": 3, "simulate": 3, "workspace": 3, "control": 3, "identification": 3,
         "validation": 2, "codegen": 2, "icaro_robot": 2, "paper": 1,
         "multibody": 1}
"""Layer of each top part of the package; everything else (params, errors, _files, ...) is 0."""


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    """The icaro modules ``path`` imports, anywhere in it, relative imports resolved."""
    name = _module_name(path)
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith("icaro"))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod.startswith("icaro"):
                out.add(mod)
                out.update(f"{mod}.{a.name}" for a in node.names)
    return out


MODULES = {_module_name(p): p for p in ROOT.rglob("*.py")}


def _resolve(target: str) -> str | None:
    """The module a dotted import name refers to (``icaro.paper.inverse_dynamics`` -> ``icaro.paper``)."""
    while target and target not in MODULES:
        target = target.rpartition(".")[0]
    return target or None


def _layer(module: str) -> int:
    parts = module.split(".")
    return LAYER.get(parts[1], 0) if len(parts) > 1 else 0


GRAPH = {m: {r for t in _imports(p) if (r := _resolve(t)) and r != m} for m, p in MODULES.items()}


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_point_down(module):
    for target in GRAPH[module]:
        if target == "icaro":
            continue
        assert _layer(target) <= _layer(module), f"{module} (layer {_layer(module)}) imports {target} (layer {_layer(target)})"
        if _layer(module) == 1 and _layer(target) == 1:
            assert module.split(".")[1] == target.split(".")[1], f"{module} imports {target}"


def test_no_import_cycles_within_a_package():
    def package(m):
        return m.rpartition(".")[0] if not MODULES[m].name == "__init__.py" else m

    for start in MODULES:
        stack, seen = [(start, [start])], set()
        while stack:
            node, path = stack.pop()
            for nxt in GRAPH[node]:
                if nxt in ("icaro",) or MODULES[nxt].name == "__init__.py" or package(nxt) != package(start):
                    continue
                assert nxt != start, f"import cycle: {' -> '.join(path + [nxt])}"
                if nxt not in seen:
                    seen.add(nxt)
                    stack.append((nxt, path + [nxt]))


def test_only_the_command_line_parses_arguments():
    """Every parser is in the package icaro.cli; a command's module takes its typed options (issue 27)."""
    def imports_argparse(path: Path) -> bool:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import) and any(a.name.split(".")[0] == "argparse" for a in node.names):
                return True
            if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "argparse":
                return True
        return False

    parsing = sorted(m for m, p in MODULES.items() if imports_argparse(p))
    assert parsing and all(m == "icaro.cli" or m.startswith("icaro.cli.") for m in parsing), parsing
