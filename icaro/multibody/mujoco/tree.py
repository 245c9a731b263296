r"""MuJoCo's model of any closed-chain robot's spanning tree: the :class:`~icaro.multibody.tree.TreeModel`
of ``icaro.multibody.mujoco`` (:data:`icaro.multibody.tree.ENGINE_MODULE`).

:func:`load_tree` compiles ``description.tree_urdf`` with ``mujoco.MjSpec`` (:func:`.spec.tree_spec`:
every URDF link a body of its own, ``fusestatic="false"``; the URDF's inertias untouched; gravity
``description.gravity``; contacts and joint limits off) and adds a site at the origin of every
closure frame. Every quantity then comes from MuJoCo's own functions, in MuJoCo's dof order, and is
mapped to the description's joint order by joint name (:attr:`MujocoTree.dof`):

- closure residual and J_c: the closure frames' poses (``mj_kinematics``: ``xpos``, ``xquat`` of
  their bodies, where their sites sit) and the sites' Jacobians (``mj_jacSite``, world frame, after
  ``mj_comPos``), in the rows of :mod:`.tree`: :math:`r = [p_b - p_a;\ R_a \log_3(R_a^\top R_b)]`
  (``mju_subQuat``, ``mju_rotVecQuat``), :math:`J_c = J_b - J_a`;
- drift :math:`\gamma = \dot J_c v`: ``mj_jacDot`` at the sites (after ``mj_comPos`` and
  ``mj_comVel``: skipped, it is silently wrong);
- :math:`\tau = M a + b`: ``mj_rne`` with ``flg_acc=1`` (after ``mj_comPos``, ``mj_comVel``);
  M: ``mj_makeM`` + ``mj_fullM``; b: ``mj_rne`` with ``flg_acc=0`` (what MuJoCo puts in
  ``qfrc_bias``); U: ``mj_energyPos`` (energy flag on); link origins: ``xpos``. Armature is zero
  (a URDF has none; ``mj_rne`` would leave it out, ``mj_makeM`` would not).

Massless moving bodies (:data:`~.spec.PLACEHOLDER`): MuJoCo refuses to compile a moving body whose
subtree has no mass, a point mass with no inertia and no massive descendant, or the first of two
massless bodies in a row: "mass and inertia of moving bodies must be larger than mjMINVAL" (1e-15;
a massless body with a massive child compiles). CAD leaf links, the massless links between the
revolutes of a spherical or universal joint as CAD tools export them, and I.Ca.Ro.'s ``leg2_D``,
``leg3_D`` are such bodies. The tree model compiles every moving body below mjMINVAL with a
placeholder inertia added, then writes the URDF's exact values back into the
compiled ``MjModel`` (``body_mass``, ``body_ipos``, ``body_inertia``, ``body_iquat``, and
``body_subtreemass``, the one derived constant the smooth dynamics read; ``mj_setConst`` would
also recompute the constraint solver's weights and warn about the singular M). MuJoCo's runtime
functions then compute with the URDF's exact inertias (a massless leaf gives M a zero row, as in
Pinocchio): nothing of the placeholder remains. Kept instead, it would show: measured on I.Ca.Ro.
along the harmonic case, the closed-chain τ moves by 4.5e-5 relative per 1e-3 kg (linearly; 4.5e-11
at 1e-9 kg). Gram masses compile as they are.

Model and data apart, as MuJoCo's ``MjModel`` / ``MjData``: a :class:`MujocoModel` (the compiled
model, index maps, closure sites) is immutable and cached per description; a :class:`MujocoTree`,
the evaluator, adds one ``MjData`` that every call reuses: it is not to be shared between threads,
and :func:`load_tree` returns a new one each call.

MuJoCo's own closed-loop paths, which do not share icaro's closed-chain algebra, are :mod:`.native`
(its RK4 on its stiff equality constraints, ``mj_inverse``), on a second model of the tree, the
plant, where :data:`~.spec.PLACEHOLDER` may stay (:data:`FACTS` says where).
"""

from __future__ import annotations

import functools
from typing import Sequence

import mujoco
import numpy as np

from ...errors import DescriptionError
from ..description import RobotDescription
from ..tree import engine_facts
from .spec import PLACEHOLDER, SITE_PREFIX, compile_spec, placeholder_inertias, tree_spec, write_back_inertias

