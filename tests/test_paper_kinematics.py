"""icaro.paper.kinematics: the chain of eqs (2)-(11) closes, FK inverts IK, and reach errors name the leg."""

from __future__ import annotations

import numpy as np
import pytest

import icaro
from icaro.paper import kinematics as kin


def _rot_x(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rot_y(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _hom(R=np.eye(3), t=(0.0, 0.0, 0.0)):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def test_chain_closes_on_the_platform(params, states):
    """Composing eqs (2), (3), (5), (10), (11) from the joint positions lands on D_i = p + e_i."""
    qa = states[0][:50]
    q = kin.joint_positions(params, qa)
    p = kin.platform_position(params, qa)
    e = kin.attachment_offsets(params)
    for n in range(len(qa)):
        for i in range(3):
            q1, q2, q3, q4, q5 = q[n, i]
            T = (_hom(kin.LEG_ROTATIONS[i]) @ _hom(t=(q1, 0, 0)) @ _hom(_rot_x(q2))
                 @ _hom(t=(-params.c, 0, -q3)) @ _hom(_rot_x(q4)) @ _hom(_rot_y(q5)))
            np.testing.assert_allclose(T[:3, 3], p[n] + e[i], atol=1e-12)
            # {D} keeps the leg's fixed orientation: the platform does not rotate.
            np.testing.assert_allclose(T[:3, :3], kin.LEG_ROTATIONS[i], atol=1e-12)


def test_attachment_offsets_perpendicular_and_symmetric(params):
    e = kin.attachment_offsets(params)
    for i in range(3):
        assert e[i] @ kin.AXES[i] == 0.0
        assert np.linalg.norm(e[i]) == pytest.approx(params.e)
        # Leg i is leg 1 rotated by R_i (eq. 5).
        np.testing.assert_allclose(kin.LEG_ROTATIONS[i] @ e[0], e[i])


def test_forward_inverts_inverse(params, states):
    qa = states[0]
    p = kin.platform_position(params, qa)
    np.testing.assert_allclose(kin.actuated_from_platform(params, p), qa, atol=1e-15)
    assert kin.platform_position(params, qa[0]).shape == (3,)


def test_joint_positions_shape_and_mode(params):
    q = kin.joint_positions(params, params.workspace_center + params.c)
    assert q.shape == (3, 5)
    # The translational mode, checked by composing the rotations rather than restating q4 = -q2:
    # the U-joint undoes joint 2, so {D} keeps the leg's base orientation (eqs 2, 10, 11).
    for i in range(3):
        R = _rot_x(q[i, 1]) @ _rot_x(q[i, 3]) @ _rot_y(q[i, 4])
        np.testing.assert_allclose(R, np.eye(3), atol=1e-15)
    # At home every leg is the same by symmetry.
    np.testing.assert_allclose(q, q[[1, 2, 0]])


def test_body_poses_single_and_batch(params, states):
    qa = states[0][:5]
    batch = kin.body_poses(params, qa)
    one = kin.body_poses(params, qa[3])
    for b, o in zip(batch, one):
        np.testing.assert_allclose(b[3], o)
    np.testing.assert_allclose(batch.o_B, batch.o_C)  # {B} and {C} share the U-joint centre


def test_reach_errors_name_sample_and_leg(params):
    home = params.workspace_center + params.c
    qa = np.tile(home, (4, 1))
    # Leg 1 singular: D_1 on the x axis needs p_y = p_z = e/sqrt(2).
    qa[2, 1:] = params.e / np.sqrt(2) + params.c
    with pytest.raises(icaro.ReachError, match=r"sample 2, leg 1: q_3 = .* singularity margin"):
        kin.check_reach(params, qa)
    far = np.tile(home, (3, 1))
    far[1, 0] = 2.0 + params.c  # p_x = 2 m: legs 2 and 3 cannot reach
    with pytest.raises(icaro.ReachError, match=r"sample 1, leg 2: .* beyond the leg's reach"):
        kin.joint_positions(params, far)


@pytest.mark.parametrize("bad,msg", [
    (np.zeros((4, 2)), r"'qa': expected shape \(3,\) or \(N, 3\)"),
    (np.zeros((0, 3)), r"'qa': expected shape"),
    (np.array([[0.5, np.nan, 0.5]]), r"'qa': non-finite value at sample 0"),
    ("abc", r"'qa': expected an array of numbers"),
])
def test_bad_shapes(params, bad, msg):
    with pytest.raises(icaro.InputError, match=msg):
        kin.joint_positions(params, bad)
