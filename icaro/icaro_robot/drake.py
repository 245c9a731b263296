r"""I.Ca.Ro. in Drake: its closed-loop plants from the URDF and sidecar the generator writes, the engine
protocol's calls (:class:`~icaro.icaro_robot.protocol.Engine`), and Drake's own closed-loop paths for
it: its discrete SAP simulation and its tree inverse dynamics at the sliders (a finding).

A :class:`DrakeRobot` holds what never changes for one parameter set: the finalised continuous
``MultibodyPlant`` of the tree (``time_step = 0``; :func:`icaro.multibody.drake.plant.new_plant`), a
prepared ``Context`` with the platform's inertia shared across the two welds
(:func:`icaro.multibody.drake.plant.share_inertia_across_welds`: the leaves ``leg2_D``, ``leg3_D`` are
massless), cloned per call and never mutated by a public function, the closure frame pairs and the
index maps from joint names to Drake's position / velocity slots (always by name, never by position:
the tree vectors are in the URDF's order of its 15 one-dof joints).

- :func:`simulate`: Drake's discrete SAP plant with ``AddWeldConstraint`` welds and
  ``AddJointActuator`` motors (:func:`build_discrete_plant`; first order in the step), started from
  the state the shared closure assembles (:func:`.closure.joint_state` on Drake's tree) and checked
  against the workspace cube and the strokes (:mod:`.closure`); its residual is Drake's weld
  residual (:func:`weld_residual`).
- :func:`native_inverse_dynamics`: what ``CalcInverseDynamics`` returns at the sliders for the tree,
  ignoring the constraints, at the exact closed-chain state: a finding, not a model.

The constrained inverse and forward dynamics are the shared algebra's on Drake's tree
(:mod:`.closure`). τ_a,i is the force motor i exerts on slider i along +a_i, N.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, MultibodyForces
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context

from .._arrays import as_force, as_initial_state, as_motion
from ..errors import ParamsError
from ..multibody.drake.plant import closed_loop_plant, new_plant, share_inertia_across_welds
from ..multibody.drake.rotation import log_so3
from ..params import Params
from . import closure
from .protocol import JointState, Simulation, TauFunction
from .urdf_writer import closures_from_yaml, tree_joints, urdf_text, yaml_text

NAME = "drake"


def _urdf_and_yaml(params: Params) -> tuple[str, str]:
    """The URDF + YAML texts the project's generator (:mod:`.urdf_writer`) writes for ``params``."""
    return urdf_text(params), yaml_text(params)



@dataclass(frozen=True, eq=False)
class DrakeRobot:
    """The closed-loop robot in Drake (constants only; see the module docstring).

    Attributes:
        plant: the finalised continuous ``MultibodyPlant`` of the tree (15 one-dof joints).
        context: a prepared context (platform inertia shared across the welds); clone it, never
            mutate it (:meth:`new_context`).
        closures: (leg-side frame A_k, platform-side frame B_k) of each weld, Drake frames.
        joint_names: the 15 movable joints, in the URDF's order (the order of the tree vectors).
        to_drake_q, to_drake_v: for each tree index (URDF order), the Drake position / velocity slot.
        actuated: tree indices of the actuated sliders, in the order of qa (shape (3,)).
        passive: tree indices of the 12 passive joints.
        gravity: m/s^2 in {0}, as set in the plant.
        urdf: the text the plant was built from (for the discrete plant).
    """

    plant: MultibodyPlant
    context: Context
    closures: tuple[tuple[Frame, Frame], ...]
    joint_names: tuple[str, ...]
    to_drake_q: np.ndarray
    to_drake_v: np.ndarray
    actuated: np.ndarray
    passive: np.ndarray
    gravity: np.ndarray
    urdf: str

    @functools.cached_property
    def same_order(self) -> bool:
        """Whether Drake's position and velocity slots happen to follow the URDF's joint order."""
        ident = np.arange(len(self.joint_names))
        return bool(np.array_equal(self.to_drake_q, ident) and np.array_equal(self.to_drake_v, ident))

    def new_context(self) -> Context:
        """A fresh working context (a clone of the prepared one)."""
        return self.context.Clone()