FACTS = engine_facts(  # the static facts are the registry's (readable without importing the engine)
    "mujoco",
    native_forward=("MuJoCo's RK4 (mj_RungeKutta) on its own soft equality constraints between sites at the "
                    "closure frames (mjEQ_WELD for 6d, mjEQ_CONNECT for 3d), made stiff: solref (0.5 ms, 1) with "
                    "mjDSBL_REFSAFE, solimp 0.9999; forces through qfrc_applied, sampled at each step's midpoint. "
                    "A massless body welded to a massive one gets a share of its spatial inertia (exact); a "
                    f"massless body with no weld gets a placeholder of {PLACEHOLDER[0]} kg, {PLACEHOLDER[1]} kg m^2 "
                    "in this plant only."),
    file_parsers=("MuJoCo's own compiler is icaro's MJCF reader (icaro.multibody.formats.mjcf): the description is "
                  "read from the compiled MjModel, so MuJoCo's model of an MJCF and icaro's agree by construction "
                  "(equalities hold to 2e-16 at icaro's home, mass matrix within 1e-15); the engine's tree is then "
                  "built from the description as for every format"),
    regularisation=(f"MuJoCo refuses to compile a moving body below mjMINVAL (1e-15 kg or kg m^2): the tree is "
                    f"compiled with a placeholder of {PLACEHOLDER[0]:g} kg, {PLACEHOLDER[1]:g} kg m^2 on each such "
                    "body and the URDF's exact inertias are written back into the compiled model (nothing remains "
                    "in the primitives). The plant of the native paths keeps the placeholder where no 6d weld "
                    "gives the body a share of its partner's inertia (the share is exact)"),
)


class Workspace:
    """The closure sites' Jacobians and J̇ v of a model's ``MjData`` (buffers and views made once),
    6 rows per closure (linear, then angular), world frame, MuJoCo's dof order."""

    def __init__(self, closure_sites: tuple[tuple[int, int], ...], model: mujoco.MjModel, data: mujoco.MjData) -> None:
        m = self.model = model
        self.data = data
        sites = [s for pair in closure_sites for s in pair]  # a_0, b_0, a_1, b_1
        n = len(sites)
        self.jac = np.zeros((n, 2, 3, m.nv))      # (site, linear/angular, xyz, dof), world frame
        self.jac_dot = np.zeros((n, 2, 3, m.nv))
        # views made once: mj_jacSite / mj_jacDot write into them
        self._jac_args = [(self.jac[k, 0], self.jac[k, 1], s) for k, s in enumerate(sites)]
        self._jac_dot_args = [(self.jac_dot[k, 0], self.jac_dot[k, 1], self.data.site_xpos[s], int(m.site_bodyid[s]))
                              for k, s in enumerate(sites)]  # site_xpos rows: views, updated in place
        self._qvel = self.data.qvel

    def site_jacobians(self) -> np.ndarray:
        """The sites' (linear, angular) Jacobians into ``self.jac`` (needs kinematics + ``mj_comPos``)."""
        m, d = self.model, self.data
        for jp, jr, s in self._jac_args:
            mujoco.mj_jacSite(m, d, jp, jr, s)
        return self.jac

    def closure_jacobian(self) -> np.ndarray:
        """J_c (6 per closure, nv), world frame: [J_b − J_a; J^ω_b − J^ω_a] per closure."""
        jac = self.site_jacobians()
        return (jac[1::2] - jac[0::2]).reshape(-1, self.model.nv)

    def closure_bias(self) -> np.ndarray:
        r"""\dot J_c v (6 per closure,), world frame (needs kinematics, comPos, qvel and ``mj_comVel``)."""
        m, d, jd = self.model, self.data, self.jac_dot
        for jp, jr, point, body in self._jac_dot_args:
            mujoco.mj_jacDot(m, d, jp, jr, point, body)
        return (jd[1::2] - jd[0::2]).reshape(-1, m.nv) @ self._qvel


