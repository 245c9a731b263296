"""I.Ca.Ro., icaro's first tenant: the 3-CPU translational parallel robot of the 2013 paper, as one
closed-chain robot among others, built on the generic engine adapters of :mod:`icaro.multibody`.

What is particular to this robot lives here, and nothing of it in the engines:

- :mod:`.urdf_writer`: its spanning tree's URDF and closure sidecar, written from a parameter set
  (``icaro urdf``; the committed ``urdf/icaro.urdf`` + ``urdf/icaro.yaml``);
- :mod:`.closure`: its description, its geometric guess (where Newton starts), its workspace and
  stroke checks, and the constrained inverse dynamics, forward dynamics and joint states in any
  engine through the shared closed-chain algebra;
- :mod:`.protocol`: its engine protocol (:class:`~.protocol.Engine`: ``inverse_dynamics(params, qa,
  qda, qdda)`` and the others, in the paper's units and signs), what the validation suite, the
  control and identification studies and the benchmark call;
- :mod:`.pinocchio`, :mod:`.mujoco`, :mod:`.drake`: the protocol on each engine, with each engine's
  own closed-loop forward path for this robot (``simulate``) and its native inverse dynamics (a
  finding); :func:`engine` returns one, and for an engine with no module here the protocol built
  from its adapter alone (:func:`.native.protocol`);
- :mod:`.regressor`: its actuator-force regressor from Pinocchio's joint-torque regressor;
- :mod:`.paper_model`: the paper's model as an ``icaro check --model`` (``icaro.icaro_robot.paper_model:forces``).

Importing this package imports no engine; :func:`engine` imports the one asked for.
"""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType
from typing import TYPE_CHECKING

from ..multibody import require

if TYPE_CHECKING:
    from .protocol import Engine


def engine(name: str) -> "Engine":
    """I.Ca.Ro. on engine ``name`` (:class:`.protocol.Engine`): the module ``icaro.icaro_robot.<name>``,
    or, for a registered engine with no such module, the protocol built from its adapter
    (:func:`.native.protocol`: a new engine runs I.Ca.Ro.'s studies from its subpackage and its
    registry line alone).

    Raises:
        EngineError: ``name`` is not a registered engine, or its package is not installed (the
            message names the pip extra to install).
    """
    require(name)
    if importlib.util.find_spec(f"{__name__}.{name}") is None:
        from .native import protocol

        return protocol(name)
    module: ModuleType = importlib.import_module(f"{__name__}.{name}")
    return module  # type: ignore[return-value]


__all__ = ["engine"]
