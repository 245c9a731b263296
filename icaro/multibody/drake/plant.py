r"""The Drake model of I.Ca.Ro.: the spanning tree from the URDF, the loop closures from its YAML.

A :class:`DrakeRobot` holds what never changes for one parameter set: the finalised continuous
``MultibodyPlant`` of the tree (``time_step = 0``, used for kinematics and dynamics), a prepared
``Context`` (cloned per call, never mutated by a public function), the closure frame pairs and the
index maps from joint names to Drake's position / velocity slots.

Three things Drake needs here that a URDF does not say (each pinned by a test):

- the URDF has no ``world`` link, so Drake would give ``base`` a quaternion floating joint (22
  positions, 21 velocities): ``base`` is welded to the world before ``Finalize()``;
- gravity comes from the parameter set (Drake's default is -9.81 m/s^2 along z of {0}, not this
  robot's), set before ``Finalize()``;
- the leaf links ``leg2_D`` and ``leg3_D`` are massless, so the tree's mass matrix is singular in
  their joints and Drake's forward dynamics and discrete solver cannot use it. Bodies joined by a weld
  move as one rigid body whose spatial inertia is the sum of theirs, so moving a share of the platform's
  spatial inertia across each weld (expressed at the weld, where the paired frames coincide) changes
  neither the motion nor the actuator forces, only how the internal weld wrenches split. The share is
  computed with Drake's ``CalcSpatialInertia`` of the welded group and written into the context with
  ``RigidBody.SetSpatialInertiaInBodyFrame`` (:func:`share_inertia_across_welds`); the URDF keeps the
  physical bodies.

The URDF is parsed strictly (``Parser.SetStrictParsing``): a parser warning, such as an inertia
Drake finds physically invalid and would replace, is an error, so Drake never models something
other than the file the other engines load.

Coordinates are always mapped by joint name (``Joint.position_start()``), never by position: the
tree vectors the engine returns are in the URDF's order of its 15 one-dof joints.
"""

from __future__ import annotations

import functools
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import DiscreteContactApproximation, MultibodyPlant
from pydrake.multibody.tree import BodyIndex, Frame, RigidBody, SpatialInertia
from pydrake.systems.framework import Context

from ...errors import ParamsError
from ...params import Params
from ..sidecar import closures_from_yaml
from ..urdf import urdf_text, yaml_text


def _urdf_and_yaml(params: Params) -> tuple[str, str]:
    """The URDF + YAML texts the project's generator (:mod:`icaro.multibody.urdf`) writes for ``params``."""
    return urdf_text(params), yaml_text(params)


def tree_joint_names(urdf: str, source: str) -> tuple[str, ...]:
    """Names of the URDF's movable joints in document order (the order of the tree vectors q, v)."""
    try:
        root = ET.fromstring(urdf)
    except ET.ParseError as exc:
        raise ParamsError(f"{source}: not valid URDF XML ({exc})") from None
    return tuple(j.get("name", "") for j in root.iter("joint") if j.get("type") != "fixed")


def new_plant(urdf: str, gravity: np.ndarray, time_step: float = 0.0, *, root: str = "base") -> MultibodyPlant:
    """A ``MultibodyPlant`` of the tree, not yet finalised: its root welded to the world, gravity set.

    Args:
        urdf: the spanning tree's URDF text.
        gravity: m/s^2, shape (3,), in {0} (= Drake's world frame).
        time_step: s; 0 for the continuous plant, > 0 for a discrete one.
        root: the URDF's root link (``world`` is Drake's world body already: nothing to weld).
    """
    plant = MultibodyPlant(time_step)  # a named variable: a temporary passed to Parser crashes
    parser = Parser(plant)
    # Strict: a warning (say, an inertia Drake finds physically invalid and replaces) is an error,
    # so Drake never silently models something other than the URDF the other engines load.
    parser.SetStrictParsing()
    parser.AddModelsFromString(urdf, "urdf")
    # No world link in the URDF: without this weld Drake floats the root on a quaternion joint.
    if root != "world":
        plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(root))
    # Drake's default gravity is -9.81 along z; I.Ca.Ro.'s "down" is -(1, 1, 1)/sqrt(3).
    plant.mutable_gravity_field().set_gravity_vector(np.asarray(gravity, dtype=float))
    return plant


