"""icaro.paper.virtual_work is generic: on serial arms nobody here wrote it reproduces pinocchio.rnea.

The Jacobians and accelerations of the bodies come from Pinocchio (any source would do); the
virtual-work summation, the inertial wrenches and the mass matrix are icaro's.
"""

from __future__ import annotations

import numpy as np
import pytest

from icaro.paper import virtual_work

pin = pytest.importorskip("pinocchio")
erd = pytest.importorskip("example_robot_data")


def _body_terms(model, data, com_frames, q, v, a):
    """Per body: twist Jacobian (ω; v_G) in the world frame, ω, ω̇, a_G, ^0I, mass."""
    pin.forwardKinematics(model, data, q, v, a)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    J, W, Wd, acc, inertia, mass = [], [], [], [], [], []
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for joint, fid in com_frames:
        Jf = pin.getFrameJacobian(model, data, fid, world)          # rows (v; ω) at the com
        J.append(np.vstack([Jf[3:], Jf[:3]]))
        vel = pin.getFrameVelocity(model, data, fid, world)
        ac = pin.getFrameClassicalAcceleration(model, data, fid, world)
        W.append(vel.angular)
        Wd.append(ac.angular)
        acc.append(ac.linear)
        R = data.oMf[fid].rotation
        inertia.append(R @ model.inertias[joint].inertia @ R.T)
        mass.append(model.inertias[joint].mass)
    return (np.array(J), np.array(W), np.array(Wd), np.array(acc), np.array(inertia), np.array(mass))


@pytest.mark.parametrize("robot_name", ["ur5", "panda"])
def test_virtual_work_reproduces_rnea(robot_name):
    robot = erd.load(robot_name)
    model = robot.model.copy()
    assert model.nq == model.nv
    com_frames = []
    for j in range(1, model.njoints):
        placement = pin.SE3(np.eye(3), model.inertias[j].lever)
        fid = model.addFrame(pin.Frame(f"com_{j}", j, 0, placement, pin.FrameType.OP_FRAME))
        com_frames.append((j, fid))
    data = model.createData()
    rng = np.random.default_rng(7)
    for _ in range(20):
        q = pin.randomConfiguration(model)
        v = rng.uniform(-2, 2, model.nv)
        a = rng.uniform(-5, 5, model.nv)
        J, W, Wd, acc, inertia, mass = _body_terms(model, data, com_frames, q, v, a)
        F = virtual_work.inertial_wrench(mass, inertia, W, Wd, acc, model.gravity.linear)
        tau = virtual_work.generalized_forces(J, F)
        ref = pin.rnea(model, model.createData(), q, v, a)
        assert np.max(np.abs(tau - ref)) <= 1e-9 * max(1.0, np.max(np.abs(ref)))
        M = virtual_work.mass_matrix(J, mass, inertia)
        ref_M = pin.crba(model, model.createData(), q)
        ref_M = np.triu(ref_M) + np.triu(ref_M, 1).T
        np.testing.assert_allclose(M, ref_M, atol=1e-9 * np.max(np.abs(ref_M)))
        twist = np.einsum("bkj,j->bk", J, v)
        T = virtual_work.kinetic_energy(twist, mass, inertia)
        assert T == pytest.approx(pin.computeKineticEnergy(model, model.createData(), q, v), rel=1e-10)


def test_a_wrong_wrench_is_seen():
    """generalized_forces is not blind: flipping one body's gravity changes τ."""
    robot = erd.load("ur5")
    model = robot.model.copy()
    j = model.njoints - 1
    fid = model.addFrame(pin.Frame("com", j, 0, pin.SE3(np.eye(3), model.inertias[j].lever), pin.FrameType.OP_FRAME))
    data = model.createData()
    q = pin.neutral(model)
    z = np.zeros(model.nv)
    J, W, Wd, acc, inertia, mass = _body_terms(model, data, [(j, fid)], q, z, z)
    F = virtual_work.inertial_wrench(mass, inertia, W, Wd, acc, model.gravity.linear)
    F_flipped = virtual_work.inertial_wrench(mass, inertia, W, Wd, acc, -model.gravity.linear)
    assert np.max(np.abs(virtual_work.generalized_forces(J, F) - virtual_work.generalized_forces(J, F_flipped))) > 1.0
