r"""Pinocchio's model of any closed-chain robot's spanning tree: the :class:`~icaro.multibody.tree.TreeModel`
of ``icaro.multibody.pinocchio`` (:data:`icaro.multibody.tree.ENGINE_MODULE`).

:func:`load_tree` builds the tree from ``description.tree_urdf`` (``pin.buildModelFromXML``; a URDF
carries no gravity, so ``model.gravity`` is set from ``description.gravity``) and returns a
:class:`PinocchioTree` (below: model and data apart). Every vector in and out is in the description's joint
order: Pinocchio numbers the joints depth-first through the tree, which differs from the URDF's order
when the URDF lists a branch's joints apart; the tree maps by joint name (:attr:`PinocchioTree.index`).

The closure rows follow :mod:`icaro.multibody.tree`, all in world coordinates: per closure (a, b) the
frames' world placements (``computeJointJacobians`` then ``updateFramePlacement``), the residual
:math:`[p_b - p_a;\ \log_3(R_b R_a^\top)]` (equal to :math:`R_a \log_3(R_a^\top R_b)`, since
:math:`R \log_3(X) = \log_3(R X R^\top)`), and :math:`J_c = J_b - J_a` from
``getFrameJacobian(..., LOCAL_WORLD_ALIGNED)`` (rows: the origin's velocity, then the angular
velocity). The drift γ is the same difference of ``getFrameClassicalAcceleration(...,
LOCAL_WORLD_ALIGNED)`` after ``forwardKinematics(q, v, 0)``: the classical acceleration of each
origin and the angular acceleration, at zero joint accelerations, so that
:math:`\ddot r = J_c \dot v + \gamma` where the loop is closed. The tree's dynamics are Pinocchio's:
τ = ``rnea``, M = ``crba`` (upper triangle, symmetrised here), b = ``nonLinearEffects``, U =
``computePotentialEnergy``; the identification regressor is ``computeJointTorqueRegressor``
(:func:`joint_torque_regressor`).

Pinocchio's own closed-loop paths, which do not share icaro's closed-chain algebra, are
:mod:`.native` (``pin.constraintDynamics``, ``pin.rnea`` on the tree); :data:`FACTS` states the proximal
settings they run with (:data:`.constraints.PROXIMAL_MU` ..., Pinocchio's one set).

Model and data apart, as Pinocchio's own ``Model`` / ``Data``: a :class:`PinocchioModel` (the
``pin.Model``, index maps, closure frames) is immutable and cached per description; a
:class:`PinocchioTree`, the evaluator, adds one ``pin.Data`` (working buffers) that every call
reuses: it is not to be shared between threads, and :func:`load_tree` returns a new one each call.
Units: m, rad, s, kg, N, N m.
"""

from __future__ import annotations

import functools
from typing import Sequence

import numpy as np
import pinocchio as pin

from ...errors import DescriptionError
from ..description import RobotDescription
from ..tree import engine_facts
from .constraints import BAUMGARTE_OMEGA, PROXIMAL_ACCURACY, PROXIMAL_MAX_ITER, PROXIMAL_MU

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_BODY = pin.FrameType.BODY
_placement, _jacobian = pin.updateFramePlacement, pin.getFrameJacobian
_classical_acceleration = pin.getFrameClassicalAcceleration

REGRESSOR_PARAMETERS = ("m", "m*c_x", "m*c_y", "m*c_z", "I_xx", "I_xy", "I_yy", "I_xz", "I_yz", "I_zz")
"""The ten dynamic parameters of a body in :func:`joint_torque_regressor`'s columns, Pinocchio's order:
mass (kg), first moment (kg m) and rotational inertia about the joint frame's origin (kg m²), all in
the joint's frame (the frame of the joint whose child the body is, at q = 0 of that joint)."""

