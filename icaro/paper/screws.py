"""Differential kinematics of I.Ca.Ro. with screws: eqs (12)-(39) of the paper (docs/model.md section 3).

Screws are 6-vectors in Plücker coordinates as the paper writes them: a twist is (ω; v), a
wrench is (f; m), force first (:data:`WRENCH_LAYOUT`), so that the two pair by the reciprocal
product. The body wrenches of :mod:`icaro.paper.virtual_work` use the other layout, (m; f), which
pairs with a twist by the plain dot product; the names say which (``wrench_fm``, ``wrench_mf``). Joint screws and the reciprocal screws are written in frame {1}: origin at the platform
point p, axes of {0}. Body twists x_{j,i} = (ω; v_G) use the velocity of the body's centre of mass.

The body list, :data:`BODIES`, is leg-major: slider, link 1, link 2, cross for legs 1, 2, 3, then
the platform, 13 bodies in all. The body Jacobians J_{j,i} of eqs (28)-(37) come stacked as an array
of shape (N, 13, 6, 3) in {0}.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._arrays import as_states, same_shape
from .kinematics import AXES, LEG_ROTATIONS, LegGeometry, attachment_offsets, check_reach, leg_geometry, link_rotations
from ..params import Params

WRENCH_LAYOUT = "(f; m)"
"""A wrench here is force then moment (ray coordinates), paired with a twist (ω; v) by the reciprocal product of eqs (17), (18)."""

LEG_BODIES: tuple[str, ...] = ("slider", "link1", "link2", "cross")
BODIES: tuple[tuple[str, int | None], ...] = tuple(
    (name, leg) for leg in range(3) for name in LEG_BODIES
) + (("platform", None),)
"""(body name, leg index or None) for every body, in the order of the stacked arrays."""


def reciprocal_product(twist: np.ndarray, wrench_fm: np.ndarray) -> np.ndarray:
    """$ ∘ W = f·v + m·ω for a twist (ω; v) and a wrench (f; m), over the last axis: the product
    by which the paper tests reciprocity and forms J_x, J_q (eqs 17, 18)."""
    return np.einsum("...k,...k->...", twist[..., :3], wrench_fm[..., 3:]) + np.einsum(
        "...k,...k->...", twist[..., 3:], wrench_fm[..., :3]
    )


def joint_screws(params: Params, qa: object) -> np.ndarray:
    """Unit screws of the five joints of every leg in frame {1}, shape (N, 3 legs, 5, 6) (eqs 12-16).

    $_1 = (0; a_i), $_2 = (a_i; r_A × a_i), $_3 = (0; s_3), $_4 = (a_i; e_i × a_i),
    $_5 = (y_C; e_i × y_C), with r_A = q_1 a_i - p a point of the axis of joint 2 relative to p,
    and y_C = R_i y the axis of joint 5 (the cross keeps orientation R_i: q_4 = -q_2).
    """
    qa, single = as_states("qa", qa)
    leg = leg_geometry(params, qa)
    n = qa.shape[0]
    ax = np.broadcast_to(AXES, (n, 3, 3))
    e_i = np.broadcast_to(attachment_offsets(params), (n, 3, 3))
    r_A = qa[:, :, None] * AXES[None] - (qa - params.c)[:, None, :]
    y_C = np.broadcast_to(LEG_ROTATIONS[:, :, 1], (n, 3, 3))
    zero = np.zeros_like(ax)
    screws = np.stack(
        [
            np.concatenate([zero, ax], axis=-1),
            np.concatenate([ax, np.cross(r_A, ax)], axis=-1),
            np.concatenate([zero, leg.s3], axis=-1),
            np.concatenate([ax, np.cross(e_i, ax)], axis=-1),
            np.concatenate([y_C, np.cross(e_i, y_C)], axis=-1),
        ],
        axis=2,
    )
    return screws[0] if single else screws


def reciprocal_screws(params: Params, qa: object) -> np.ndarray:
    """S^r_i, shape (N, 3 legs, 6), layout (f; m): a unit force along a_i through D_i, in {1} (the text
    after eq. 16; used in eqs 17, 18).

    S^r_i = (a_i; e_i × a_i) is reciprocal to the passive joints 2-5 of leg i (it is coplanar with
    joints 2 and 4, meets joint 5 and is perpendicular to joint 3), and not to joint 1.
    """
    qa, single = as_states("qa", qa)
    n = qa.shape[0]
    ax = np.broadcast_to(AXES, (n, 3, 3))
    e_i = np.broadcast_to(attachment_offsets(params), (n, 3, 3))
    wrench_fm = np.concatenate([ax, np.cross(e_i, ax)], axis=-1)
    return wrench_fm[0] if single else wrench_fm


def jacobians_xq(params: Params, qa: object) -> tuple[np.ndarray, np.ndarray]:
    """J_x and J_q of J_x ṗ = J_q q̇_a, from the reciprocal products (eqs 17-19); both are I.

    Row i of J_x is S^r_i ∘ (0; e_k) over the platform's unit translations e_k; J_q is diagonal
    with S^r_i ∘ $_{1,i}.
    """
    qa, single = as_states("qa", qa)
    Sr = reciprocal_screws(params, qa)
    unit_translations = np.concatenate([np.zeros((3, 3)), np.eye(3)], axis=-1)
    J_x = reciprocal_product(unit_translations[None, None, :, :], Sr[:, :, None, :])
    J_q = np.zeros_like(J_x)
    di = np.arange(3)
    J_q[:, di, di] = reciprocal_product(joint_screws(params, qa)[:, :, 0, :], Sr)
    return (J_x[0], J_q[0]) if single else (J_x, J_q)


def constraint_matrix(params: Params, qa: object) -> np.ndarray:
    """A_i of q̇_{p,i} = A_i q̇_a for the passive rates (q̇_2, q̇_3, q̇_4, q̇_5) of leg i (eqs 20-27).

    With v = ṗ = q̇_a (J_x = J_q = I): q̇_{2,i} = vᵀ(a_i × s_{3,i}) / q_{3,i} (23),
    q̇_{3,i} = vᵀ s_{3,i} (24), q̇_{4,i} = -q̇_{2,i}, q̇_{5,i} = 0. Shape (N, 3 legs, 4, 3).
    """
    qa, single = as_states("qa", qa)
    leg = leg_geometry(params, qa)
    J_q2 = leg.y_A / leg.q3[..., None]
    A = np.stack([J_q2, leg.s3, -J_q2, np.zeros_like(J_q2)], axis=2)
    return A[0] if single else A


class BodyKinematics(NamedTuple):
    """Stacked kinematic terms of the 13 bodies of :data:`BODIES`, all in {0}, SI units.

    Attributes:
        jacobian: J_{j,i} of x_{j,i} = J_{j,i} q̇_a, twist (ω; v_G), shape (N, 13, 6, 3) (eqs 28-37).
        omega: ω of each body, rad/s, (N, 13, 3).
        omega_dot_bias: J̇_ω q̇_a, the angular acceleration at q̈_a = 0, rad/s², (N, 13, 3) (eq. 39).
        accel_bias: J̇_v q̇_a, the centre-of-mass acceleration at q̈_a = 0, m/s², (N, 13, 3) (eq. 39).
        inertia: ^0I = ^0R I ^0Rᵀ about the centre of mass, kg m², (N, 13, 3, 3) (eq. 40).
        com: centre-of-mass positions, m, (N, 13, 3).
    """

    jacobian: np.ndarray
    omega: np.ndarray
    omega_dot_bias: np.ndarray
    accel_bias: np.ndarray
    inertia: np.ndarray
    com: np.ndarray


def body_masses(params: Params) -> np.ndarray:
    """Masses of the 13 bodies of :data:`BODIES`, kg, shape (13,)."""
    return np.array([params.body(name).mass for name, _ in BODIES])


def body_kinematics(params: Params, qa: np.ndarray, qda: np.ndarray, *, check: bool = True) -> BodyKinematics:
    """Twist Jacobians, velocity-product accelerations and inertias of every body (eqs 28-39).

    ``qa`` and ``qda`` have shape (N, 3). With ω_{i} = a_i q̇_{2,i}, the passive accelerations at
    q̈_a = 0 are q̈_2 = -2 q̇_3 q̇_2 / q_3 and q̈_3 = q_3 q̇_2², and, r being the centre of mass
    relative to the point q_1 a_i on the axis of joint 2 (eq. 33):

    - slider (30, 31): ω = 0, v_G = a_i q̇_{1,i};
    - link 1 (32-34): v_G = a_i q̇_1 + ω × r_1, bias ω̇ × r_1 + ω × (ω × r_1);
    - link 2 (35-37): v_G = a_i q̇_1 + ω × r_2 + s_3 q̇_3,
      bias ω̇ × r_2 + ω × (ω × r_2) + 2 q̇_3 ω × s_3 + s_3 q̈_3;
    - cross and platform: ω = 0, v_G = ṗ = q̇_a (the cross only translates with D_i).
    """
    if check:
        check_reach(params, qa)
    leg = leg_geometry(params, qa)
    n = qa.shape[0]
    b = {name: params.body(name) for name in ("slider", "link1", "link2", "cross", "platform")}
    ax = np.broadcast_to(AXES, (n, 3, 3))                  # a_i, (N, leg, 3)
    R_0A = link_rotations(leg)                               # (N, leg, 3, 3)

    # Passive rates and their velocity-product accelerations, eqs (23), (24), (39).
    J_q2 = leg.y_A / leg.q3[..., None]                           # dq2/dqa, (N, leg, 3)
    q2d = np.einsum("nik,nk->ni", J_q2, qda)
    q3d = np.einsum("nik,nk->ni", leg.s3, qda)
    q2dd_bias = -2.0 * q3d * q2d / leg.q3
    q3dd_bias = leg.q3 * q2d**2

    r1 = np.einsum("nijk,k->nij", R_0A, b["link1"].com)
    r2 = np.einsum("nijk,k->nij", R_0A, b["link2"].com - np.array([params.c, 0.0, 0.0])) + leg.q3[..., None] * leg.s3
    omega = ax * q2d[..., None]
    omega_dot = ax * q2dd_bias[..., None]

    J = np.zeros((n, 13, 6, 3))
    Jl = J[:, :12].reshape(n, 3, 4, 6, 3)                  # view: (N, leg, body, 6, 3)
    sel = np.einsum("nij,ik->nijk", ax, np.eye(3))         # a_i ⊗ e_i: v = a_i q̇_{1,i}
    Jl[:, :, 0, 3:] = sel
    for k, r in ((1, r1), (2, r2)):
        Jl[:, :, k, :3] = np.einsum("nij,nik->nijk", ax, J_q2)
        Jl[:, :, k, 3:] = sel + np.einsum("nij,nik->nijk", np.cross(ax, r), J_q2)
    Jl[:, :, 2, 3:] += np.einsum("nij,nik->nijk", leg.s3, leg.s3)
    Jl[:, :, 3, 3:] = np.eye(3)
    J[:, 12, 3:] = np.eye(3)

    W = np.zeros((n, 13, 3))
    Wd = np.zeros((n, 13, 3))
    Ab = np.zeros((n, 13, 3))
    Wl, Wdl, Abl = (x[:, :12].reshape(n, 3, 4, 3) for x in (W, Wd, Ab))
    for k, r in ((1, r1), (2, r2)):
        Wl[:, :, k] = omega
        Wdl[:, :, k] = omega_dot
        Abl[:, :, k] = np.cross(omega_dot, r) + np.cross(omega, np.cross(omega, r))
    Abl[:, :, 2] += 2.0 * q3d[..., None] * np.cross(omega, leg.s3) + q3dd_bias[..., None] * leg.s3

    inertia = np.empty((n, 13, 3, 3))
    Il = inertia[:, :12].reshape(n, 3, 4, 3, 3)
    Il[:, :, 0] = np.einsum("iab,bc,idc->iad", LEG_ROTATIONS, b["slider"].inertia, LEG_ROTATIONS)
    Il[:, :, 1] = np.einsum("niab,bc,nidc->niad", R_0A, b["link1"].inertia, R_0A)
    Il[:, :, 2] = np.einsum("niab,bc,nidc->niad", R_0A, b["link2"].inertia, R_0A)
    Il[:, :, 3] = np.einsum("iab,bc,idc->iad", LEG_ROTATIONS, b["cross"].inertia, LEG_ROTATIONS)
    inertia[:, 12] = b["platform"].inertia

    o_S = qa[:, :, None] * AXES[None]                     # q_1 a_i, (N, leg, 3)
    com = np.empty((n, 13, 3))
    cl = com[:, :12].reshape(n, 3, 4, 3)
    cl[:, :, 0] = o_S + np.einsum("iab,b->ia", LEG_ROTATIONS, b["slider"].com)
    cl[:, :, 1] = o_S + r1
    cl[:, :, 2] = o_S + r2
    cl[:, :, 3] = leg.D + np.einsum("iab,b->ia", LEG_ROTATIONS, b["cross"].com)
    com[:, 12] = qa - params.c + b["platform"].com
    return BodyKinematics(J, W, Wd, Ab, inertia, com)


def body_twists(params: Params, qa: object, qda: object) -> np.ndarray:
    """x_{j,i} = J_{j,i} q̇_a, twists (ω; v_G) of the 13 bodies in {0}, shape (N, 13, 6) (eq. 28)."""
    qa, single = as_states("qa", qa)
    ad, _ = as_states("qda", qda)
    same_shape(("qa", "qda"), (qa, ad))
    k = body_kinematics(params, qa, ad)
    x = np.einsum("nbkj,nj->nbk", k.jacobian, ad)
    return x[0] if single else x


def body_accelerations(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    """ẋ'_{j,i} = J_{j,i} q̈_a + J̇_{j,i} q̇_a, (ω̇; a_G) of the 13 bodies in {0}, (N, 13, 6) (eqs 38, 39)."""
    qa, single = as_states("qa", qa)
    ad, _ = as_states("qda", qda)
    add, _ = as_states("qdda", qdda)
    same_shape(("qa", "qda", "qdda"), (qa, ad, add))
    k = body_kinematics(params, qa, ad)
    x = np.einsum("nbkj,nj->nbk", k.jacobian, add)
    x[..., :3] += k.omega_dot_bias
    x[..., 3:] += k.accel_bias
    return x[0] if single else x


__all__ = [
    "BODIES",
    "BodyKinematics",
    "LegGeometry",
    "body_accelerations",
    "body_kinematics",
    "body_masses",
    "body_twists",
    "constraint_matrix",
    "jacobians_xq",
    "joint_screws",
    "reciprocal_product",
    "reciprocal_screws",
]