class MujocoModel:
    """MuJoCo's compiled tree of ``description``, immutable: built once and shared by every
    :class:`MujocoTree` of it (:func:`load_model` caches one per description; nothing writes into it).

    Attributes:
        description: the robot.
        model: the compiled ``MjModel`` (URDF inertias exact).
        spec: the ``MjSpec`` compiled (with the placeholders; ``spec.to_xml()`` to inspect it).
        dof: MuJoCo's dof (== qpos) address of each joint of ``description.joint_names``, (nv,).
        closure_sites: (site at frame a, site at frame b) per closure.
        placeholders: the bodies compiled with :data:`PLACEHOLDER` and written back.
    """

    def __init__(self, description: RobotDescription) -> None:
        self.description = description
        spec = tree_spec(description.tree_urdf, description.gravity, source=description.source,
                         error=DescriptionError)
        spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
        for name in {f for c in description.closures for f in (c.frame_a, c.frame_b)}:
            body = spec.body(name)
            if body is None:
                raise DescriptionError(f"{description.source}: closure frame {name!r} is not a body MuJoCo compiled")
            body.add_site(name=SITE_PREFIX + name, pos=[0.0, 0.0, 0.0], quat=[1.0, 0.0, 0.0, 0.0])
        changed = placeholder_inertias(spec)
        model = compile_spec(spec, description.source)
        write_back_inertias(model, changed)
        self.spec, self.model = spec, model
        self.placeholders = tuple(c[0] for c in changed)
        joint = mujoco.mjtObj.mjOBJ_JOINT
        if model.nq != model.nv or model.nv != description.nv:
            raise DescriptionError(f"{description.source}: MuJoCo compiled nq={model.nq}, nv={model.nv} for "
                                   f"{description.nv} one-dof joints")
        self.dof = np.array([model.jnt_dofadr[mujoco.mj_name2id(model, joint, n)] for n in description.joint_names])
        self.dof.flags.writeable = False
        self.ordered = bool(np.array_equal(self.dof, np.arange(model.nv)))
        site, body = mujoco.mjtObj.mjOBJ_SITE, mujoco.mjtObj.mjOBJ_BODY
        self.closure_sites = tuple((mujoco.mj_name2id(model, site, SITE_PREFIX + c.frame_a),
                                    mujoco.mj_name2id(model, site, SITE_PREFIX + c.frame_b))
                                   for c in description.closures)
        self.row_index = np.concatenate([6 * k + np.arange(c.rows) for k, c in enumerate(description.closures)]
                                        + [np.zeros(0, dtype=int)])
        self.all_rows = len(self.row_index) == 6 * len(description.closures)
        self.closure_bodies = tuple((mujoco.mj_name2id(model, body, c.frame_a),  # (body a, body b, weld)
                                     mujoco.mj_name2id(model, body, c.frame_b), c.kind == "6d")
                                    for c in description.closures)


