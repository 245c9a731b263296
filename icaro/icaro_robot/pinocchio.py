r"""I.Ca.Ro. in Pinocchio: the engine protocol's calls (:class:`~icaro.icaro_robot.protocol.Engine`),
Pinocchio's own closed-loop forward path for it (:func:`simulate`: the engine's native path on any
robot), and its closed-loop model from the URDF and sidecar the generator writes (:class:`RobotModel`,
what the control study's plant and the regressor's body map read).

A :class:`RobotModel` plays the part of Pinocchio's ``Model`` for the closed-loop robot: the tree
``pin.Model`` (gravity from the parameter set, since a URDF carries none), the 6D welds
``pin.RigidConstraintModel`` that close legs 2 and 3 onto the platform
(:func:`icaro.multibody.pinocchio.constraints.constraint_models`), with the platform's inertia shared
across them (:func:`icaro.multibody.pinocchio.constraints.share_welded_inertia`: the leaves ``leg2_D``,
``leg3_D`` are massless), and the index bookkeeping (actuated / passive velocity indices, closure
frames). Cutting each loop *at the weld* between {D_i} and the platform's frame of D_i leaves a tree
made of exactly the robot's joints (5 per leg) and lets Pinocchio's own 6D frame constraint close it.

:func:`simulate` (the forward-dynamics stage of ``icaro validate``) is
:func:`icaro.multibody.pinocchio.native.native_forward` on the tree of I.Ca.Ro.'s description, through
:func:`.native.simulate`: at every RK4 stage, Pinocchio's proximal KKT system

.. math:: M(q)\,\dot v + b(q, v) = S^\top \tau_a + J_c^\top \lambda, \qquad
          J_c \dot v + \gamma = -K_d J_c v - K_p\,e(q)

(Baumgarte, :data:`icaro.multibody.pinocchio.constraints.BAUMGARTE_OMEGA`), started from the state the
shared closure assembles (:func:`.closure.joint_state`). S selects the three sliders; τ_a,i is the
force motor i exerts on slider i along +a_i, N. The constrained inverse and forward dynamics are the
shared algebra's on Pinocchio's tree (:mod:`.closure`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import ParamsError
from ..multibody.formats.urdf_write import sidecar_path
from ..multibody.pinocchio.constraints import constraint_models, share_welded_inertia
from ..params import Params
from . import closure
from .protocol import JointState, Simulation, TauFunction
from .urdf_writer import closures_from_yaml, tree_joints, urdf_text, yaml_text

NAME = "pinocchio"

@dataclass(frozen=True, eq=False)
class RobotModel:
    """The closed-loop robot in Pinocchio (constants only; see the module docstring); per-call
    buffers from :meth:`create_data`.

    Attributes:
        model: the spanning tree, 15 one-dof joints (nq == nv == 15), gravity in {0}, m/s^2.
        constraint_models: the 6D welds ``[leg_i_D, platform_D_i]``, i = 2, 3, LOCAL frame,
            with Baumgarte gains set (``pin.StdVec_RigidConstraintModel``).
        closure_frames: (leg-side frame id, platform-side frame id) of each weld.
        actuated: velocity indices of the actuated sliders, in the order of qa (shape (3,)).
        passive: velocity indices of the 12 passive joints.
        actuated_names: joint names of ``actuated``.
    """

    model: pin.Model
    constraint_models: pin.StdVec_RigidConstraintModel
    closure_frames: tuple[tuple[int, int], ...]
    actuated: np.ndarray
    passive: np.ndarray
    actuated_names: tuple[str, ...]

    def create_data(self) -> tuple[pin.Data, pin.StdVec_RigidConstraintData]:
        """Fresh working buffers: the tree's ``pin.Data`` and one ``RigidConstraintData`` per weld."""
        cdatas = pin.StdVec_RigidConstraintData()
        for cm in self.constraint_models:
            cdatas.append(cm.createData())
        return self.model.createData(), cdatas


def _frame_id(model: pin.Model, name: str, source: str) -> int:
    if not model.existFrame(name):
        raise ParamsError(f"{source}: frame {name!r} of the closures is not in the URDF")
    return model.getFrameId(name)




