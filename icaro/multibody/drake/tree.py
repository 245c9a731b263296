r"""Drake's model of any closed-chain robot's spanning tree: the :class:`~icaro.multibody.tree.TreeModel`
of ``icaro.multibody.drake`` (:data:`icaro.multibody.tree.ENGINE_MODULE`).

:func:`load_tree` loads ``description.tree_urdf`` into a continuous ``MultibodyPlant``
(:func:`.plant.new_plant`: the root welded to the world, gravity ``description.gravity`` set
before ``Finalize()``) and answers every primitive from Drake's own calls on the evaluator's
``Context``, in the conventions of :mod:`icaro.multibody.tree` (joint vectors in the description's
joint order, mapped by joint name through ``Joint.velocity_start()``; closure rows world-aligned,
(linear; angular)):

- closure residual from ``Frame.CalcPoseInWorld`` of the paired frames a, b (the links' body
  frames, looked up by body: a fixed joint may carry its child link's name):
  :math:`r = [p_b - p_a;\ R_a \log_3(R_a^\top R_b)]`, computed as :math:`\log_3(R_b R_a^\top)`, the
  same vector (3d: the position rows);
- :math:`J_c = [J^{lin}_b - J^{lin}_a;\ J^{ang}_b - J^{ang}_a]` from
  ``CalcJacobianSpatialVelocity(kV, frame, origin, world, world)`` (Drake's rows are
  (angular; linear); reordered);
- :math:`\gamma = \dot J_c v`: the classical acceleration of each frame's origin and its angular
  acceleration at :math:`\dot v = 0`, from one ``CalcSpatialAccelerationsFromVdot(context, 0)``
  (every body's :math:`A_{WB}` at its origin, which is the frame's; the numbers of
  ``CalcBiasSpatialAcceleration(kV, frame, origin, world, world)`` frame by frame, in one call:
  a test checks the two agree);
- :math:`\tau = M\dot v + b` from ``CalcInverseDynamics`` with the force elements' contribution
  (``CalcForceElementsContribution``: gravity is a force element, an empty ``MultibodyForces``
  leaves it out); M from ``CalcMassMatrix``; :math:`b = C(q,v)v - \tau_g(q)` from ``CalcBiasTerm``
  minus ``CalcGravityGeneralizedForces`` (Drake's τ_g is the generalised force gravity applies:
  it enters b with a minus sign); U from ``CalcPotentialEnergy``.

Massless bodies (I.Ca.Ro.'s ``leg2_D``, ``leg3_D``) are accepted by the continuous plant: its
inverse dynamics, bias and mass matrix never invert M (M is then singular, as the description's
tree is). Drake's own closed-loop paths, which do not share icaro's closed-chain algebra (the
discrete SAP plant, which refuses massless bodies, and ``CalcInverseDynamics`` on the tree), are
:mod:`.native`.

The URDF is parsed strictly (:func:`.plant.new_plant`): where Drake would warn and model something
else (an inertia it finds physically invalid), :func:`load_tree` raises DescriptionError instead.

Model and context apart, as Drake's System / Context: a :class:`DrakeModel` (the finalised plant,
index maps, closure frames) is immutable and cached per description; a :class:`DrakeTree`, the
evaluator, adds one Context that every call writes into: it is not to be shared between threads,
and :func:`load_tree` returns a new one each call.
"""

from __future__ import annotations

import functools
from typing import Sequence

import numpy as np
from pydrake.multibody.tree import Frame, JacobianWrtVariable, MultibodyForces

from ...errors import DescriptionError
from ..description import RobotDescription
from ..tree import engine_facts
from .plant import new_plant
from .rotation import log_relative

