"""The MuJoCo engine: an independent multibody model of I.Ca.Ro. (needs ``mujoco``: ``pip install 'icaro[mujoco]'``).

It shares nothing with the paper's model but the parameter set. The package is four things:

- the generic adapter (:mod:`.mechanism`): MuJoCo's model of any robot's spanning tree (site poses
  and ``mj_jacSite``, ``mj_jacDot``, ``mj_rne``, ``mj_makeM``), on which the shared closed-chain
  algebra (:mod:`icaro.multibody.closed_chain`, through :mod:`icaro.multibody.icaro_robot` for
  I.Ca.Ro.: Newton from the robot's geometric guess, its workspace and stroke checks) gives the
  constrained inverse dynamics, the mechanism's forward dynamics and the closed joint states;
- MuJoCo's own checks on any robot, which do not share that algebra (:mod:`.native`: its RK4 on
  its stiff equality constraints, ``mj_inverse``);
- MuJoCo's own closed-loop paths for I.Ca.Ro. (:mod:`.dynamics`: its RK4 on its soft, stiff site
  welds, the engine's :func:`simulate`; ``mj_inverse`` at the sliders, a finding), on the robot
  model of :mod:`.model`;
- the facts about the engine (``mechanism.FACTS``).

Units and sign convention are the paper model's: q_a in m, τ_i the force of motor i on slider i
along +a_i, in N. Joint vectors of the tree are in the URDF's joint order.

Public surface (the engine protocol, :class:`icaro.multibody.interface.Engine`)::

    NAME = "mujoco"
    inverse_dynamics(params, qa, qda, qdda) -> tau          # (3,) or (N, 3)
    forward_dynamics(params, qa, qda, tau) -> qdda
    simulate(params, qa0, qda0, tau_of_t, dt, duration) -> Simulation
    joint_state(params, qa, qda=None, qdda=None) -> JointState
    native_inverse_dynamics(params, qa, qda, qdda) -> tau   # mj_inverse at the sliders: a finding
    build_model(params) -> MujocoRobot; robot_from_text(urdf, yaml, gravity) -> MujocoRobot

Any closed-chain robot (URDF + sidecar): the two modules of
:data:`icaro.multibody.tree.ENGINE_MODULE`, :mod:`.mechanism` (``load_tree``, ``FACTS``) and
:mod:`.native` (``native_forward``, ``native_inverse_dynamics``).
"""

from __future__ import annotations

import os

# The engine never renders: without this, ``import mujoco`` loads its GLFW backend, whose import
# starts a child Python process (a library version check) that a Ctrl-C in the first second of a
# run kills with a "Fatal Python error" on the terminal. A user's own MUJOCO_GL is kept.
os.environ.setdefault("MUJOCO_GL", "disable")


from .. import icaro_robot  # noqa: E402
from ..interface import JointState, Simulation  # noqa: E402
from .dynamics import NAME, native_inverse_dynamics, simulate  # noqa: E402
from .model import MujocoRobot, build_model, robot_from_text  # noqa: E402


inverse_dynamics, forward_dynamics, joint_state = icaro_robot.engine_calls(NAME)


__all__ = [
    "NAME",
    "JointState",
    "MujocoRobot",
    "Simulation",
    "build_model",
    "forward_dynamics",
    "inverse_dynamics",
    "joint_state",
    "native_inverse_dynamics",
    "robot_from_text",
    "simulate",
]