def model_from_text(urdf: str, sidecar: str, gravity: np.ndarray, *, source: str = "<text>") -> RobotModel:
    """Build a :class:`RobotModel` from URDF and YAML texts (``pin.buildModelFromXML``).

    Args:
        urdf: the spanning tree.
        sidecar: the closures in Gepetto's convention (``closed_loop``, ``type``, ``name_mot``).
        gravity: m/s^2, shape (3,), in {0}.
    """
    tree_joints(urdf, source=source)  # a text that is no URDF: refused here, naming the file
    model = pin.buildModelFromXML(urdf)
    if model.nq != model.nv:
        raise ParamsError(f"{source}: expected one-dof joints only (nq == nv), got nq={model.nq}, nv={model.nv}")
    model.gravity.linear = np.asarray(gravity, dtype=float)
    pairs, motors = closures_from_yaml(sidecar, source=source)
    closures = [(_frame_id(model, a, source), _frame_id(model, b, source)) for a, b in pairs]
    platforms = {model.names[model.frames[fb].parentJoint] for _, fb in closures}
    if len(platforms) != 1:
        raise ParamsError(f"{source}: every closure must weld onto the same platform body (the second frame of "
                          f"each pair in closed_loop), got bodies on joints {sorted(platforms)}")
    model = share_welded_inertia(model, closures)

    cmodels = constraint_models(model, [(fa, fb, True, f"{na}={nb}") for (fa, fb), (na, nb) in zip(closures, pairs)])

    actuated = []
    for name in motors:
        if not model.existJointName(name):
            raise ParamsError(f"{source}: actuated joint {name!r} is not in the URDF")
        actuated.append(model.joints[model.getJointId(name)].idx_v)
    act = np.array(actuated, dtype=int)
    passive = np.array([k for k in range(model.nv) if k not in set(actuated)], dtype=int)
    if len(passive) != 6 * len(closures):
        raise ParamsError(f"{source}: {len(passive)} passive joints for {6 * len(closures)} closure equations; "
                          "the closure would not determine them")
    return RobotModel(model, cmodels, tuple(closures), act, passive, tuple(motors))


def load_model(urdf_path: str | Path, yaml_path: str | Path | None = None, *,
               gravity: np.ndarray) -> RobotModel:
    """Read a URDF and its YAML sidecar (default: same stem, ``.yaml``) into a :class:`RobotModel`.

    Args:
        gravity: m/s^2 in {0} (a URDF carries none), e.g. ``params.gravity``.
    """
    urdf_path = Path(urdf_path)
    yaml_path = sidecar_path(urdf_path) if yaml_path is None else Path(yaml_path)
    from .._files import decode_text, read_input_bytes

    urdf = decode_text(read_input_bytes(urdf_path, "URDF", ParamsError), str(urdf_path), "URDF", ParamsError)
    side = decode_text(read_input_bytes(yaml_path, "closure sidecar", ParamsError), str(yaml_path),
                       "closure sidecar", ParamsError)
    return model_from_text(urdf, side, gravity, source=str(urdf_path))


@functools.lru_cache(maxsize=16)
def build_model(params: Params) -> RobotModel:
    """The :class:`RobotModel` of ``params``, from the URDF and YAML the generator writes for it.

    Cached per Params object (hashable by identity; a Params is immutable), so repeated calls on one
    parameter set build the model once.
    """
    return model_from_text(urdf_text(params), yaml_text(params), params.gravity, source=params.source)


def simulate(params: Params, qa0: object, qda0: object, tau_of_t: TauFunction, dt: float,
             duration: float) -> Simulation:
    r"""Pinocchio's own closed-loop forward path for I.Ca.Ro.: the engine's native path on any robot
    (:func:`icaro.multibody.pinocchio.native.native_forward`: RK4 on the tree's (q, v), each stage
    ``pin.constraintDynamics`` with one 6D weld per closure, Baumgarte
    :data:`~icaro.multibody.pinocchio.constraints.BAUMGARTE_OMEGA`, the welded inertia shared), through
    :func:`.native.simulate` (the motors' forces ``tau_of_t(t, qa, qda)`` at every stage, N, shape
    (3,); the motion checked against the workspace cube and the strokes; residual the tree's own
    closure residual per sample).

    Args:
        qa0: m, shape (3,); qda0: m/s, shape (3,) (the shared closure assembles the tree from them).
        dt: s, step; duration: s.

    Raises:
        InputError: bad arguments or a non-finite force; ReachError: the motion leaves the workspace
            cube or a leg's stroke (names the sample); ClosureError.
    """
    from .native import simulate as on_the_adapter

    return on_the_adapter(NAME, params, qa0, qda0, tau_of_t, dt, duration)


inverse_dynamics, forward_dynamics, joint_state = closure.engine_calls(NAME)


def passive_joint_positions(params: Params, qa: object) -> np.ndarray:
    """Passive joints (q_{2,i}, q_{3,i}, q_{4,i}, q_{5,i}) of legs 1, 2, 3, shape (12,) or (N, 12).

    Radians for joints 2, 4, 5, metres for joint 3; from :func:`joint_state` (the dependent joints
    of the shared structure, in joint order).
    """
    _, s = closure.tree_and_structure(params, NAME)
    return joint_state(params, qa).q[..., np.sort(s.dependent)]


def native_inverse_dynamics(params: object, qa: object, qda: object, qdda: object) -> None:
    """None: Pinocchio offers no closed-chain inverse dynamics of its own (``pin.rnea`` is the tree's)."""
    return None


__all__ = ["NAME", "JointState", "RobotModel", "Simulation", "build_model", "forward_dynamics", "inverse_dynamics",
           "joint_state", "load_model", "model_from_text", "native_inverse_dynamics", "passive_joint_positions",
           "simulate"]
