"""The multibody side shares nothing with the paper's model: no module of icaro.multibody imports
icaro.paper (nor one engine another, nor the I.Ca.Ro. tenant), and no module of the tenant
icaro.icaro_robot but its ``--model`` example imports icaro.paper; checked on the source (ast) (on a
running process: tests/test_icaro_protocol.py)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from icaro.icaro_robot import engine as icaro_engine
import icaro.multibody as mb

PACKAGE_DIR = Path(mb.__file__).resolve().parent
ALLOWED_ICARO = ("icaro.params", "icaro.errors", "icaro._arrays", "icaro._files", "icaro._output", "icaro._rk4")


def _imports(path: Path) -> set[str]:
    """Absolute names of everything ``path`` imports (relative imports resolved)."""
    package = ["icaro"] + list(path.relative_to(PACKAGE_DIR.parent).parent.parts)
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)
    return out


def test_the_tenant_uses_no_paper_model_but_in_its_model_example():
    """icaro.icaro_robot (I.Ca.Ro.'s engine protocol on the generic adapters) imports icaro.paper only
    in paper_model.py, the ``icaro check --model`` example that is the paper's model."""
    tenant = PACKAGE_DIR.parent / "icaro_robot"
    modules = sorted(tenant.rglob("*.py"))
    assert {p.name for p in modules} >= {"__init__.py", "closure.py", "protocol.py", "pinocchio.py", "paper_model.py"}
    for path in modules:
        if path.name == "paper_model.py":
            continue
        engine = path.stem if path.stem in mb.ENGINES else None
        for name in _imports(path):
            assert not name.startswith("icaro.paper"), f"icaro_robot/{path.name} imports the paper model ({name})"
            for other in set(mb.ENGINES) - {engine}:  # I.Ca.Ro. on one engine touches no other
                if engine is not None:
                    assert not name.startswith((f"icaro.multibody.{other}", other, f"icaro.icaro_robot.{other}")), \
                        f"icaro_robot/{path.name} imports another engine ({name})"


def _engine_of(path: Path) -> str | None:
    rel = path.relative_to(PACKAGE_DIR).parts
    return rel[0] if len(rel) > 1 else None


def test_no_module_of_the_multibody_side_imports_the_paper_model():
    modules = sorted(PACKAGE_DIR.rglob("*.py"))
    assert {p.relative_to(PACKAGE_DIR).as_posix() for p in modules} >= {
        "__init__.py", "registry.py", "description.py", "pinocchio/tree.py", "pinocchio/constraints.py",
        "mujoco/spec.py", "drake/plant.py"}
    for path in modules:
        own = _engine_of(path)
        for name in _imports(path):
            if not (name == "icaro" or name.startswith("icaro.")):
                continue
            where = path.relative_to(PACKAGE_DIR)
            assert not name.startswith("icaro.paper"), f"{where} imports the paper model ({name})"
            if name.startswith(ALLOWED_ICARO):
                continue
            assert name.startswith("icaro.multibody"), f"{where} imports {name}"
            parts = name.split(".")
            other = parts[2] if len(parts) > 2 else None
            if other in mb.ENGINES and own is not None:
                assert other == own, f"{where} (engine {own}) imports another engine ({name})"


def test_an_unknown_or_missing_engine_is_a_clear_error(monkeypatch):
    with pytest.raises(mb.EngineError, match="unknown engine 'bullet'"):
        icaro_engine("bullet")
    from icaro.multibody import registry

    monkeypatch.setitem(registry._BY_NAME, "drake", registry.info("drake")._replace(package="no_such_package_xyz"))
    with pytest.raises(mb.EngineError, match=r"pip install 'icaro\[drake\]'"):
        icaro_engine("drake")
    assert "drake" not in mb.available_engines()
