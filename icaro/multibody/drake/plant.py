r"""Drake's ``MultibodyPlant`` of a robot's spanning tree and of its closures: what every Drake model of
icaro is built from (the tree of :mod:`.tree`, the plant of :mod:`.native`, I.Ca.Ro.'s plants of
:mod:`icaro.icaro_robot.drake`).

Three things Drake needs that a URDF does not say (each pinned by a test):

- a URDF without a ``world`` link: Drake would float its root on a quaternion joint, so the root is
  welded to the world before ``Finalize()`` (:func:`new_plant`);
- gravity (Drake's default is -9.81 m/s^2 along z of {0}, not every robot's), set before
  ``Finalize()``;
- massless bodies at a weld (CAD leaf links; I.Ca.Ro.'s ``leg2_D``, ``leg3_D``): the tree's mass
  matrix is singular in their joints and Drake's discrete solver cannot use it. Bodies joined by a
  weld move as one rigid body whose spatial inertia is the sum of theirs, so moving a share of it
  across each weld (expressed at the weld, where the paired frames coincide) changes neither the
  motion nor the forces on the joints, only how the internal weld wrenches split
  (:func:`share_inertia_across_welds`, with Drake's ``CalcSpatialInertia`` of the welded group,
  written into a context with ``RigidBody.SetSpatialInertiaInBodyFrame``).

The URDF is parsed strictly (``Parser.SetStrictParsing``): a parser warning, such as an inertia
Drake finds physically invalid and would replace, is an error, so Drake never models something
other than the file the other engines load.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import DiscreteContactApproximation, MultibodyPlant
from pydrake.multibody.tree import BodyIndex, Frame, RigidBody, SpatialInertia
from pydrake.systems.framework import Context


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


__all__ = ["closed_loop_plant", "new_plant", "share_inertia_across_welds"]
