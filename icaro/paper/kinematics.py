"""Position kinematics of I.Ca.Ro.: joint positions and body poses from the actuated joints.

Frames (docs/model.md section 2): {0} the base; leg i's frames are leg 1's pre-multiplied by the fixed
rotation ``LEG_ROTATIONS[i]`` (eq. 5), so that a_i, the leg's actuated axis, is the i-th axis of
{0}; the platform frame {1} sits at p with the identity orientation (eq. 1).
All arrays carry a leading sample axis; leg quantities carry a leg axis after it.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._arrays import as_states
from ..errors import ReachError
from ..params import Params

LEG_ROTATIONS: np.ndarray = np.array(
    [
        np.eye(3),
        [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]],
    ]
)
"""R_0,leg_i of eq. (5), shape (3, 3, 3): leg i's frame in {0}; a_i = LEG_ROTATIONS[i][:, 0]."""
LEG_ROTATIONS.setflags(write=False)

AXES: np.ndarray = np.eye(3)
"""a_i, the actuated axes in {0} (row i): the x, y and z axes."""
AXES.setflags(write=False)


def attachment_offsets(params: Params) -> np.ndarray:
    """e_i, rows of shape (3, 3), in {0}: D_i = p + e_i (the text after eq. 1; our reading of the signs,
    docs/model.md section 2).

    e_1 = -(e/√2)(0, 1, 1), e_2 = -(e/√2)(1, 0, 1), e_3 = -(e/√2)(1, 1, 0).
    """
    return -(params.e / np.sqrt(2.0)) * (1.0 - np.eye(3))


def platform_position(params: Params, qa: object) -> np.ndarray:
    """Forward kinematics, p = q_a - c (1, 1, 1), m in {0}: the a_i component of D_i is q_{1,i} - c (eq. 8)
    and p_i, since e_i has none along a_i (docs/model.md section 2).

    Args:
        qa: actuated joint positions q_{1,i}, m, shape (3,) or (N, 3).
    """
    qa, single = as_states("qa", qa)
    p = qa - params.c
    return p[0] if single else p


def actuated_from_platform(params: Params, p: object) -> np.ndarray:
    """Inverse kinematics of the actuated joints, q_{1,i} = D_{i,a_i} + c = p_i + c (eq. 9)."""
    a, single = as_states("p", p)
    q = a + params.c
    return q[0] if single else q


class LegGeometry(NamedTuple):
    """Per-leg quantities of a batch of states, each with shape (N, 3 legs, ...), in {0}.

    Attributes:
        q2: q_{2,i}, rad, (N, 3).
        q3: q_{3,i}, m, (N, 3): distance of D_i from the axis a_i.
        s3: unit vector of joint 3, from the axis toward D_i, (N, 3, 3).
        y_A: a_i × s_{3,i}, (N, 3, 3), the y axis of {A}.
        D: attachment points D_i, m, (N, 3, 3).
    """

    q2: np.ndarray
    q3: np.ndarray
    s3: np.ndarray
    y_A: np.ndarray
    D: np.ndarray


def leg_geometry(params: Params, qa: np.ndarray) -> LegGeometry:
    """Joints 2 and 3 of every leg from the actuated positions ``qa`` of shape (N, 3) (eqs 8, 9).

    q_{2,i} = atan2(D_y, -D_z) and q_{3,i} = hypot(D_y, D_z) in leg i's coordinates (we use
    hypot where the paper divides by sin q_{2,i}). No reach check: see :func:`check_reach`.
    """
    p = qa - params.c
    D = p[:, None, :] + attachment_offsets(params)[None, :, :]
    # The component of D_i perpendicular to a_i: D with its i-th coordinate zeroed.
    D_perp = D * (1.0 - np.eye(3))
    q3 = np.sqrt(np.einsum("nik,nik->ni", D_perp, D_perp))
    with np.errstate(invalid="ignore", divide="ignore"):  # q3 = 0 is reported by check_reach
        s3 = D_perp / q3[..., None]
    y_A = np.cross(AXES[None, :, :], s3)
    # Leg coordinates of s3: (0, sin q2, -cos q2) = R_i^T s3.
    s3_leg = np.einsum("iab,nia->nib", LEG_ROTATIONS, s3)
    q2 = np.arctan2(s3_leg[..., 1], -s3_leg[..., 2])
    return LegGeometry(q2=q2, q3=q3, s3=s3, y_A=y_A, D=D)


