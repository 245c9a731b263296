"""icaro: the dynamics of any closed-chain robot in three engines, cross-checked.

Three parts, imports pointing one way (cli -> validation, control, identification -> paper,
multibody -> params):

- :mod:`icaro.paper`: the paper's model (screw theory and virtual work, Carbonari et al. 2013),
  numpy only; importing ``icaro`` or ``icaro.paper`` never imports a multibody engine.
- :mod:`icaro.multibody`: the independent multibody engines (Pinocchio; MuJoCo and Drake as
  extras) behind one interface, on the same tree URDF and loop closures.
- :mod:`icaro.validation`: the cases, metrics (eq. 48), reports and benchmark that compare them.

Public surface::

    icaro.load_params(path=None) -> Params
    icaro.paper.inverse_dynamics(params, qa, qda, qdda, *, variant="full") -> Forces
    icaro.paper.mass_matrix(params, qa)
    icaro.icaro_robot.engine("pinocchio").inverse_dynamics(params, qa, qda, qdda)   # needs pin
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .errors import CaseError, ClosureError, IcaroError, InputError, OutputError, ParamsError, ReachError

if TYPE_CHECKING:
    from .params import BODY_NAMES, Body, Params, load_params

_FROM_PARAMS = ("BODY_NAMES", "Body", "Params", "load_params")
"""Imported on first use (PEP 562): the parameter set needs numpy, and importing ``icaro`` (the
command line's start-up, before it can catch a Ctrl-C) then imports nothing but the errors."""


def __getattr__(name: str):
    if name in _FROM_PARAMS:
        from . import params

        return getattr(params, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "BODY_NAMES",
    "Body",
    "CaseError",
    "ClosureError",
    "IcaroError",
    "InputError",
    "OutputError",
    "Params",
    "ParamsError",
    "ReachError",
    "load_params",
]
__version__ = "0.1.0"
