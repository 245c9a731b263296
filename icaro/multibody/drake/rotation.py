"""Rotation vectors of Drake's poses for the closure residual (:mod:`.tree`) and the weld
residual of the native plants (:mod:`icaro.icaro_robot.drake`): φ = θn with R = exp([φ]×), |φ| ≤ π, rad.

Written on Python floats: a dozen numpy calls on 3 x 3 arrays cost more than the arithmetic, and
the closure residual is evaluated at every sample of a motion.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np


def log_so3(R: np.ndarray) -> np.ndarray:
    """The rotation vector phi of R (R = exp([phi]x)), rad; |phi| <= pi."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R.tolist()
    return np.array(_rotation_vector(0.5 * (r21 - r12), 0.5 * (r02 - r20), 0.5 * (r10 - r01), r00 + r11 + r22,
                                     lambda: R))


def log_relative(Xa: list, Xb: list) -> tuple[float, float, float]:
    """log_so3(R_b R_aᵀ) from the rows of two poses as nested lists ([[r00, r01, r02, p0], ...], what
    ``RigidTransform.GetAsMatrix34().tolist()`` gives), rad: the entries of R_b R_aᵀ it needs, in
    Python floats (a dozen numpy calls on 3 x 3 arrays cost more than the arithmetic)."""
    (a00, a01, a02, _), (a10, a11, a12, _), (a20, a21, a22, _) = Xa
    (b00, b01, b02, _), (b10, b11, b12, _), (b20, b21, b22, _) = Xb
    # R_ij = b_i . a_j (rows of R_b and R_a)
    trace = (b00 * a00 + b01 * a01 + b02 * a02) + (b10 * a10 + b11 * a11 + b12 * a12) + \
        (b20 * a20 + b21 * a21 + b22 * a22)
    wx = 0.5 * ((b20 * a10 + b21 * a11 + b22 * a12) - (b10 * a20 + b11 * a21 + b12 * a22))
    wy = 0.5 * ((b00 * a20 + b01 * a21 + b02 * a22) - (b20 * a00 + b21 * a01 + b22 * a02))
    wz = 0.5 * ((b10 * a00 + b11 * a01 + b12 * a02) - (b00 * a10 + b01 * a11 + b02 * a12))
    return _rotation_vector(wx, wy, wz, trace, lambda: np.array(Xb)[:, :3] @ np.array(Xa)[:, :3].T)


def _rotation_vector(wx: float, wy: float, wz: float, trace: float,
                     rotation: Callable[[], np.ndarray]) -> tuple[float, float, float]:
    r"""The rotation vector θn of a rotation R from its antisymmetric part (wx, wy, wz) = sin θ n and
    its trace 1 + 2 cos θ. For cos θ > 0: θ/sin θ times the first; below sin θ = 1e-4 (a closure
    near closed, the usual case) by its series 1 + sin²θ/6, exact there to 1e-17 and without 0/0 at
    θ = 0. For cos θ <= 0, where θ/sin θ grows to infinity at θ = π and multiplies the rounding of
    the antisymmetric part (1e-10 rad at θ = π - 2e-6), the axis from the symmetric part
    :math:`(R + R^\top)/2 - \cos\theta\,I = (1 - \cos\theta)\,n n^\top` of ``rotation()`` (R, 3 x 3),
    its row of largest diagonal (n_i² >= 1/3), signed by the antisymmetric part."""
    sin2 = wx * wx + wy * wy + wz * wz
    if sin2 < 1e-8 and trace > 1.0:  # sin θ < 1e-4, cos θ > 0: θ/sin θ = 1 + sin²θ/6 + O(sin⁴θ)
        f = 1.0 + sin2 / 6.0
        return f * wx, f * wy, f * wz
    cos = min(1.0, max(-1.0, 0.5 * (trace - 1.0)))
    sin = math.sqrt(sin2)
    theta = math.atan2(sin, cos)
    if cos > 0.0:
        f = theta / sin
        return f * wx, f * wy, f * wz
    R = rotation()
    B = 0.5 * (R + R.T) - cos * np.eye(3)
    n = B[int(np.argmax(np.diag(B)))]
    n = n / np.linalg.norm(n)
    n = n if n @ np.array([wx, wy, wz]) >= 0 else -n
    return tuple((theta * n).tolist())


__all__ = ["log_relative", "log_so3"]