def robot_from_text(urdf: str, sidecar: str, gravity: np.ndarray, *, source: str = "<text>") -> DrakeRobot:
    """Build a :class:`DrakeRobot` from URDF and YAML texts.

    Args:
        urdf: the spanning tree; sidecar: its closures (Gepetto's convention); gravity: m/s^2 in {0}.
    """
    pairs, motors = closures_from_yaml(sidecar, source=source)
    names = tuple(tree_joints(urdf, source=source)[0])
    plant = new_plant(urdf, gravity)
    plant.Finalize()
    if plant.num_positions() != len(names) or plant.num_velocities() != len(names):
        raise ParamsError(f"{source}: expected {len(names)} one-dof joints, Drake has nq={plant.num_positions()}, "
                          f"nv={plant.num_velocities()}")
    joints = [plant.GetJointByName(n) for n in names]
    to_q = np.array([j.position_start() for j in joints], dtype=int)
    to_v = np.array([j.velocity_start() for j in joints], dtype=int)

    def frame(name: str) -> Frame:
        if not plant.HasFrameNamed(name):
            raise ParamsError(f"{source}: frame {name!r} of the closures is not in the URDF")
        return plant.GetFrameByName(name)

    closures = tuple((frame(a), frame(b)) for a, b in pairs)
    for m in motors:
        if m not in names:
            raise ParamsError(f"{source}: actuated joint {m!r} is not a movable joint of the URDF")
    actuated = np.array([names.index(m) for m in motors], dtype=int)
    passive = np.array([k for k in range(len(names)) if k not in set(actuated.tolist())], dtype=int)
    if len(passive) != 6 * len(closures):
        raise ParamsError(f"{source}: {len(passive)} passive joints for {6 * len(closures)} closure equations; "
                          "the closure would not determine them")
    context = plant.CreateDefaultContext()
    share_inertia_across_welds(plant, context, list(closures))
    return DrakeRobot(plant, context, closures, names, to_q, to_v, actuated, passive, np.array(gravity, dtype=float),
                      urdf)


@functools.lru_cache(maxsize=16)
def build_robot(params: Params) -> DrakeRobot:
    """The :class:`DrakeRobot` of ``params``, from the URDF and YAML the generator writes for it.

    Cached per Params object (hashable by identity; a Params is immutable). Only gravity is taken
    from ``params`` directly; everything else comes from the two texts.
    """
    urdf, sidecar = _urdf_and_yaml(params)
    return robot_from_text(urdf, sidecar, params.gravity, source=params.source)


@dataclass(frozen=True, eq=False)
class DiscretePlant:
    """Drake's discrete (SAP) plant of the closed robot: welds as ``AddWeldConstraint``, motors as
    ``AddJointActuator`` on the sliders.

    Attributes:
        plant: the finalised discrete plant, time step ``time_step`` s.
        context: a prepared context (inertia shared as in the continuous plant); clone it.
        to_drake_q, to_drake_v: tree index (URDF order) -> Drake slot, as in :class:`DrakeRobot`.
        time_step: s.
    """

    plant: MultibodyPlant
    context: Context
    closures: tuple[tuple[Frame, Frame], ...]
    to_drake_q: np.ndarray
    to_drake_v: np.ndarray
    time_step: float


@functools.lru_cache(maxsize=8)
def build_discrete_plant(params: Params, time_step: float) -> DiscretePlant:
    r"""Drake's own closed-loop plant of I.Ca.Ro.: :func:`closed_loop_plant` with the two welds and
    motors on the sliders, the platform's inertia shared across the welds (the leaves are massless)."""
    robot = build_robot(params)
    plant = closed_loop_plant(robot.urdf, params.gravity, time_step, joints=robot.joint_names,
                              welds=[(fa.name(), fb.name()) for fa, fb in robot.closures],
                              actuated=[robot.joint_names[k] for k in robot.actuated])
    joints = [plant.GetJointByName(n) for n in robot.joint_names]
    closures = tuple((plant.GetFrameByName(fa.name()), plant.GetFrameByName(fb.name())) for fa, fb in robot.closures)
    context = plant.CreateDefaultContext()
    share_inertia_across_welds(plant, context, list(closures))
    return DiscretePlant(plant, context, closures, np.array([j.position_start() for j in joints], dtype=int),
                         np.array([j.velocity_start() for j in joints], dtype=int), float(time_step))


