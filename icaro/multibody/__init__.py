"""The independent multibody models of I.Ca.Ro., one subpackage per engine behind one interface
(:mod:`.interface`): ``pinocchio`` (the reference), ``mujoco`` and ``drake``, optional extras.

They share nothing with the paper's model (:mod:`icaro.paper`) but the parameter set, the tree
URDF and its closure sidecar (:mod:`.urdf`, read by :mod:`.sidecar`) and the trajectories. Importing this package imports no
engine; :func:`engine` imports the one asked for.
"""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType
from typing import TYPE_CHECKING

from ..errors import IcaroError
from .interface import Engine, JointState, Simulation, TauFunction

if TYPE_CHECKING:
    from .tree import EngineFacts

ENGINES: tuple[str, ...] = ("pinocchio", "mujoco", "drake")
"""Every engine icaro knows, in the order reports list them; the first is the reference."""

REFERENCE_ENGINE = "pinocchio"

# engine -> (the package it needs, the pip extra that installs it)
_REQUIREMENTS: dict[str, tuple[str, str]] = {
    "pinocchio": ("pinocchio", "validation"),
    "mujoco": ("mujoco", "mujoco"),
    "drake": ("pydrake", "drake"),
}


class EngineError(IcaroError, ValueError):
    """An engine that icaro does not know, or whose package is not installed."""


def _check_name(name: str) -> None:
    if name not in ENGINES:
        raise EngineError(f"unknown engine {name!r}: expected one of {', '.join(ENGINES)}")


def is_available(name: str) -> bool:
    """Whether engine ``name``'s package is installed (imports nothing heavy: a spec lookup)."""
    _check_name(name)
    return importlib.util.find_spec(_REQUIREMENTS[name][0]) is not None


def available_engines() -> tuple[str, ...]:
    """The engines whose packages are installed, in :data:`ENGINES` order."""
    return tuple(n for n in ENGINES if is_available(n))


def engine(name: str) -> Engine:
    """The engine subpackage ``icaro.multibody.<name>`` (see :class:`.interface.Engine`).

    Raises:
        EngineError: ``name`` is not one of :data:`ENGINES`, or its package is not installed
            (the message names the pip extra to install).
    """
    _check_name(name)
    package, extra = _REQUIREMENTS[name]
    if not is_available(name):
        raise EngineError(f"engine {name!r} needs the package {package!r}: pip install 'icaro[{extra}]'")
    module: ModuleType = importlib.import_module(f"{__name__}.{name}")
    return module  # type: ignore[return-value]


def facts(name: str) -> "EngineFacts":
    """The facts engine ``name``'s subpackage keeps about it (``icaro.multibody.<name>.mechanism.FACTS``:
    display name, native paths, what is gated and why; imports the engine).

    Raises:
        EngineError: as :func:`engine`.
    """
    engine(name)
    return importlib.import_module(f"{__name__}.{name}.mechanism").FACTS


def display_name(name: str) -> str:
    """The name reports print for engine ``name`` (its :func:`facts`), or ``name`` itself where the
    engine is not installed (a figure file written on another machine)."""
    _check_name(name)
    return facts(name).display if is_available(name) else name


def __getattr__(name: str):
    # The mechanism loader (any closed-chain robot) needs scipy: imported on first use only.
    if name in ("load_mechanism", "Mechanism", "load_description", "RobotDescription"):
        from . import description, mechanism

        return getattr(mechanism, name, None) or getattr(description, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "ENGINES",
    "Mechanism",
    "RobotDescription",
    "load_description",
    "load_mechanism",
    "REFERENCE_ENGINE",
    "Engine",
    "EngineError",
    "JointState",
    "Simulation",
    "TauFunction",
    "available_engines",
    "display_name",
    "engine",
    "facts",
    "is_available",
]
