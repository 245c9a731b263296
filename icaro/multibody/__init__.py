"""The multibody engines of any closed-chain robot: a format-neutral description of the robot
(:mod:`.description`, read from URDF + sidecar, MJCF or SDFormat by :mod:`.formats`), one adapter
subpackage per engine (``pinocchio``, the reference, ``mujoco`` and ``drake``, optional extras; each
its own tree kinematics and dynamics, :mod:`.tree`, and its own closed-loop paths), the engines'
registry (:mod:`.registry`), and the closed-chain algebra every engine shares
(:mod:`.closed_chain`, on a :mod:`.mechanism`).

Nothing here is particular to one robot, and nothing uses the paper's model (:mod:`icaro.paper`);
I.Ca.Ro. is a tenant (:mod:`icaro.icaro_robot`). Importing this package imports no engine.
"""

from __future__ import annotations

import importlib
from types import ModuleType
from typing import TYPE_CHECKING

from .registry import ENGINE_MODULES, ENGINES, REFERENCE_ENGINE, EngineError, info
from .registry import display_name as display_name
from .registry import installed_engines as _installed_engines
from .registry import is_installed as _is_installed

if TYPE_CHECKING:
    from .tree import EngineFacts

_LAZY = {"load_mechanism": "mechanism", "Mechanism": "mechanism", "load_description": "description",
         "RobotDescription": "description"}
"""Names imported on first use (PEP 562): the mechanism loader needs numpy and scipy;
importing this package (the command line's start-up) imports neither."""


def is_available(name: str) -> bool:
    """Whether engine ``name``'s package is installed (imports nothing: :func:`.registry.is_installed`)."""
    return _is_installed(name)


def available_engines() -> tuple[str, ...]:
    """The engines that can run here, in :data:`ENGINES` order (:func:`.registry.installed_engines`)."""
    return _installed_engines()


def adapter(name: str, part: str = "tree") -> ModuleType:
    """Module ``icaro.multibody.<name>.<part>`` of engine ``name``'s adapter (``part`` one of
    :data:`.registry.ENGINE_MODULES`): the one place an engine's name becomes its code.

    Raises:
        EngineError: ``name`` is not one of :data:`ENGINES`, or its package is not installed
            (the message names the pip extra to install).
    """
    if part not in ENGINE_MODULES:
        raise ValueError(f"an engine adapter's modules are {', '.join(ENGINE_MODULES)}, not {part!r}")
    require(name)
    return importlib.import_module(f"{__name__}.{name}.{part}")


def require(name: str) -> None:
    """EngineError unless engine ``name`` is registered and its package installed (the message names
    the pip extra to install); imports nothing."""
    e = info(name)
    if not is_available(name):
        raise EngineError(f"engine {name!r} needs the package {e.package!r}: pip install 'icaro[{e.extra}]'")


def facts(name: str) -> "EngineFacts":
    """The facts engine ``name``'s subpackage keeps about it (``icaro.multibody.<name>.tree.FACTS``:
    display name, native paths, what is gated and why; imports the engine).

    Raises:
        EngineError: as :func:`adapter`.
    """
    return adapter(name).FACTS


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "ENGINES",
    "Mechanism",
    "RobotDescription",
    "load_description",
    "load_mechanism",
    "REFERENCE_ENGINE",
    "EngineError",
    "adapter",
    "available_engines",
    "display_name",
    "facts",
    "is_available",
    "require",
]
