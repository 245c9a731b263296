r"""I.Ca.Ro.'s actuator-force regressor from Pinocchio's joint-torque regressor.

Pinocchio gives the tree's regressor, τ_tree = Y_tree(q, v, \dot v) π_tree
(``pin.computeJointTorqueRegressor``, gravity from ``model.gravity``), with π_tree the ten dynamic
parameters of every joint's body in that joint's frame, Pinocchio's order
(m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz; I about the joint frame's origin).
The actuator forces follow through the same elimination of the closure forces as the engine's
inverse dynamics (:func:`icaro.multibody.closed_chain.inverse_dynamics`, :math:`\tau_a = N^\top
\tau_{tree}`), with N the null basis of the shared closure (:func:`icaro.multibody.closed_chain.null_basis`,
v = N q̇_a) at each sample closed by :func:`icaro.icaro_robot.closure.closed_motion`:

.. math:: Y_a = N^\top Y_{tree}, \qquad \tau_a = Y_a\, \pi_{tree}.

To compare with a regressor on the parameter set's bodies, π_tree is written as a linear map of
the bodies' parameters, π_tree = P π. The map follows how the loader builds the tree, read back
from the ``pin.Model``: the slider, link 1, link 2 and cross of every leg are the joint bodies of
``leg{i}_q1`` ... ``leg{i}_q4`` in the body's own frame; the platform is merged into ``leg1_q5``
through its fixed joint (^{D_1}M_1) and a third of the result is moved across each weld onto
``leg2_q5`` and ``leg3_q5`` (:func:`icaro.multibody.pinocchio.constraints.share_welded_inertia`). The map is built with
Pinocchio's own ``SE3.act`` on inertias (linear in the dynamic parameters) and checked against the
model's inertias (:func:`tree_map`). Nothing of the paper's model is used.

Units: Y_a in N per unit of each parameter (kg, kg m, kg m²).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .._arrays import as_motion
from ..errors import ParamsError
from ..multibody.closed_chain import project_to_coordinates
from ..multibody.pinocchio.tree import joint_torque_regressor
from ..params import BODY_NAMES, Params
from . import closure
from .pinocchio import NAME, build_model

_LEG_BODIES = ("slider", "link1", "link2", "cross")  # joints leg{i}_q1 .. leg{i}_q4
_MAP_RTOL = 1e-12


def body_dynamic_parameters(params: Params, name: str) -> np.ndarray:
    """Pinocchio's dynamic parameters of body ``name`` in its own frame, shape (10,)."""
    b = params.body(name)
    return np.array(pin.Inertia(b.mass, np.asarray(b.com), np.asarray(b.inertia)).toDynamicParameters())


def _action_matrix(M: pin.SE3) -> np.ndarray:
    """X with dyn(M.act(Y)) = X dyn(Y): the action of M on dynamic parameters, shape (10, 10).

    The action is linear in the dynamic parameters; its columns are found by differences from a
    well-conditioned inertia (exact up to round-off).
    """
    base = np.array([2.0, 0.1, -0.2, 0.3, 3.0, 0.1, 3.0, 0.1, 0.2, 3.0])

    def act(x):
        return np.array(M.act(pin.Inertia.FromDynamicParameters(x)).toDynamicParameters())

    y0 = act(base)
    return np.stack([act(base + np.eye(10)[k]) - y0 for k in range(10)], axis=1)