def _drake_order(robot: DrakeRobot, x: np.ndarray, slots: np.ndarray) -> np.ndarray:
    """Tree-order x in Drake's slots (by joint name)."""
    if robot.same_order:
        return x
    out = np.empty(len(x))
    out[slots] = x
    return out


def set_positions(robot: DrakeRobot, context: Context, q: np.ndarray) -> None:
    """Write tree-order positions q into ``context``."""
    robot.plant.SetPositions(context, _drake_order(robot, q, robot.to_drake_q))


def set_velocities(robot: DrakeRobot, context: Context, v: np.ndarray) -> None:
    """Write tree-order velocities v into ``context``."""
    robot.plant.SetVelocities(context, _drake_order(robot, v, robot.to_drake_v))


def weld_residual(closures: tuple[tuple[Frame, Frame], ...], context: Context) -> np.ndarray:
    """r(q) (6 per weld): per weld (A_k, B_k), (log R_AB, p_AB in A) from ``Frame.CalcPose``,
    (angular; linear), Drake's order; rad and m."""
    r = np.empty(6 * len(closures))
    for k, (fa, fb) in enumerate(closures):
        X_AB = fb.CalcPose(context, fa).GetAsMatrix34()  # [R_AB | p_AB]
        r[6 * k:6 * k + 3] = log_so3(X_AB[:, :3])
        r[6 * k + 3:6 * k + 6] = X_AB[:, 3]
    return r


def tree_inverse_dynamics(robot: DrakeRobot, context: Context, vdot: np.ndarray) -> np.ndarray:
    r"""τ_tree = M v̇ + C v - τ_g (tree order, N or N m) at the state in ``context``.

    ``CalcInverseDynamics(context, v̇, forces)`` subtracts the applied ``forces``; gravity is one of
    the plant's force elements, so ``forces`` must come from ``CalcForceElementsContribution``
    (an empty ``MultibodyForces`` would leave gravity out).
    """
    plant = robot.plant
    forces = MultibodyForces(plant)
    plant.CalcForceElementsContribution(context, forces)
    if robot.same_order:
        return plant.CalcInverseDynamics(context, vdot, forces)
    x = np.empty(len(vdot))
    x[robot.to_drake_v] = vdot
    return plant.CalcInverseDynamics(context, x, forces)[robot.to_drake_v]