FACTS = engine_facts(  # the static facts are the registry's (readable without importing the engine)
    "pinocchio",
    native_forward=("pin.constraintDynamics (Pinocchio's proximal KKT solve of the tree with one "
                    "RigidConstraintModel per closure: CONTACT_6D for a weld, CONTACT_3D for a point contact, "
                    "at the two frames, LOCAL), Baumgarte stabilisation (Kp = w^2, Kd = 2w, "
                    f"w = {BAUMGARTE_OMEGA:g} rad/s), proximal mu = {PROXIMAL_MU:g}, RK4 on (q, v)"),
    file_parsers=("Pinocchio 4.1's MJCF parser (buildModelAndLegacyConstraintsFromMJCF) reads the tree, inertias "
                  "and joint refs as MuJoCo does (mass matrix within 5e-16) and returns a CONTACT_3D per connect and "
                  "a CONTACT_6D per weld, but misreads equalities between sites: at a home where MuJoCo's own "
                  "constraints hold to 2e-16 its constraints are 0.21 m (five-bar) and 0.13 (leg) off; equalities "
                  "between bodies it reads right (1e-16). This build has no SDFormat parser (no buildModelFromSDF). "
                  "icaro builds Pinocchio's tree from the description"),
    regularisation=("none in the tree (pin.rnea, pin.crba take massless bodies as they are: M singular there, "
                    "the closed chain's N^T M N is not). The native path (pin.constraintDynamics) cannot "
                    "factorise a joint whose subtree is massless: only then, a share of the welded partner's "
                    "inertia is moved across each 6d weld (exact for welded bodies: N^T M N unchanged)"),
)


def _frame(model: pin.Model, name: str, source: str) -> int:
    if not model.existFrame(name, _BODY):
        raise DescriptionError(f"{source}: link {name!r} is not a frame of the Pinocchio model")
    return model.getFrameId(name, _BODY)


class PinocchioModel:
    """The compiled tree in Pinocchio, immutable: built once from the description and shared by every
    :class:`PinocchioTree` of it (:func:`load_model` caches one per description; nothing writes into it).

    Attributes:
        description: the robot.
        model: the ``pin.Model`` of the tree (joints in Pinocchio's depth-first order, gravity set).
        index: Pinocchio's velocity index of each joint of the description, shape (nv,):
            ``x_pin[index] = x`` for a joint vector x in the description's order.
        closure_frames: (frame id of a, frame id of b, rows) per closure.
    """

    def __init__(self, description: RobotDescription) -> None:
        source = description.source
        try:
            model = pin.buildModelFromXML(description.tree_urdf)
        except (ValueError, RuntimeError) as exc:
            raise DescriptionError(f"{source}: Pinocchio cannot build the tree ({exc})") from None
        if model.nq != model.nv or model.nv != description.nv:
            raise DescriptionError(f"{source}: Pinocchio built nq = {model.nq}, nv = {model.nv} for "
                                   f"{description.nv} one-dof joints")
        model.gravity.linear = np.array(description.gravity, dtype=float)
        index = []
        for name in description.joint_names:
            if not model.existJointName(name):
                raise DescriptionError(f"{source}: joint {name!r} is not in the Pinocchio model")
            index.append(model.joints[model.getJointId(name)].idx_v)
        self.description, self.model, self.rows = description, model, description.constraint_rows
        self.index = _frozen(np.array(index, dtype=int))
        self.inverse_index = _frozen(np.argsort(self.index))  # x = x_pin[index]; x_pin = x[inverse_index]
        self.identity = bool(np.array_equal(self.index, np.arange(model.nv)))
        self.closure_frames = tuple((_frame(model, c.frame_a, source), _frame(model, c.frame_b, source), c.rows)
                                    for c in description.closures)
        # Regressor columns in the description's order: the body of joint k is the block of its joint id.
        jids = [model.getJointId(name) for name in description.joint_names]
        self.regressor_columns = _frozen(np.concatenate([np.arange(10 * (j - 1), 10 * j) for j in jids]))


def _frozen(x: np.ndarray) -> np.ndarray:
    x.flags.writeable = False
    return x