def tree_map(params: Params) -> np.ndarray:
    """P with π_tree = P π (module docstring), shape (10 n_joints, 50); checked on ``params``.

    π stacks the bodies of :data:`icaro.params.BODY_NAMES` (ten each, Pinocchio's order, about the
    body frame's origin); the three legs share their bodies' parameters.

    Raises:
        ParamsError: the map does not reproduce the model's inertias (the URDF's bodies do not sit
            where this map expects them).
    """
    robot = build_model(params)
    model = robot.model
    nj = model.njoints - 1
    P = np.zeros((10 * nj, 10 * len(BODY_NAMES)))
    col = {name: 10 * k for k, name in enumerate(BODY_NAMES)}
    for leg in (1, 2, 3):
        for j, name in enumerate(_LEG_BODIES, start=1):
            jid = model.getJointId(f"leg{leg}_q{j}")
            P[10 * (jid - 1):10 * jid, col[name]:col[name] + 10] = np.eye(10)
    # The platform: fixed child of leg1_D, merged into joint leg1_q5 at the frame's placement.
    f_platform = model.frames[model.getFrameId("platform")]
    jp = f_platform.parentJoint
    X_platform = _action_matrix(f_platform.placement)
    share = 1.0 / (len(robot.closure_frames) + 1)
    P[10 * (jp - 1):10 * jp, col["platform"]:col["platform"] + 10] = share * X_platform
    for fa, fb in robot.closure_frames:
        frame_a, frame_b = model.frames[fa], model.frames[fb]
        if frame_b.parentJoint != jp:
            raise ParamsError(f"{params.source}: a weld does not end on the platform's joint")
        X_weld = _action_matrix(frame_a.placement * frame_b.placement.inverse())
        ja = frame_a.parentJoint
        P[10 * (ja - 1):10 * ja, col["platform"]:col["platform"] + 10] += share * X_weld @ X_platform
    pi = np.concatenate([body_dynamic_parameters(params, name) for name in BODY_NAMES])
    got = P @ pi
    want = tree_parameters(params)
    if np.max(np.abs(got - want)) > _MAP_RTOL * max(1.0, float(np.max(np.abs(want)))):
        raise ParamsError(f"{params.source}: the body-to-joint map does not reproduce the Pinocchio model's "
                          f"inertias (max difference {np.max(np.abs(got - want)):.3g})")
    return P


def tree_parameters(params: Params) -> np.ndarray:
    """π_tree: the dynamic parameters of the model's joints as built (after the welds' shares)."""
    model = build_model(params).model
    return np.concatenate([np.array(model.inertias[j].toDynamicParameters()) for j in range(1, model.njoints)])


def actuator_regressor_tree(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    r"""Y_a with τ_a = Y_a π_tree, shape (3, 10 n_joints) or (N, 3, 10 n_joints) (module docstring).

    Per sample: the shared closure (Newton from I.Ca.Ro.'s geometric guess) gives (q, v, \dot v) and
    J_c, Pinocchio's joint-torque regressor of the tree gives Y_tree
    (:func:`icaro.multibody.pinocchio.tree.joint_torque_regressor`, the description's joint order,
    which is the order of the model's joints :func:`tree_map` reads), and Nᵀ carries it to the
    actuators (:func:`icaro.multibody.closed_chain.project_to_coordinates`, the one projection every
    regressor through a closed chain uses).
    """
    a_qa, a_qd, a_qdd, single = as_motion(qa, qda, qdda)
    tree, s = closure.tree_and_structure(params, NAME)
    motion = closure.closed_motion(NAME, params, a_qa, a_qd, a_qdd)
    n = a_qa.shape[0]
    Y_tree = np.array([joint_torque_regressor(tree, motion.q[k], motion.v[k], motion.a[k]) for k in range(n)])
    out = project_to_coordinates(s, motion, Y_tree)
    return out[0] if single else out


def actuator_regressor(params: Params, qa: object, qda: object, qdda: object) -> np.ndarray:
    """Y with τ_a = Y π on the parameter set's bodies: :func:`actuator_regressor_tree` times :func:`tree_map`.

    Only the geometry and gravity of ``params`` matter for Y (the map is checked on its bodies).
    Shape (3, 50) or (N, 3, 50).
    """
    return actuator_regressor_tree(params, qa, qda, qdda) @ tree_map(params)


__all__ = ["actuator_regressor", "actuator_regressor_tree", "body_dynamic_parameters", "tree_map",
           "tree_parameters"]
