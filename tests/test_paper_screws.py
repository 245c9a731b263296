"""icaro.paper.screws: reciprocity, J_x = J_q = I, and every Jacobian against finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from icaro.paper import kinematics as kin
from icaro.paper import screws
from tests.helpers import com_and_rotation as _com_and_rotation

H = 1e-6  # central differences: truncation ~ H^2 |q'''| ~ 1e-12, round-off ~ 1e-16 / H ~ 1e-10


def test_reciprocal_screws_are_reciprocal_to_passive_joints(params, states):
    qa = states[0]
    S = screws.joint_screws(params, qa)        # (N, leg, joint, 6)
    Sr = screws.reciprocal_screws(params, qa)  # (N, leg, 6)
    prod = screws.reciprocal_product(S, Sr[:, :, None, :])
    np.testing.assert_allclose(prod[..., 1:], 0.0, atol=1e-14)
    np.testing.assert_allclose(prod[..., 0], 1.0, atol=1e-14)
    # ...and to no joint of another leg's actuated axis (no accidental degeneracy).
    assert np.all(np.abs(screws.reciprocal_product(S[:, 0, 0], Sr[:, 1])) < 1e-14)


def test_jacobians_xq_are_identity(params, states):
    J_x, J_q = screws.jacobians_xq(params, states[0])
    np.testing.assert_allclose(J_x, np.broadcast_to(np.eye(3), J_x.shape), atol=1e-15)
    np.testing.assert_allclose(J_q, np.broadcast_to(np.eye(3), J_q.shape), atol=1e-15)


def test_joint_screws_match_joint_motion(params, states):
    """Moving one passive joint of the chain moves the point p (as a point of the last body) as its screw says."""
    qa = states[0][:3]
    q = kin.joint_positions(params, qa)
    S = screws.joint_screws(params, qa)
    # Joint 3 translates along s_3 (eq. 12), the unit vector from leg i's axis to D_i, computed here
    # from D_i = p + e_i alone: D_i less its projection on a_i, normalised.
    D = kin.platform_position(params, qa)[:, None, :] + kin.attachment_offsets(params)[None]
    radial = D - np.einsum("nik,ik->ni", D, kin.AXES)[..., None] * kin.AXES
    np.testing.assert_allclose(S[:, :, 2, 3:], radial / np.linalg.norm(radial, axis=-1, keepdims=True), atol=1e-14)
    # Joint 2 is the axis a_i through q_1 a_i: its moment vanishes there.
    r_A = q[:, :, 0, None] * kin.AXES - kin.platform_position(params, qa)[:, None, :]
    moment_at_A = S[:, :, 1, 3:] - np.cross(r_A, S[:, :, 1, :3])
    np.testing.assert_allclose(moment_at_A, 0.0, atol=1e-15)


def test_constraint_matrix_against_finite_differences(params, states):
    qa, qda, _ = states
    A = screws.constraint_matrix(params, qa)                      # (N, leg, 4, 3)
    rates = np.einsum("nipj,nj->nip", A, qda)
    q_plus = kin.joint_positions(params, qa + H * qda)
    q_minus = kin.joint_positions(params, qa - H * qda)
    fd = (q_plus - q_minus)[..., 1:] / (2 * H)
    np.testing.assert_allclose(rates, fd, rtol=0, atol=1e-7)


def test_body_jacobians_against_finite_differences(params, states):
    """v_G is d/dt of the centre of mass (eq. 28); ω is the axial vector of Ṙ Rᵀ."""
    qa, qda, _ = states
    twists = screws.body_twists(params, qa, qda)
    (c_p, R_p), (c_m, R_m) = _com_and_rotation(params, qa + H * qda), _com_and_rotation(params, qa - H * qda)
    v_fd = (c_p - c_m) / (2 * H)
    np.testing.assert_allclose(twists[..., 3:], v_fd, atol=1e-7)
    _, R0 = _com_and_rotation(params, qa)
    W = np.einsum("nbij,nbkj->nbik", (R_p - R_m) / (2 * H), R0)
    w_fd = np.stack([W[..., 2, 1], W[..., 0, 2], W[..., 1, 0]], axis=-1)
    np.testing.assert_allclose(twists[..., :3], w_fd, atol=1e-7)


def test_body_accelerations_against_finite_differences(params, states):
    """(ω̇; a_G) of eqs (38), (39) against central differences of the twists along q(t)."""
    qa, qda, qdda = states

    def twist_at(t):
        return screws.body_twists(params, qa + qda * t + 0.5 * qdda * t * t, qda + qdda * t)

    acc = screws.body_accelerations(params, qa, qda, qdda)
    fd = (twist_at(H) - twist_at(-H)) / (2 * H)
    np.testing.assert_allclose(acc, fd, atol=1e-6)


def test_body_list(params):
    assert len(screws.BODIES) == 13
    assert screws.body_masses(params).sum() == pytest.approx(
        3 * sum(params.body(b).mass for b in screws.LEG_BODIES) + params.body("platform").mass)


def test_centres_of_mass_match_the_body_poses(params, states):
    qa = states[0]
    com, _ = _com_and_rotation(params, qa)  # o + R c from the position kinematics alone
    np.testing.assert_allclose(screws.body_kinematics(params, qa, np.zeros_like(qa)).com, com, rtol=0, atol=1e-14)
