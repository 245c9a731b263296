"""icaro.multibody.registry: the engines' static facts without importing an engine, and the one
rule that picks the engines of a run (the same for every command)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from icaro.multibody import registry
from icaro.multibody.registry import EngineError, choose_engines, parse_engine_list


def _missing(monkeypatch: pytest.MonkeyPatch, name: str) -> None:
    """Engine ``name`` as on a machine without its package."""
    monkeypatch.setitem(registry._BY_NAME, name, registry.info(name)._replace(package="no_such_package_xyz"))


def test_the_facts_are_read_without_importing_an_engine():
    code = ("import sys\n"
            "from icaro.multibody import registry\n"
            "facts = [(e.display, e.extra, e.native_inverse_wrong, e.native_forward_gated) for e in registry.REGISTRY]\n"
            "print([n for n in registry.ENGINES if registry.why_not_runnable(n) is None])\n"
            "heavy = {'numpy', 'pinocchio', 'mujoco', 'pydrake'} & set(sys.modules)\n"
            "assert not heavy, heavy\n")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)


def test_every_engine_s_facts_are_the_registry_s():
    """The engine's FACTS take the static facts from the registry (one copy)."""
    import importlib

    for e in registry.REGISTRY:
        if registry.why_not_runnable(e.name) is not None:
            continue
        facts = importlib.import_module(f"icaro.multibody.{e.name}.tree").FACTS
        assert (facts.display, facts.native_inverse, facts.native_forward_gated, facts.native_forward_brief,
                facts.held_force) == (e.display, e.native_inverse_wrong, e.native_forward_gated,
                                      e.native_forward_brief, e.held_force)
    assert registry.REFERENCE_ENGINE == registry.ENGINES[0]


def test_the_rule_none_named_runs_every_installed_engine_and_notes_the_others(monkeypatch):
    installed = registry.installed_engines()
    choice = choose_engines(None)
    assert choice.reference == registry.REFERENCE_ENGINE and choice.engines == installed
    others = [n for n in registry.ENGINES if n != registry.REFERENCE_ENGINE]
    if not others:
        pytest.skip("the registry has the reference alone")
    _missing(monkeypatch, others[-1])
    choice = choose_engines(None)
    assert others[-1] not in choice.engines
    assert choice.notes == (f"{others[-1]}: its package 'no_such_package_xyz' is not installed "
                            f"(pip install 'icaro[{registry.info(others[-1]).extra}]'): left out",)


def test_the_rule_a_named_engine_must_run_and_the_reference_always_runs(monkeypatch):
    others = [n for n in registry.installed_engines() if n != registry.REFERENCE_ENGINE]
    if not others:
        pytest.skip("no engine but the reference is installed")
    assert choose_engines([others[-1]]).engines == (registry.REFERENCE_ENGINE, others[-1])  # added, first
    assert choose_engines([others[-1], registry.REFERENCE_ENGINE]).engines == (registry.REFERENCE_ENGINE, others[-1])
    _missing(monkeypatch, others[-1])
    with pytest.raises(EngineError, match=rf"^--engines: {others[-1]}: its package .* is not installed \(pip install"):
        choose_engines([others[-1]])
    _missing(monkeypatch, registry.REFERENCE_ENGINE)
    with pytest.raises(EngineError, match="--engines: the reference engine cannot run"):
        choose_engines(None)


@pytest.mark.parametrize("text, match", [
    ("", "expected a comma-separated list"), ("pinocchio,,mujoco", "expected a comma-separated list"),
    ("bullet", "unknown engine 'bullet'"),
])
def test_a_bad_engine_list_is_named(text, match):
    with pytest.raises(EngineError, match=f"--engines: {match}"):
        parse_engine_list(text)


def test_an_engine_list_is_read_in_its_order_once_each():
    assert parse_engine_list(" drake, pinocchio,drake") == ("drake", "pinocchio")
    with pytest.raises(EngineError, match="unknown engine 'bullet'"):
        choose_engines(["bullet"])