def native_inverse_dynamics(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    """What Drake's ``CalcInverseDynamics`` returns at the sliders for the assembled motion (the shared closure on Drake's tree), N.

    The tree's generalised forces at the three actuated joints for the closed-loop (q, v, v̇), with
    gravity, on the tree whose platform inertia is shared a third per leg across the welds (the
    engine's model): Drake's API knows nothing of the welds, so each leg carries only its own bodies
    and its third of the platform, and no weld force passes between the legs. This is the answer a
    user gets silently; reported as a finding, far from the closed-chain τ_a of
    the engine's ``inverse_dynamics``. Shapes and errors as there.
    """
    a_qa, a_qd, a_qdd, single = as_motion(qa, qda, qdda)
    robot = build_robot(params)
    context = robot.new_context()
    motion = closure.closed_motion(NAME, params, a_qa, a_qd, a_qdd)
    n = a_qa.shape[0]
    tau = np.empty((n, len(robot.actuated)))
    for k in range(n):
        set_positions(robot, context, motion.q[k])
        set_velocities(robot, context, motion.v[k])
        tau[k] = tree_inverse_dynamics(robot, context, motion.a[k])[robot.actuated]
    return tau[0] if single else tau


DEFAULT_TIME_STEP = 1e-3
"""s: a step of Drake's discrete plant at which the SAP welds hold to a few µm (see :func:`simulate`)."""


def simulate(params: Params, qa0: object, qda0: object, tau_of_t: TauFunction, dt: float,
             duration: float) -> Simulation:
    r"""Drake's own simulation of the closed robot: the discrete SAP plant, step ``dt``.

    The plant (:func:`build_discrete_plant`) has the two closures as ``AddWeldConstraint``
    welds and the sliders driven by ``AddJointActuator``. SAP solves each step implicitly (a
    convex problem in v_{n+1}, then q_{n+1} = q_n + dt v_{n+1}), with each weld a stiff compliant
    constraint: the method is first order in ``dt`` and its welds yield a little by construction
    (``residual``, :func:`weld_residual`). The state starts assembled by the shared closure.

    The actuator forces ``tau_of_t(t, qa, qda)`` (N, shape (3,)) are held over each step, sampled at
    its start t_k from the state at t_k. ``qdda[k]`` is the step's mean acceleration
    (v_{k+1} - v_k)/dt at the sliders (for the last sample, of one more step).

    Args:
        qa0: m, shape (3,); qda0: m/s, shape (3,).
        dt: s, the discrete plant's time step (:data:`DEFAULT_TIME_STEP` is a good one); duration: s.

    Raises:
        InputError: bad arguments or a non-finite force; ReachError: the motion leaves the
            workspace cube or a leg's stroke (names the step); ClosureError at the start.
    """
    qa0, qda0, dt, duration = as_initial_state(qa0, qda0, dt, duration)
    robot = build_robot(params)
    start = closure.joint_state(NAME, params, qa0, qda0)
    discrete = build_discrete_plant(params, float(dt))
    plant = discrete.plant
    context = discrete.context.Clone()
    A = robot.actuated
    x = np.empty(len(start.q))
    x[discrete.to_drake_q] = start.q
    plant.SetPositions(context, x)
    x[discrete.to_drake_v] = start.v
    plant.SetVelocities(context, x)
    actuation = plant.get_actuation_input_port()
    motors = [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices()]
    # actuator order -> qa order, by joint name
    order = [list(robot.joint_names).index(m.joint().name()) for m in motors]
    slot = [list(A).index(k) for k in order]
    simulator = Simulator(plant, context)
    simulator.Initialize()

    steps = int(round(duration / dt))
    K = steps + 1
    out_q, out_v = np.empty((K + 1, len(start.q))), np.empty((K + 1, len(start.q)))
    out_tau, res = np.empty((K, 3)), np.empty(K)
    for k in range(K + 1):
        out_q[k] = plant.GetPositions(context)[discrete.to_drake_q]
        out_v[k] = plant.GetVelocities(context)[discrete.to_drake_v]
        if k == K:
            break
        q = out_q[k]
        closure.check_workspace(params, q[None, A], k)
        closure.check_stroke(params, q[None], k)
        res[k] = float(np.max(np.abs(weld_residual(discrete.closures, context))))
        t = k * dt
        f = as_force(f"tau_of_t at step {k}", tau_of_t(t, q[A].copy(), out_v[k][A].copy()))
        out_tau[k] = f
        actuation.FixValue(context, f[slot])
        simulator.AdvanceTo((k + 1) * dt)
    qdda = (out_v[1:, A] - out_v[:-1, A]) / dt
    return Simulation(np.arange(K) * dt, out_q[:K, A], out_v[:K, A], qdda, out_tau, out_q[:K], out_v[:K], res)


inverse_dynamics, forward_dynamics, joint_state = closure.engine_calls(NAME)


__all__ = ["DEFAULT_TIME_STEP", "NAME", "DiscretePlant", "DrakeRobot", "JointState", "Simulation",
           "build_discrete_plant", "build_robot", "forward_dynamics", "inverse_dynamics", "joint_state",
           "native_inverse_dynamics", "robot_from_text", "simulate", "tree_inverse_dynamics", "weld_residual"]
