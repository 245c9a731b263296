"""The robot's stick figure from Pinocchio's own frames: where each joint and link is, along a motion.

For the 3D views of the reports (:mod:`icaro._viewer`): the points are the world placements
Pinocchio computes (``pin.framesForwardKinematics``) at the assembled joint vectors of the tree,
so the figure shows the robot the engine simulates, closed by the shared closure on Pinocchio's
tree (:func:`icaro.icaro_robot.pinocchio.joint_state` for I.Ca.Ro.), not the paper model's kinematics. Any tree ``pin.Model`` works
(the reference robot, or a robot of ``icaro check`` read from its URDF).

Points (base frame {0}, m): every joint's origin (``oMi``), named after the joint; every link
frame (URDF ``BODY`` frame), named after the link; and, for a prismatic joint, the origin it
slides from (its placement at q = 0, named ``<joint>@0``), so a slider's guide shows. A point that
sits on its parent point at every sample (within 1 nm) is not drawn apart: it is that point.
Segments join each point to its nearest ancestor point in the kinematic tree; the loops close
visually where welded frames coincide.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin


_COINCIDE = 1e-9  # m: a link frame this close to its anchor at every sample is not drawn apart


class StickFigure(NamedTuple):
    """Points and segments of a robot along a motion.

    Attributes:
        points: name -> positions in {0}, m, shape (K, 3), in tree order.
        segments: (name, name) pairs drawn as links.
    """

    points: dict[str, np.ndarray]
    segments: list[tuple[str, str]]


def stick_figure(model: pin.Model, q: np.ndarray) -> StickFigure:
    """The stick figure of a tree ``model`` at the joint vectors ``q``, shape (K, nq) (module docstring)."""
    Q = np.atleast_2d(np.asarray(q, dtype=float))
    data = model.createData()
    K = Q.shape[0]
    joint_pos = np.empty((K, model.njoints, 3))
    frame_pos = np.empty((K, model.nframes, 3))
    zero_pos = np.empty((K, model.njoints, 3))
    for k in range(K):
        pin.framesForwardKinematics(model, data, Q[k])
        for j in range(model.njoints):
            joint_pos[k, j] = data.oMi[j].translation
            parent = model.parents[j]
            zero_pos[k, j] = (data.oMi[parent] * model.jointPlacements[j]).translation if j else 0.0
        for f in range(model.nframes):
            frame_pos[k, f] = data.oMf[f].translation

    points: dict[str, np.ndarray] = {}
    segments: list[tuple[str, str]] = []

    def add(name: str, pos: np.ndarray, up: str | None) -> str:
        """Add a point joined to ``up``, unless it sits on ``up`` all along: the name standing for it."""
        if up is not None and np.max(np.abs(pos - points[up])) <= _COINCIDE:
            return up
        name = name if name not in points else f"{name}#{len(points)}"
        points[name] = pos
        if up is not None:
            segments.append((up, name))
        return name

    anchor: dict[int, str | None] = {}  # frame id -> the point standing for it (None: nothing above)
    for f, frame in enumerate(model.frames):
        up = anchor.get(frame.parentFrame) if f else None
        if frame.type == pin.FrameType.JOINT and frame.parentJoint > 0:
            j = frame.parentJoint
            if model.joints[j].shortname().startswith(("JointModelP", "JointModelPrismatic")):
                up = add(f"{model.names[j]}@0", zero_pos[:, j], up)
            anchor[f] = add(model.names[j], joint_pos[:, j], up)
        elif frame.type == pin.FrameType.BODY:
            anchor[f] = add(frame.name, frame_pos[:, f], up)
        else:
            anchor[f] = up
    return StickFigure(points, segments)


__all__ = ["StickFigure", "stick_figure"]