def check_reach(params: Params, qa: object, *, first_sample: int = 0) -> None:
    """Raise :class:`ReachError` unless every q_{3,i} lies within ``params.q3_range``.

    Below the range the state is within the singularity margin (q_{3,i} -> 0 puts D_i on the leg's
    axis, where the passive rates of eq. 23 divide by zero); above it the leg cannot reach.
    The message names the first offending sample (counted from ``first_sample``, for a block cut
    out of a longer batch) and leg.
    """
    qa, _ = as_states("qa", qa)
    q3 = leg_geometry(params, qa).q3
    lo, hi = params.q3_range
    bad = (q3 < lo) | (q3 > hi) | ~np.isfinite(q3)
    if bad.any():
        n, i = np.unravel_index(int(np.argmax(bad.ravel())), bad.shape)
        v = q3[n, i]
        why = "within the singularity margin" if v < lo else "beyond the leg's reach"
        raise ReachError(
            f"sample {first_sample + n}, leg {i + 1}: q_3 = {v:.6g} m is {why} (allowed range [{lo:g}, {hi:g}] m)"
        )


def joint_positions(params: Params, qa: object, *, check: bool = True) -> np.ndarray:
    """All 15 joint positions from the actuated ones, shape (3 legs, 5) or (N, 3, 5).

    Column j-1 holds q_{j,i}: q_1 = q_a (m), q_2 (rad), q_3 (m), q_4 = -q_2 (rad), q_5 = 0 (rad),
    the translational assembly mode of docs/model.md section 2.
    """
    qa, single = as_states("qa", qa)
    if check:
        check_reach(params, qa)
    leg = leg_geometry(params, qa)
    q = np.stack([qa, leg.q2, leg.q3, -leg.q2, np.zeros_like(leg.q2)], axis=-1)
    return q[0] if single else q


def link_rotations(geometry: LegGeometry) -> np.ndarray:
    """^0R_A = ^0R_B = R_i Rot_x(q_{2,i}), shape (N, 3, 3, 3): columns a_i, a_i × s_3, -s_3 (eqs 2, 3)."""
    axes = np.broadcast_to(AXES, geometry.s3.shape)
    return np.stack([axes, geometry.y_A, -geometry.s3], axis=-1)


class BodyPoses(NamedTuple):
    """Orientation (in {0}) and frame origin (m, in {0}) of every body, with a leading sample axis.

    Leg bodies carry a leg axis: rotations (N, 3, 3, 3), origins (N, 3, 3); the platform's rotation
    is the identity, its origin p of shape (N, 3).
    """

    R_0S: np.ndarray
    o_S: np.ndarray
    R_0A: np.ndarray
    o_A: np.ndarray
    R_0B: np.ndarray
    o_B: np.ndarray
    R_0C: np.ndarray
    o_C: np.ndarray
    o_1: np.ndarray


def body_poses(params: Params, qa: object, *, check: bool = True) -> BodyPoses:
    """Pose of every body frame from the actuated positions (eqs 2, 3, 5, 10, 11).

    {S} = Trans(q_1 a_i) R_i, {A} = {S} Rot_x(q_2), {B} = {A} Trans(-c, 0, -q_3),
    {C} = {B} Rot_x(q_4) (orientation R_i, since q_4 = -q_2), origin D_i; {1} at p.
    """
    qa, single = as_states("qa", qa)
    if check:
        check_reach(params, qa)
    leg = leg_geometry(params, qa)
    n = qa.shape[0]
    R_i = np.broadcast_to(LEG_ROTATIONS, (n, 3, 3, 3))
    o_S = qa[:, :, None] * AXES[None, :, :]
    R_0A = link_rotations(leg)
    o_B = o_S - params.c * AXES[None] + leg.q3[..., None] * leg.s3
    poses = BodyPoses(R_0S=R_i, o_S=o_S, R_0A=R_0A, o_A=o_S, R_0B=R_0A, o_B=o_B,
                      R_0C=R_i, o_C=leg.D, o_1=qa - params.c)
    if single:
        poses = BodyPoses(*(x[0] for x in poses))
    return poses


def joint_origins(params: Params, qa: object) -> dict[str, np.ndarray]:
    """Points to draw the robot, in {0}, m: "S", "A", "B", "D" of shape (..., 3 legs, 3) and "p".

    "S" is the slider's origin on the axis a_i, "A" the origin of {A} (the same point: joint 2 is
    coaxial with joint 1), "B" the origin of {B} (the end of link 2 at the U joint) and "D" the
    attachment point D_i; "B" and "D" coincide.
    """
    poses = body_poses(params, qa)
    return {"S": poses.o_S, "A": poses.o_A, "B": poses.o_B, "D": poses.o_C, "p": poses.o_1}
