"""The Pinocchio engine: an independent multibody model of I.Ca.Ro. (needs ``pin``).

It shares nothing with the paper's model (:mod:`icaro.paper`) but the parameter set: the robot is
the URDF of its spanning tree (:mod:`icaro.multibody.urdf`), closed by Pinocchio 6D weld
constraints (:mod:`.loader`), assembled by Newton on Pinocchio's residual and Jacobians
(:mod:`.closure`), and driven by ``pin.rnea`` and ``pin.constraintDynamics`` (:mod:`.dynamics`).
Units and sign convention are the paper model's: q_a in m, τ_i the force of motor i on slider i
along +a_i, in N. The calls are those of :class:`icaro.multibody.interface.Engine`::

    inverse_dynamics(params, qa, qda, qdda) -> tau          # (3,) or (N, 3)
    forward_dynamics(params, qa, qda, tau) -> qdda
    simulate(params, qa0, qda0, tau_of_t, dt, duration) -> Simulation
    joint_state(params, qa, qda=None, qdda=None) -> JointState   # the 15 joints of the tree
    native_inverse_dynamics(...) -> None     # Pinocchio has no closed-chain inverse dynamics of its own

and, Pinocchio's own::

    passive_joint_positions(params, qa) -> (12,) or (N, 12)
    build_model(params) -> RobotModel; load_model(urdf, yaml=None, gravity=...) -> RobotModel
"""

from __future__ import annotations

from ..interface import JointState, Simulation
from .closure import joint_state, passive_joint_positions
from .dynamics import forward_dynamics, inverse_dynamics, simulate
from .loader import RobotModel, build_model, load_model, model_from_text

NAME = "pinocchio"


def native_inverse_dynamics(params: object, qa: object, qda: object, qdda: object) -> None:
    """None: Pinocchio offers no closed-chain inverse dynamics of its own (``pin.rnea`` is the tree's)."""
    return None


__all__ = [
    "JointState",
    "NAME",
    "RobotModel",
    "Simulation",
    "build_model",
    "forward_dynamics",
    "inverse_dynamics",
    "joint_state",
    "load_model",
    "model_from_text",
    "native_inverse_dynamics",
    "passive_joint_positions",
    "simulate",
]
