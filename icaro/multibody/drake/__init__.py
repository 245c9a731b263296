"""The independent multibody model of I.Ca.Ro. in Drake (needs ``drake``: ``pip install 'icaro[drake]'``).

It shares nothing with the paper's model nor with the other engines but the parameter set and the
URDF + YAML the project generates from it: the robot is the URDF of its spanning tree in a Drake
``MultibodyPlant`` (:mod:`.plant`: base welded to the world, gravity from the parameter set, the
platform's inertia shared across the welds), assembled by Newton on Drake's own weld residual and
Jacobians (:mod:`.closure`), and driven by Drake's ``CalcInverseDynamics``, ``CalcMassMatrix`` and
friends, or simulated by Drake's discrete SAP plant with weld constraints (:mod:`.dynamics`).
Units and sign convention are the paper model's: q_a in m, τ_i the force of motor i on slider i
along +a_i, in N. Tree vectors (q, v) are in the URDF's order of its 15 joints.

Engine protocol (:mod:`icaro.multibody.interface`; ``icaro.multibody.engine("drake")`` returns this module)::

    NAME = "drake"
    inverse_dynamics(params, qa, qda, qdda) -> tau          # (3,) or (N, 3)
    forward_dynamics(params, qa, qda, tau) -> qdda
    simulate(params, qa0, qda0, tau_of_t, dt, duration) -> Simulation
    joint_state(params, qa, qda=None, qdda=None) -> JointState
    native_inverse_dynamics(params, qa, qda, qdda) -> tau   # the tree's answer, ignoring the welds

Any closed-chain robot (URDF + sidecar): :mod:`.mechanism`, the engine module of
:data:`icaro.multibody.tree.ENGINE_MODULE` (``load_tree``, ``native_forward``,
``native_inverse_dynamics``, ``FACTS``).
"""

from ..interface import JointState, Simulation
from .closure import joint_state
from .dynamics import forward_dynamics, inverse_dynamics, native_inverse_dynamics, simulate
from .plant import DrakeRobot, build_discrete_plant, build_robot

NAME = "drake"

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