FACTS = engine_facts(  # the static facts are the registry's (readable without importing the engine)
    "drake",
    native_forward=("Drake's discrete MultibodyPlant with the SAP solver: 6d closures as AddWeldConstraint, 3d "
                    "closures as AddBallConstraint, the generalised forces on every joint through the applied "
                    "generalized force input port, held over each time step dt; joint limits lifted; across each 6d "
                    "weld a share of the heavier side's inertia moved onto the lighter side (exact for a rigid weld; "
                    "SAP refuses massless bodies and holds welds on light ones softly)"),
    file_parsers=("Drake 1.51's parser is icaro's SDFormat reader (icaro.multibody.formats.sdf; its Python bindings "
                  "do not return the ball constraints' specifications, so those are read from the XML and counted "
                  "against num_constraints()). Its MJCF parser reads the tree (mass matrix within 4e-16) and a "
                  "connect between bodies, but ignores, with a warning only, a connect between sites and every weld "
                  "(0 constraints from the site-based five-bar and leg, 1 of 2 from the body-based leg). icaro "
                  "builds Drake's tree from the description"),
    regularisation=("none in the tree (the continuous plant's CalcInverseDynamics, CalcMassMatrix take massless "
                    "bodies: M singular there). The discrete SAP plant of the native path refuses a massless body "
                    "at a weld: a share of the heavier side's inertia is moved across each 6d weld (exact for "
                    "welded bodies: N^T M N unchanged); massless bodies between revolutes (spherical, universal "
                    "joints) are taken as they are"),
)

_KV = JacobianWrtVariable.kV
_ORIGIN = np.zeros(3)


def _one_line(exc: Exception, limit: int = 400) -> str:
    """Drake's explanation on one line (its messages span several), at most ``limit`` characters."""
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= limit else text[:limit - 3] + "..."


class DrakeModel:
    """Drake's finalised continuous ``MultibodyPlant`` of ``description``'s spanning tree and its
    closure bookkeeping, immutable: built once and shared by every :class:`DrakeTree` of it
    (:func:`load_model` caches one per description; no Context of it is kept here).

    Attributes:
        description: the robot.
        plant: the finalised continuous plant (do not mutate).
        to_drake: for each joint k of the description, its Drake position / velocity slot (nq == nv).
        same_order: whether Drake's slots follow the description's joint order.
    """

    def __init__(self, description: RobotDescription) -> None:
        self.description = description
        try:
            plant = new_plant(description.tree_urdf, description.gravity, root=description.root)
            plant.Finalize()
        except RuntimeError as exc:
            raise DescriptionError(f"{description.source}: Drake cannot load the tree: {_one_line(exc)}") from None
        names = description.joint_names
        nv = len(names)
        if plant.num_positions() != nv or plant.num_velocities() != nv:
            raise DescriptionError(f"{description.source}: expected {nv} one-dof joints, Drake has "
                                   f"nq={plant.num_positions()}, nv={plant.num_velocities()}")
        joints = [plant.GetJointByName(n) for n in names]
        to_q = np.array([j.position_start() for j in joints], dtype=int)
        to_v = np.array([j.velocity_start() for j in joints], dtype=int)
        if not np.array_equal(to_q, to_v):  # one-dof joints: Drake keeps the two orders equal
            raise DescriptionError(f"{description.source}: Drake orders positions and velocities differently")
        to_v.flags.writeable = False
        self.plant, self.to_drake, self.same_order = plant, to_v, bool(np.array_equal(to_v, np.arange(nv)))
        self.from_description = np.argsort(to_v)        # x_drake = x_description[argsort]
        # The closures' distinct moving frames (each Drake call once per frame; a frame welded to the
        # world has no Jacobian nor bias), and D (m, 6 x frames): the rows of J_c and γ from Drake's
        # stacked (angular; linear) rows of those frames, J_c = D J_frames.
        fixed = {int(b.index()) for b in plant.GetBodiesWeldedTo(plant.world_body())}
        used: list[Frame] = []
        closures = []
        for c in description.closures:
            fa, fb = self.frame(c.frame_a), self.frame(c.frame_b)
            closures.append((fa, fb, c.kind == "6d"))
            used += [f for f in (fa, fb) if f not in used and int(f.body().index()) not in fixed]
        self.rows = description.constraint_rows
        D = np.zeros((self.rows, 6 * len(used)))
        row = 0
        for (fa, fb, _), c in zip(closures, description.closures):
            for f, sign in ((fb, 1.0), (fa, -1.0)):
                if f in used:
                    for j, col in enumerate((3, 4, 5, 0, 1, 2)[:c.rows]):  # linear rows, then angular (6d)
                        D[row + j, 6 * used.index(f) + col] = sign
            row += c.rows
        D.flags.writeable = False
        self.D, self.closure_frames = D, tuple(used)
        poses: list[Frame] = []
        for fa, fb, _ in closures:
            poses += [f for f in (fa, fb) if f not in poses]
        self.pose_frames = tuple(poses)  # every closure frame, for its pose (world-fixed ones too)
        self.pose_pairs = tuple((poses.index(fa), poses.index(fb), six) for fa, fb, six in closures)
        self.closure_bodies = tuple(int(f.body().index()) for f in used)  # A_WB is listed by BodyIndex

    def frame(self, name: str) -> Frame:
        """The body frame of the link ``name`` (by body: a fixed joint may share its child's name)."""
        self.description.check_links((name,))
        return self.plant.GetBodyByName(name).body_frame()


