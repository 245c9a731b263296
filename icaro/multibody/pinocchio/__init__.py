"""The Pinocchio engine: an independent multibody model of I.Ca.Ro. (needs ``pin``).

It shares nothing with the paper's model (:mod:`icaro.paper`) but the parameter set. The package is
four things:

- the generic adapter (:mod:`.mechanism`): Pinocchio's model of any robot's spanning tree (closure
  rows, drift, ``rnea``, ``crba``, the regressor), on which the shared closed-chain algebra
  (:mod:`icaro.multibody.closed_chain`, through :mod:`icaro.multibody.icaro_robot` for I.Ca.Ro.:
  Newton from the robot's geometric guess, its workspace and stroke checks) gives the constrained
  inverse dynamics, the mechanism's forward dynamics and the closed joint states;
- Pinocchio's own checks on any robot, which do not share that algebra (:mod:`.native`:
  ``pin.constraintDynamics`` with one constraint per closure under RK4, ``pin.rnea`` on the tree);
- Pinocchio's own closed-loop forward path for I.Ca.Ro. (:mod:`.dynamics`: ``pin.constraintDynamics``
  with the welds of :mod:`.loader` under RK4), the engine's :func:`simulate`;
- the facts about the engine (``mechanism.FACTS``), and what it serves beside: the identification
  regressor (:mod:`.regressor`) and the stick figure (:mod:`.frames`).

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

import numpy as np

from .. import icaro_robot
from ..interface import JointState, Simulation
from ...params import Params
from .dynamics import NAME, simulate
from .loader import RobotModel, build_model, load_model, model_from_text


inverse_dynamics, forward_dynamics, joint_state = icaro_robot.engine_calls(NAME)


def passive_joint_positions(params: Params, qa: object) -> np.ndarray:
    """Passive joints (q_{2,i}, q_{3,i}, q_{4,i}, q_{5,i}) of legs 1, 2, 3, shape (12,) or (N, 12).

    Radians for joints 2, 4, 5, metres for joint 3; from :func:`joint_state` (the dependent joints
    of the shared structure, in joint order).
    """
    _, s = icaro_robot.tree_and_structure(params, NAME)
    return joint_state(params, qa).q[..., np.sort(s.dependent)]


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