def closed_loop_plant(urdf: str, gravity: np.ndarray, time_step: float, *, root: str = "base",
                      joints: Sequence[str] = (), welds: Sequence[tuple[str, str]] = (),
                      balls: Sequence[tuple[str, str]] = (), actuated: Sequence[str] = ()) -> MultibodyPlant:
    r"""Drake's own closed-loop plant, finalised: discrete (SAP), the closures as Drake constraints.

    ``AddWeldConstraint`` (frames a and b coincide: ``welds``) and ``AddBallConstraint`` (their
    origins coincide: ``balls``) work only on a discrete SAP plant (a continuous plant raises
    "Continuous time does not support constraints"). SAP treats each one as a stiff, near-rigid
    compliant constraint solved implicitly once per step: its answer is first order in
    ``time_step``. The position limits of ``joints`` are lifted (SAP would enforce them as
    constraints; the models compared are limit-free), and each joint in ``actuated`` gets an
    ``AddJointActuator`` without effort limit (a URDF without ``<transmission>`` has none).

    Args:
        urdf, gravity, root: as :func:`new_plant`; time_step: s, > 0.
        joints: names of the joints whose limits are lifted.
        welds, balls: (link a, link b) names of the 6d and 3d closures (their body frames).
        actuated: joint names, in the order of the actuation input port.
    """
    plant = new_plant(urdf, gravity, time_step, root=root)
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kSap)
    for name in joints:
        plant.GetJointByName(name).set_position_limits([-math.inf], [math.inf])
    for name_a, name_b in welds:
        a, b = plant.GetBodyByName(name_a).body_frame(), plant.GetBodyByName(name_b).body_frame()
        plant.AddWeldConstraint(a.body(), a.GetFixedPoseInBodyFrame(), b.body(), b.GetFixedPoseInBodyFrame())
    for name_a, name_b in balls:
        a, b = plant.GetBodyByName(name_a).body_frame(), plant.GetBodyByName(name_b).body_frame()
        plant.AddBallConstraint(a.body(), a.GetFixedPoseInBodyFrame().translation(), b.body(),
                                b.GetFixedPoseInBodyFrame().translation())
    for name in actuated:
        plant.AddJointActuator(f"{name}_motor", plant.GetJointByName(name), math.inf)
    plant.Finalize()
    return plant


def share_inertia_across_welds(plant: MultibodyPlant, context: Context,
                               closures: Sequence[tuple[Frame, Frame]], *, heavier_donates: bool = False) -> None:
    r"""Move a share of each welded group's spatial inertia onto the bodies welded to it, in ``context``.

    The closures (leg-side frame A_k, platform-side frame B_k) are 6d welds. They are grouped by
    the welded group G of B_k's body (G: the bodies joined to it by fixed joints), the donor; with
    ``heavier_donates`` the donor of a closure is whichever side's group is the heavier (A_k and
    B_k swap roles when A_k's is). A closure with a side welded to the world is left alone (its
    inertia takes no part in the dynamics, and none may be moved there). With n closures onto G,
    G's spatial inertia is split in n + 1 equal parts: every body of G keeps 1/(n + 1) of its own,
    and the body of each A_k gains :math:`M_{G,A_k} / (n + 1)`, G's spatial inertia about A_k's
    origin expressed in A_k, which is Drake's ``CalcSpatialInertia(context, B_k, G)`` since A_k and
    B_k coincide when assembled (exact for welded bodies; module docstring). Must run before the
    context is used.
    """
    world = int(plant.world_body().index())

    def welded(frame: Frame) -> frozenset[int]:
        return frozenset(int(b.index()) for b in plant.GetBodiesWeldedTo(frame.body()))

    def mass(frame: Frame, group: frozenset[int]) -> float:
        return plant.CalcSpatialInertia(context, frame, [BodyIndex(i) for i in sorted(group)]).get_mass()

    groups: dict[frozenset[int], list[tuple[Frame, Frame]]] = {}
    for fa, fb in closures:
        ga, gb = welded(fa), welded(fb)
        if world in ga or world in gb:
            continue
        if heavier_donates and mass(fa, ga) > mass(fb, gb):
            fa, fb, gb = fb, fa, ga
        groups.setdefault(gb, []).append((fa, fb))
    for group, pairs in groups.items():
        indexes = [BodyIndex(i) for i in sorted(group)]
        share = 1.0 / (len(pairs) + 1)
        # Everything read before anything is written: the composite inertias need the original bodies.
        about_B = [plant.CalcSpatialInertia(context, fb, indexes) for _, fb in pairs]
        own = [plant.get_body(i).CalcSpatialInertiaInBodyFrame(context) for i in indexes]
        for i, M in zip(indexes, own):
            plant.get_body(i).SetSpatialInertiaInBodyFrame(context, _scaled(M, share))
        for (fa, _), M_GB_B in zip(pairs, about_B):
            leaf: RigidBody = fa.body()
            # M about A_k's origin in A_k (= about B_k in B_k), then to the leaf's body frame L.
            X_LA = fa.GetFixedPoseInBodyFrame()
            M_L = _scaled(M_GB_B, share).ReExpress(X_LA.rotation()).Shift(-X_LA.translation())
            total = leaf.CalcSpatialInertiaInBodyFrame(context)
            total += M_L
            leaf.SetSpatialInertiaInBodyFrame(context, total)


def _scaled(M: SpatialInertia, s: float) -> SpatialInertia:
    """s times a spatial inertia (same centre of mass and unit inertia, s times the mass)."""
    return SpatialInertia(M.get_mass() * s, M.get_com(), M.get_unit_inertia(), skip_validity_check=True)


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
    names = tree_joint_names(urdf, source)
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


__all__ = ["DiscretePlant", "DrakeRobot", "build_discrete_plant", "build_robot", "closed_loop_plant",
           "closures_from_yaml", "new_plant", "robot_from_text", "share_inertia_across_welds",
           "tree_joint_names"]