class PinocchioTree:
    """The spanning tree in Pinocchio (:class:`~icaro.multibody.tree.TreeModel`; module docstring): an
    evaluator, the shared :class:`PinocchioModel` and its own working buffers (one ``pin.Data``), which
    every call reuses: one evaluator per thread (:func:`load_tree` makes a new one each call).

    Attributes:
        compiled: the :class:`PinocchioModel`; description, model, index, closure_frames: its own.
        data: the evaluator's ``pin.Data``.
    """

    engine = "pinocchio"

    def __init__(self, compiled: PinocchioModel) -> None:
        self.compiled, self.description, model = compiled, compiled.description, compiled.model
        self.model, self.index, self.inverse_index = model, compiled.index, compiled.inverse_index
        self._identity, self.closure_frames, self.rows = compiled.identity, compiled.closure_frames, compiled.rows
        self._regressor_columns = compiled.regressor_columns
        self.data = model.createData()
        self._zero = np.zeros(model.nv)
        self._lower = np.tril_indices(model.nv, -1)
        # Working buffers of closure() and drift(), and per closure the views of its rows in them
        # (copied out at return): the hot path allocates nothing else.
        m = self.rows
        self._r, self._J, self._gamma = np.empty(m), np.empty((m, model.nv)), np.empty(m)
        self._closure_views, self._drift_views, i = [], [], 0
        for fa, fb, n in self.closure_frames:
            self._closure_views.append((fa, fb, n == 6, self._r[i:i + 3], self._r[i + 3:i + n], self._J[i:i + n]))
            self._drift_views.append((fa, fb, n, self._gamma[i:i + n]))
            i += n

    # -- order mapping -------------------------------------------------------------------------------
    def to_pinocchio(self, x: np.ndarray) -> np.ndarray:
        """A joint vector in the description's order -> Pinocchio's order."""
        return x if self._identity else x.take(self.inverse_index)

    def from_pinocchio(self, x: np.ndarray) -> np.ndarray:
        """A joint vector in Pinocchio's order -> the description's order."""
        return x if self._identity else x.take(self.index)

    # -- TreeModel -----------------------------------------------------------------------------------
    def closure(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(r, J_c) at q (nv,): residual (m,) in m and rad, J_c (m, nv), world coordinates (module doc)."""
        model, data = self.model, self.data
        pin.computeJointJacobians(model, data, q if self._identity else q.take(self.inverse_index))
        self._residual_here()
        for fa, fb, weld, _, _, J in self._closure_views:
            if weld:
                np.subtract(_jacobian(model, data, fb, _LWA), _jacobian(model, data, fa, _LWA), out=J)
            else:
                np.subtract(_jacobian(model, data, fb, _LWA)[:3], _jacobian(model, data, fa, _LWA)[:3], out=J)
        return self._r.copy(), (self._J.copy() if self._identity else self._J.take(self.index, axis=1))

    def residual(self, q: np.ndarray) -> np.ndarray:
        """r at q (m,): :meth:`closure`'s residual from ``pin.forwardKinematics`` alone (no Jacobian)."""
        pin.forwardKinematics(self.model, self.data, q if self._identity else q.take(self.inverse_index))
        self._residual_here()
        return self._r.copy()

    def _residual_here(self) -> None:
        """The residual into ``self._r`` from the joints' placements in ``data``: p_b − p_a and, for a
        weld, R_a log3(R_aᵀ R_b), the relative rotation in world coordinates."""
        model, data = self.model, self.data
        for fa, fb, weld, r_p, r_w, _ in self._closure_views:
            Ma, Mb = _placement(model, data, fa), _placement(model, data, fb)
            np.subtract(Mb.translation, Ma.translation, out=r_p)
            if weld:
                np.dot(Ma.rotation, pin.log3(Ma.actInv(Mb).rotation), out=r_w)

    def drift(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """γ = J̇_c v (m,), m/s² and rad/s²: the frames' classical accelerations at zero joint accelerations."""
        model, data = self.model, self.data
        if self._identity:
            pin.forwardKinematics(model, data, q, v, self._zero)
        else:
            pin.forwardKinematics(model, data, q.take(self.inverse_index), v.take(self.inverse_index), self._zero)
        for fa, fb, n, g in self._drift_views:  # the difference of two pin.Motion, then one copy out
            d = _classical_acceleration(model, data, fb, _LWA) - _classical_acceleration(model, data, fa, _LWA)
            g[:] = d.vector if n == 6 else d.linear
        return self._gamma.copy()

    def inverse_dynamics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """τ = M(q) a + b(q, v) of the tree (``pin.rnea``), (nv,), N or N m."""
        if self._identity:
            return pin.rnea(self.model, self.data, q, v, a)  # a new array (Pinocchio 4.1 returns copies)
        p = self.inverse_index
        return pin.rnea(self.model, self.data, q.take(p), v.take(p), a.take(p)).take(self.index)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q) (nv, nv), kg, kg m, kg m²: ``pin.crba`` (its upper triangle), symmetrised."""
        M = pin.crba(self.model, self.data, self.to_pinocchio(q))  # a new array (Pinocchio 4.1 returns copies)
        M[self._lower] = M.T[self._lower]
        return M if self._identity else M[np.ix_(self.index, self.index)]

    def bias(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """b(q, v) (nv,): Coriolis, centrifugal and gravity terms (``pin.nonLinearEffects``)."""
        return self.from_pinocchio(pin.nonLinearEffects(self.model, self.data, self.to_pinocchio(q),
                                                        self.to_pinocchio(v)))

    def potential_energy(self, q: np.ndarray) -> float:
        """U(q) = −Σ m_i gᵀ c_i, J (``pin.computePotentialEnergy``)."""
        return float(pin.computePotentialEnergy(self.model, self.data, self.to_pinocchio(q)))

    def frame_positions(self, q: np.ndarray, frames: Sequence[str]) -> np.ndarray:
        """World positions of the named links' origins, (len(frames), 3), m.

        Raises:
            InputError: a name that is not a link of the description (:meth:`RobotDescription.check_links`).
        """
        model, data = self.model, self.data
        self.description.check_links(frames)
        ids = [_frame(model, name, self.description.source) for name in frames]
        pin.forwardKinematics(model, data, self.to_pinocchio(q))
        out = np.empty((len(ids), 3))
        for k, fid in enumerate(ids):
            out[k] = pin.updateFramePlacement(model, data, fid).translation
        return out

    def dynamic_parameters(self) -> np.ndarray:
        """π (10 nv,): the bodies' dynamic parameters in :func:`joint_torque_regressor`'s column order."""
        model = self.model
        return np.concatenate([np.array(model.inertias[model.getJointId(name)].toDynamicParameters())
                               for name in self.description.joint_names])


@functools.lru_cache(maxsize=32)
def load_model(description: RobotDescription) -> PinocchioModel:
    """The :class:`PinocchioModel` of ``description`` (cached per description object: it is immutable).

    Raises:
        DescriptionError: Pinocchio does not build the tree the description reads (a joint or a
            closure frame missing, nq != nv).
    """
    return PinocchioModel(description)


def load_tree(description: RobotDescription) -> PinocchioTree:
    """A new :class:`PinocchioTree` of ``description``, its own buffers on the cached
    :class:`PinocchioModel` (:func:`load_model`; its DescriptionError)."""
    return PinocchioTree(load_model(description))


def joint_torque_regressor(tree: PinocchioTree, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    r"""Y with τ_tree = Y π (``pin.computeJointTorqueRegressor``), shape (nv, 10 nv).

    Rows in the description's joint order; columns ten per body (:data:`REGRESSOR_PARAMETERS`), the
    bodies in the order of :func:`regressor_bodies` (the child link of each joint, description order,
    with every link fixed to it merged in); π = :meth:`PinocchioTree.dynamic_parameters`. Gravity is
    ``description.gravity``.
    """
    Y = pin.computeJointTorqueRegressor(tree.model, tree.data, tree.to_pinocchio(q), tree.to_pinocchio(v),
                                        tree.to_pinocchio(a))
    return Y.take(tree.index, axis=0).take(tree._regressor_columns, axis=1)


def regressor_bodies(tree: PinocchioTree) -> tuple[str, ...]:
    """The body of each block of ten columns of :func:`joint_torque_regressor`: the child link of
    each joint, description order (links fixed to it are merged into it)."""
    return tuple(j.child for j in tree.description.joints)


def body_links(tree: PinocchioTree) -> tuple[tuple[str, ...], ...]:
    """Per block of ten regressor columns (:func:`regressor_bodies`' order), every link whose inertia
    that body carries: the joint's child link first, then the links fixed to it (through fixed joints,
    recursively), URDF order. A link fixed to the root belongs to no body (it does not move)."""
    fixed_children: dict[str, list[str]] = {}
    for j in tree.description.fixed_joints:
        fixed_children.setdefault(j.parent, []).append(j.child)
    out = []
    for j in tree.description.joints:
        links, stack = [], [j.child]
        while stack:
            link = stack.pop(0)
            links.append(link)
            stack.extend(fixed_children.get(link, []))
        out.append(tuple(links))
    return tuple(out)



__all__ = ["FACTS", "PROXIMAL_ACCURACY", "PROXIMAL_MAX_ITER", "PROXIMAL_MU", "PinocchioModel", "PinocchioTree",
           "REGRESSOR_PARAMETERS", "body_links", "joint_torque_regressor", "load_model", "load_tree",
           "regressor_bodies"]