class MujocoTree:
    """MuJoCo's model of ``description``'s spanning tree (module docstring; a :class:`TreeModel`): an
    evaluator, the shared :class:`MujocoModel` and its own ``MjData`` with the views into it, which
    every call reuses: one evaluator per thread (:func:`load_tree` makes a new one each call).

    Attributes:
        compiled: the :class:`MujocoModel`; description, model, spec, dof, closure_sites, placeholders: its own.
        data: the evaluator's working ``MjData``.
        plant_data: the plant's ``MjData`` of
            :func:`~icaro.multibody.mujoco.native.native_inverse_dynamics` (made there on first use).
    """

    engine = "mujoco"

    def __init__(self, compiled: MujocoModel) -> None:
        self.compiled, self.description, self.model = compiled, compiled.description, compiled.model
        self.spec = compiled.spec
        self.dof, self._ordered, self.closure_sites = compiled.dof, compiled.ordered, compiled.closure_sites
        self._rows, self._all_rows, self.placeholders = compiled.row_index, compiled.all_rows, compiled.placeholders
        model, n = self.model, len(compiled.closure_bodies)
        d = self.data = mujoco.MjData(model)
        self._ws = Workspace(self.closure_sites, model, d)  # site Jacobians and jacDot, 6 rows per closure
        self._qpos, self._qvel, self._qacc, self._xpos = d.qpos, d.qvel, d.qacc, d.xpos  # views, bound once
        self._r, self._log = np.zeros((n, 6)), np.zeros((n, 3))
        self._position_args = [(self._r[k, :3], d.xpos[b], d.xpos[a])
                               for k, (a, b, _) in enumerate(compiled.closure_bodies)]
        self._rotation_args = [(self._r[k, 3:], self._log[k], d.xquat[a], d.xquat[b])
                               for k, (a, b, six) in enumerate(compiled.closure_bodies) if six]
        self._out = np.empty(model.nv)
        self._M = np.empty((model.nv, model.nv))
        self._bodies: dict[tuple[str, ...], np.ndarray] = {}
        self.plant_data: mujoco.MjData | None = None

    # --- state in MuJoCo's order -------------------------------------------------------------
    def _set(self, q: np.ndarray, v: np.ndarray | None = None, a: np.ndarray | None = None, *,
             com: bool = True) -> None:
        if self._ordered:
            self._qpos[:] = q
            if v is not None:
                self._qvel[:] = v
            if a is not None:
                self._qacc[:] = a
        else:
            self._qpos[self.dof] = q
            if v is not None:
                self._qvel[self.dof] = v
            if a is not None:
                self._qacc[self.dof] = a
        m, d = self.model, self.data
        mujoco.mj_kinematics(m, d)
        if com:
            mujoco.mj_comPos(m, d)  # cdof, cinert, subtree com: what jacobians, rne, crb need
        if v is not None:
            mujoco.mj_comVel(m, d)  # cvel, cdof_dot: what mj_jacDot and mj_rne need

    def _vector(self, x: np.ndarray) -> np.ndarray:
        return x.copy() if self._ordered else x[self.dof]

    def _rows_of(self, J: np.ndarray) -> np.ndarray:
        """The closure rows of a 6-per-closure Jacobian, columns in the description's order."""
        J = J if self._all_rows else J[self._rows]
        return J if self._ordered else J[:, self.dof]

    # --- the TreeModel ----------------------------------------------------------------------
    def closure(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(r (m,), J_c (m, nv)) at q, rows of :mod:`.tree` (world frame), from MuJoCo's poses of
        the closure frames (bodies, their sites at the origin) and ``mj_jacSite``."""
        self._set(q)
        return self._residual_here(), self._rows_of(self._ws.closure_jacobian())

    def residual(self, q: np.ndarray) -> np.ndarray:
        """r at q (m,): :meth:`closure`'s residual after ``mj_kinematics`` alone (no Jacobian)."""
        self._set(q, com=False)
        return self._residual_here()

    def _residual_here(self) -> np.ndarray:
        """The residual (a new array) from the poses in ``data``: p_b − p_a and, for a weld,
        R_a log3(R_aᵀ R_b), world frame."""
        for gap, pb, pa in self._position_args:  # views into r and d.xpos, made once
            mujoco.mju_sub3(gap, pb, pa)  # p_b - p_a, world frame
        for rot, log, qa, qb in self._rotation_args:  # views into r and d.xquat
            mujoco.mju_subQuat(log, qb, qa)  # quat(log) = q_a^-1 q_b: log3(R_a^T R_b), in frame a
            mujoco.mju_rotVecQuat(rot, log, qa)  # R_a log3(R_a^T R_b), world frame
        flat = self._r.reshape(-1)
        return flat.copy() if self._all_rows else flat[self._rows]

    def drift(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """γ = J̇_c v (m,) at (q, v): ``mj_jacDot`` at the closure sites."""
        self._set(q, v)
        g = self._ws.closure_bias()
        return g if self._all_rows else g[self._rows]

    def inverse_dynamics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """τ = M(q) a + b(q, v), (nv,): ``mj_rne(flg_acc=1)``."""
        self._set(q, v, a)
        mujoco.mj_rne(self.model, self.data, 1, self._out)
        return self._vector(self._out)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q) (nv, nv): ``mj_makeM`` (composite rigid bodies) and ``mj_fullM``."""
        self._set(q)
        mujoco.mj_makeM(self.model, self.data)
        mujoco.mj_fullM(self.model, self.data, self._M)
        return self._M.copy() if self._ordered else self._M[np.ix_(self.dof, self.dof)]

    def bias(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """b(q, v) (nv,): ``mj_rne(flg_acc=0)``, MuJoCo's ``qfrc_bias`` (gravity, Coriolis, centrifugal)."""
        self._set(q, v)
        mujoco.mj_rne(self.model, self.data, 0, self._out)
        return self._vector(self._out)

    def potential_energy(self, q: np.ndarray) -> float:
        """U(q) = -Σ m_i gᵀ c_i, J: ``mj_energyPos``."""
        self._set(q, com=False)
        mujoco.mj_energyPos(self.model, self.data)
        return float(self.data.energy[0])

    def frame_positions(self, q: np.ndarray, frames: Sequence[str]) -> np.ndarray:
        """World positions of the named links' origins (len(frames), 3), m: MuJoCo's ``xpos``.

        Raises:
            InputError: a name that is not a link of the description (:meth:`RobotDescription.check_links`).
            DescriptionError: a link of the description that is not a body MuJoCo compiled.
        """
        key = tuple(frames)
        ids = self._bodies.get(key)
        if ids is None:
            self.description.check_links(key)
            ids = np.array([self._body(f) for f in key], dtype=int)
            self._bodies[key] = ids
        self._set(q, com=False)
        return self._xpos[ids]

    def _body(self, name: str) -> int:
        k = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, name)
        if k < 0:
            raise DescriptionError(f"{self.description.source}: link {name!r} is not a body MuJoCo compiled")
        return k


@functools.lru_cache(maxsize=32)
def load_model(description: RobotDescription) -> MujocoModel:
    """MuJoCo's :class:`MujocoModel` of ``description`` (cached per description object: it is immutable).

    Raises:
        DescriptionError: a URDF MuJoCo cannot read or compile, or a closure frame it did not keep.
    """
    return MujocoModel(description)


def load_tree(description: RobotDescription) -> MujocoTree:
    """A new :class:`MujocoTree` of ``description``: its own ``MjData`` on the cached
    :class:`MujocoModel` (:func:`load_model`; its DescriptionError)."""
    return MujocoTree(load_model(description))


__all__ = ["FACTS", "MujocoModel", "MujocoTree", "load_model", "load_tree"]
