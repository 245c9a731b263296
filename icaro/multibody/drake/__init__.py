"""The independent multibody model of I.Ca.Ro. in Drake (needs ``drake``: ``pip install 'icaro[drake]'``).

It shares nothing with the paper's model nor with the other engines but the parameter set and the
URDF + YAML the project generates from it. The package is four things:

- the generic adapter (:mod:`.mechanism`): Drake's model of any robot's spanning tree (frame poses,
  their rotation vectors by :mod:`.rotation`, ``CalcJacobianSpatialVelocity``,
  ``CalcBiasSpatialAcceleration``, ``CalcInverseDynamics``, ``CalcMassMatrix``), on which the
  shared closed-chain algebra (:mod:`icaro.multibody.closed_chain`,
  through :mod:`icaro.multibody.icaro_robot` for I.Ca.Ro.: Newton from the robot's geometric guess,
  its workspace and stroke checks) gives the constrained inverse dynamics, the mechanism's forward
  dynamics and the closed joint states;
- Drake's own checks on any robot, which do not share that algebra (:mod:`.native`: the discrete
  SAP plant with weld and ball constraints, ``CalcInverseDynamics`` on the tree);
- Drake's own closed-loop paths for I.Ca.Ro. (:mod:`.dynamics`): the discrete SAP plant with weld
  constraints, the engine's :func:`simulate`, and the tree's ``CalcInverseDynamics`` at the sliders
  (a finding), on the plants of :mod:`.plant` (the platform's inertia shared across the welds);
- the facts about the engine (``mechanism.FACTS``).

Units and sign convention are the paper model's: q_a in m, τ_i the force of motor i on slider i
along +a_i, in N. Tree vectors (q, v) are in the URDF's order of its 15 joints.

Engine protocol (:mod:`icaro.multibody.interface`; ``icaro.multibody.engine("drake")`` returns this module)::

    NAME = "drake"
    inverse_dynamics(params, qa, qda, qdda) -> tau          # (3,) or (N, 3)
    forward_dynamics(params, qa, qda, tau) -> qdda
    simulate(params, qa0, qda0, tau_of_t, dt, duration) -> Simulation
    joint_state(params, qa, qda=None, qdda=None) -> JointState
    native_inverse_dynamics(params, qa, qda, qdda) -> tau   # the tree's answer, ignoring the welds

Any closed-chain robot (URDF + sidecar): the two modules of
:data:`icaro.multibody.tree.ENGINE_MODULE`, :mod:`.mechanism` (``load_tree``, ``FACTS``) and
:mod:`.native` (``native_forward``, ``native_inverse_dynamics``).
"""

from __future__ import annotations

from .. import icaro_robot
from ..interface import JointState, Simulation
from .dynamics import NAME, native_inverse_dynamics, simulate
from .plant import DrakeRobot, build_discrete_plant, build_robot


inverse_dynamics, forward_dynamics, joint_state = icaro_robot.engine_calls(NAME)

__all__ = [
    "NAME",
    "DrakeRobot",
    "JointState",
    "Simulation",
    "build_discrete_plant",
    "build_robot",
    "forward_dynamics",
    "inverse_dynamics",
    "joint_state",
    "native_inverse_dynamics",
    "simulate",
]