class DrakeTree:
    """Drake's continuous ``MultibodyPlant`` of ``description``'s spanning tree (:class:`TreeModel`): an
    evaluator, the shared :class:`DrakeModel` and its own working Context, which every call reuses:
    one evaluator per thread (:func:`load_tree` makes a new one each call).

    Attributes:
        compiled: the :class:`DrakeModel`; description, plant, to_drake, same_order: its own.
        context: the evaluator's Context of the plant.
    """

    engine = "drake"

    def __init__(self, compiled: DrakeModel) -> None:
        self.compiled, self.description, self.plant = compiled, compiled.description, compiled.plant
        self.to_drake, self.same_order, self.rows = compiled.to_drake, compiled.same_order, compiled.rows
        self._to_description, self._from_description = compiled.to_drake, compiled.from_description
        self._D, self._closure_frames = compiled.D, compiled.closure_frames
        self._closure_bodies, self._pose_frames, self._pose_pairs = (compiled.closure_bodies, compiled.pose_frames,
                                                                     compiled.pose_pairs)
        self.context = self.plant.CreateDefaultContext()
        self._world = self.plant.world_frame()
        self._forces = MultibodyForces(self.plant)
        self._frames: dict[str, Frame] = {}
        self._zero_v = np.zeros(self.description.nv)
        self._q_key = self._v_key = b""

    # -- state -------------------------------------------------------------------------------
    def frame(self, name: str) -> Frame:
        """The body frame of the link ``name`` (:meth:`DrakeModel.frame`), cached."""
        f = self._frames.get(name)
        if f is None:
            f = self._frames[name] = self.compiled.frame(name)
        return f

    def _set(self, q: np.ndarray, v: np.ndarray | None = None) -> None:
        """Write q (and v) into the context unless they are what it holds (Drake's caches stay valid)."""
        q = np.asarray(q, dtype=float)
        key = q.tobytes()
        if key != self._q_key:
            self.plant.SetPositions(self.context, q if self.same_order else q[self._from_description])
            self._q_key = key
        if v is not None:
            v = np.asarray(v, dtype=float)
            key = v.tobytes()
            if key != self._v_key:
                self.plant.SetVelocities(self.context, v if self.same_order else v[self._from_description])
                self._v_key = key

    def _vector(self, x: np.ndarray) -> np.ndarray:
        """A Drake-ordered joint vector in the description's order."""
        return x if self.same_order else x[self._to_description]

    # -- TreeModel -----------------------------------------------------------------------------
    def closure(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(r, J_c) at q: shapes (m,), (m, nv), rows world-aligned (linear; angular) (module docstring).
        J_c = D [J_frames]."""
        r = self.residual(q)
        plant, ctx, W = self.plant, self.context, self._world
        J = np.dot(self._D, np.concatenate([plant.CalcJacobianSpatialVelocity(ctx, _KV, f, _ORIGIN, W, W)
                                            for f in self._closure_frames] or [np.zeros((0, self.description.nv))]))
        return r, (J if self.same_order else J[:, self._to_description])

    def residual(self, q: np.ndarray) -> np.ndarray:
        """r at q (m,): p_b − p_a and R_a log(R_aᵀ R_b) from the frames' poses (``CalcPoseInWorld``),
        the arithmetic on Python floats (:func:`log_relative`)."""
        self._set(q)
        ctx = self.context
        X = [f.CalcPoseInWorld(ctx).GetAsMatrix34().tolist() for f in self._pose_frames]
        r: list[float] = []
        for ia, ib, six in self._pose_pairs:
            (a0, a1, a2), (b0, b1, b2) = X[ia], X[ib]
            r += (b0[3] - a0[3], b1[3] - a1[3], b2[3] - a2[3])
            if six:  # R_a log(R_aᵀ R_b) = log(R_b R_aᵀ)
                r += log_relative(X[ia], X[ib])
        return np.array(r)

    def drift(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """γ = J̇_c v (m,): the paired bodies' spatial accelerations at v̇ = 0 (module docstring)."""
        self._set(q, v)
        A = self.plant.CalcSpatialAccelerationsFromVdot(self.context, self._zero_v)
        return np.dot(self._D, np.concatenate([A[i].get_coeffs() for i in self._closure_bodies] or [np.zeros(0)]))

    def inverse_dynamics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """τ = M a + b (nv,), ``CalcInverseDynamics`` with the force elements (gravity)."""
        self._set(q, v)
        plant, ctx = self.plant, self.context
        plant.CalcForceElementsContribution(ctx, self._forces)
        a = np.asarray(a, dtype=float)
        tau = plant.CalcInverseDynamics(ctx, a if self.same_order else a[self._from_description], self._forces)
        return self._vector(tau)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q) (nv, nv), ``CalcMassMatrix``."""
        self._set(q)
        M = self.plant.CalcMassMatrix(self.context)
        return M if self.same_order else M[np.ix_(self._to_description, self._to_description)]

    def bias(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """b(q, v) = C(q, v) v − τ_g(q) (nv,): ``CalcBiasTerm`` − ``CalcGravityGeneralizedForces``."""
        self._set(q, v)
        plant, ctx = self.plant, self.context
        return self._vector(plant.CalcBiasTerm(ctx) - plant.CalcGravityGeneralizedForces(ctx))

    def potential_energy(self, q: np.ndarray) -> float:
        """U(q) = −Σ m_i gᵀ c_i, J (``CalcPotentialEnergy``: gravity is the only potential here)."""
        self._set(q)
        return float(self.plant.CalcPotentialEnergy(self.context))

    def frame_positions(self, q: np.ndarray, frames: Sequence[str]) -> np.ndarray:
        """World positions of the origins of the named links (len(frames), 3), m.

        Raises:
            InputError: a name that is not a link of the description (:meth:`RobotDescription.check_links`).
        """
        found = [self.frame(n) for n in frames]
        self._set(q)
        out = np.empty((len(found), 3))
        for i, f in enumerate(found):
            out[i] = f.CalcPoseInWorld(self.context).translation()
        return out


@functools.lru_cache(maxsize=32)
def load_model(description: RobotDescription) -> DrakeModel:
    """Drake's :class:`DrakeModel` of ``description`` (cached per description object: it is immutable).

    Raises:
        DescriptionError: Drake refuses the tree URDF (its first line of explanation).
    """
    return DrakeModel(description)


def load_tree(description: RobotDescription) -> DrakeTree:
    """A new :class:`DrakeTree` of ``description``: its own Context on the cached :class:`DrakeModel`
    (:func:`load_model`; its DescriptionError)."""
    return DrakeTree(load_model(description))


__all__ = ["DrakeModel", "DrakeTree", "FACTS", "load_model", "load_tree"]
