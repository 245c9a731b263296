"""The independent multibody model of I.Ca.Ro. in Pinocchio (needs ``pin``).

It shares nothing with the paper's model (``icaro.kinematics``, ``icaro.screws``,
``icaro.screw_model``, ``icaro.virtual_work``) but the parameter set: the robot is a URDF of its
spanning tree (:mod:`.urdf`), closed by Pinocchio 6D weld constraints (:mod:`.loader`), assembled by
Newton on Pinocchio's residual and Jacobians (:mod:`.closure`), and driven by ``pin.rnea`` and
``pin.constraintDynamics`` (:mod:`.dynamics`). Units and sign convention are the paper model's:
q_a in m, τ_i the force of motor i on slider i along +a_i, in N.

Public surface::

    inverse_dynamics(params, qa, qda, qdda) -> tau          # (3,) or (N, 3)
    forward_dynamics(params, qa, qda, tau) -> qdda
    simulate(params, qa0, qda0, tau_of_t, dt, duration) -> Simulation
    joint_state(params, qa, qda=None, qdda=None) -> JointState   # the 15 joints of the tree
    passive_joint_positions(params, qa) -> (12,) or (N, 12)
    build_model(params) -> RobotModel; load_model(urdf, yaml=None, gravity=...) -> RobotModel
    urdf_text(params), yaml_text(params), write_urdf(params, out)
"""

from .closure import JointState, joint_state, passive_joint_positions
from .dynamics import Simulation, forward_dynamics, inverse_dynamics, simulate
from .loader import RobotModel, build_model, load_model, model_from_text
from .urdf import ACTUATED_JOINTS, CLOSURES, PASSIVE_JOINTS, urdf_text, write_urdf, yaml_text

__all__ = [
    "ACTUATED_JOINTS",
    "CLOSURES",
    "JointState",
    "PASSIVE_JOINTS",
    "RobotModel",
    "Simulation",
    "build_model",
    "forward_dynamics",
    "inverse_dynamics",
    "joint_state",
    "load_model",
    "model_from_text",
    "passive_joint_positions",
    "simulate",
    "urdf_text",
    "write_urdf",
    "yaml_text",
]
