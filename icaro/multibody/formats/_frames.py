"""Rigid transforms for the readers and writers of other formats (shared by the MJCF and SDFormat
readers and the MJCF writer): 4x4 homogeneous transforms and their URDF placements.

The placement of a child frame C in a parent frame P is ``T_PC`` (C's coordinates to P's); a
description's :class:`~icaro.multibody.description.Placement` is one with
:math:`R = R_z(\\text{yaw}) R_y(\\text{pitch}) R_x(\\text{roll})`.
"""

from __future__ import annotations

import math

import numpy as np

from ..description import Placement


def rpy_from_matrix(R: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix, with gimbal lock."""
    sy = math.hypot(R[0, 0], R[1, 0])
    if sy > 1e-9:
        return (math.atan2(R[2, 1], R[2, 2]), math.atan2(-R[2, 0], sy), math.atan2(R[1, 0], R[0, 0]))
    # pitch = +-pi/2: only yaw - roll (or yaw + roll) is defined; take roll = 0.
    return (0.0, math.atan2(-R[2, 0], sy), math.atan2(-R[0, 1], R[1, 1]))


def transform(R: np.ndarray | None = None, p: np.ndarray | None = None) -> np.ndarray:
    """T (4, 4) from a rotation R (3, 3) and a translation p (3,) (identity where None)."""
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    if p is not None:
        T[:3, 3] = p
    return T


def translation(p: np.ndarray) -> np.ndarray:
    return transform(None, np.asarray(p, dtype=float))


def axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """T (4, 4) of a rotation by ``angle`` (rad) about the unit ``axis`` through the origin (Rodrigues)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    K = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return transform(np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * (K @ K))


def inverse(T: np.ndarray) -> np.ndarray:
    """T⁻¹ of a rigid transform."""
    R, p = T[:3, :3], T[:3, 3]
    return transform(R.T, -R.T @ p)


def _clean(x: float) -> float:
    return 0.0 if abs(x) < 1e-300 else float(x)


def placement(T: np.ndarray) -> Placement:
    """The :class:`Placement` of a transform."""
    return Placement(tuple(_clean(v) for v in T[:3, 3]), tuple(_clean(v) for v in rpy_from_matrix(T[:3, :3])))  # type: ignore[arg-type]


__all__ = ["axis_rotation", "inverse", "placement", "rpy_from_matrix", "transform", "translation"]
