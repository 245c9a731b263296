"""icaro: the dynamic model of the I.Ca.Ro. 3-CPU translational parallel robot.

The paper's model (screw theory and virtual work, Carbonari et al. 2013) lives in numpy-only
modules; the independent Pinocchio model and the validation harness are separate, and importing
``icaro`` never imports Pinocchio.

Public surface::

    icaro.load_params(path=None) -> Params
    icaro.screw_model.inverse_dynamics(params, qa, qda, qdda, *, model="full") -> Forces
    icaro.screw_model.mass_matrix(params, qa)
    icaro.pinocchio_model.inverse_dynamics(params, qa, qda, qdda)       # needs pin
    icaro.pinocchio_model.forward_dynamics(params, qa, qda, tau)        # needs pin
"""

from .errors import CaseError, ClosureError, IcaroError, InputError, ParamsError, ReachError
from .params import BODY_NAMES, Body, Params, load_params

__all__ = [
    "BODY_NAMES",
    "Body",
    "CaseError",
    "ClosureError",
    "IcaroError",
    "InputError",
    "Params",
    "ParamsError",
    "ReachError",
    "load_params",
]
__version__ = "0.1.0"
