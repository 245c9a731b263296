r"""The ``mujoco.MjSpec`` of a robot's spanning tree and of its closures: what every MuJoCo model of
icaro is built from (the tree model of :mod:`.tree`, the plant of :mod:`.native`, I.Ca.Ro.'s
model of :mod:`icaro.icaro_robot.mujoco`).

- :func:`tree_spec`: the URDF read by ``mujoco.MjSpec.from_string`` after injecting the compiler
  options :data:`COMPILER_OPTIONS`: ``fusestatic="false"`` (by default MuJoCo fuses the bodies of
  fixed joints into their parent, and the closure frames a sidecar names, often links on fixed
  joints, would be no bodies of the compiled model), ``inertiafromgeom="false"``,
  ``balanceinertia="false"``, ``discardvisual="true"`` (the inertias are the URDF's, untouched;
  visual shapes carry no mass); gravity set (a URDF carries none); contacts and joint limits off.
- :func:`add_closure_constraints`: a site at the origin of each closure frame and one equality per
  closure between the two sites (``mjEQ_WELD`` for ``6d``, ``mjEQ_CONNECT`` for ``3d``): site-based,
  because a *body*-based weld takes its relative pose from qpos0 = 0, which is not an assembled
  configuration in general; stiff (:data:`WELD_SOLREF`, :data:`WELD_SOLIMP`).
- Massless moving bodies, which MuJoCo refuses to compile ("mass and inertia of moving bodies must
  be larger than mjMINVAL"): :func:`move_inertia_across_welds` gives a body too light that a ``6d``
  weld joins to a massive one a share of that body's spatial inertia (exact for the constrained
  dynamics: two welded bodies move as one rigid body, whose spatial inertia is the sum of theirs; of
  a donor's mass m, inertia I about its com c, a share goes to each receiver, expressed in its frame
  through the coinciding closure frames,

  .. math:: c' = R\,c + t, \qquad I' = R\,I\,R^\top, \qquad (R, t) = {}^{X}T_{Z},

  and the receiver's own inertia added by the parallel-axis theorem); :func:`placeholder_inertias`
  and :func:`write_back_inertias` compile any other with :data:`PLACEHOLDER` and write the URDF's
  exact values back into the compiled model.
"""

from __future__ import annotations

import re

import mujoco
import numpy as np

from ...errors import DescriptionError, ParamsError

COMPILER_OPTIONS = ('<mujoco><compiler discardvisual="true" fusestatic="false" balanceinertia="false" '
                    'inertiafromgeom="false"/></mujoco>')
"""Injected into the URDF's ``<robot>`` element before ``MjSpec.from_string`` (module docstring)."""

WELD_SOLREF = (0.0005, 1.0)
"""(time constant s, damping ratio) of the weld constraints: stiff (0.5 ms), critically damped."""

WELD_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)
"""(d_min, d_max, width m, midpoint, power) of the weld impedance: close to a hard constraint."""

SITE_PREFIX = "closure_"
"""The weld sites are called ``closure_<frame>`` after the closure frame they sit at."""

MINVAL = 1e-15
"""MuJoCo's mjMINVAL: the smallest mass and principal moment of inertia of a moving body it compiles."""

PLACEHOLDER = (1e-9, 1e-12)
"""(kg, kg m^2): the mass and the principal moments a body below :data:`MINVAL` is compiled with
(added to what it has); written back to the URDF's values in the tree model, kept in the plant
only for a body that no 6d weld gives a share of a partner's inertia. As small as MuJoCo's solver
takes without loss: on a spatial four-bar whose 4 g rod hangs on a spherical joint exported as three
revolutes (robots/cad/rssr_spherical), the plant's native forward path deviated by 0.11 m over 0.5 s
with (1e-3 kg, 1e-6 kg m^2), 0.2 mm with (1e-6, 1e-9) and 18 µm with (1e-9, 1e-12) or (1e-12, 1e-14)
(what its soft welds leave); the regularisation left in the plant is reported by ``icaro check``
(:func:`icaro.check.run.regularisation_bound`: 1.8e-8 of the closed chain's inertia there)."""


def with_compiler_options(urdf: str, options: str = COMPILER_OPTIONS, *, source: str = "<text>") -> str:
    """The URDF text with MuJoCo's ``<mujoco>`` extension element inserted right after ``<robot ...>``."""
    for match in re.finditer(r"<robot\b[^>]*>", urdf):
        opened, closed = urdf.rfind("<!--", 0, match.start()), urdf.rfind("-->", 0, match.start())
        if opened <= closed:  # not inside a comment
            return urdf[:match.end()] + "\n  " + options + urdf[match.end():]
    raise ParamsError(f"{source}: no <robot> element in the URDF")


def _rotation(quat: np.ndarray) -> np.ndarray:
    R = np.empty(9)
    mujoco.mju_quat2Mat(R, np.asarray(quat, dtype=float))
    return R.reshape(3, 3)


def inertia_of(body: mujoco._specs.MjsBody) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass kg, com m, inertia about the com kg m^2) of a spec body, in the body's frame."""
    if not body.explicitinertial or body.mass == 0.0:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    f = np.asarray(body.fullinertia, dtype=float)
    if np.all(np.isfinite(f)):
        I = np.array([[f[0], f[3], f[4]], [f[3], f[1], f[5]], [f[4], f[5], f[2]]])
    else:  # principal moments along iquat
        R = _rotation(body.iquat)
        I = R @ np.diag(body.inertia) @ R.T
    return float(body.mass), np.asarray(body.ipos, dtype=float).copy(), I


def set_inertia(body: mujoco._specs.MjsBody, mass: float, com: np.ndarray, I: np.ndarray) -> None:
    body.explicitinertial = True
    body.mass = mass
    body.ipos = com
    body.iquat = [1.0, 0.0, 0.0, 0.0]
    body.fullinertia = [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]


def _sum_inertias(m1: float, c1: np.ndarray, I1: np.ndarray, m2: float, c2: np.ndarray,
                  I2: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Two rigidly joined bodies (one frame) as one: mass, com, inertia about the com (parallel axes)."""
    m = m1 + m2
    if m == 0.0:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    c = (m1 * c1 + m2 * c2) / m

    def shift(mi: float, d: np.ndarray) -> np.ndarray:
        return mi * (d @ d * np.eye(3) - np.outer(d, d))

    return m, c, I1 + shift(m1, c1 - c) + I2 + shift(m2, c2 - c)


def _pose_in_parent(body: mujoco._specs.MjsBody) -> tuple[np.ndarray, np.ndarray]:
    return _rotation(body.quat), np.asarray(body.pos, dtype=float).copy()


def _moving_root(body: mujoco._specs.MjsBody) -> mujoco._specs.MjsBody:
    """The body with a joint that ``body`` is fixed to (itself if it has one; the world if none)."""
    while not body.joints and body.parent is not None and body.parent.name != body.name:
        if body.parent.name == "world":
            return body.parent
        body = body.parent
    return body


def _rigid_members(root: mujoco._specs.MjsBody) -> list[mujoco._specs.MjsBody]:
    """``root`` and every body fixed to it (no joint in between), depth first."""
    out, stack = [], [root]
    while stack:
        body = stack.pop()
        out.append(body)
        stack.extend(child for child in body.bodies if not child.joints)
    return out


def _pose_in_root(body: mujoco._specs.MjsBody, root: mujoco._specs.MjsBody) -> tuple[np.ndarray, np.ndarray]:
    """(R, t) = ^{root}T_{body} of a body fixed to ``root``."""
    R, t = np.eye(3), np.zeros(3)
    while body.name != root.name:
        R_p, t_p = _pose_in_parent(body)
        R, t = R_p @ R, R_p @ t + t_p
        body = body.parent
    return R, t


def subtree_mass(body: mujoco._specs.MjsBody) -> float:
    return inertia_of(body)[0] + sum(subtree_mass(child) for child in body.bodies)


def move_inertia_across_welds(spec: mujoco.MjSpec, closures: list[tuple[str, str]] | list[tuple[str, str, str]], *,
                              minimum: float = 0.0, source: str) -> list[str]:
    r"""Give every moving body MuJoCo would refuse (the mass of its subtree not above ``minimum``)
    that a ``6d`` closure welds to a massive body a share of that body's spatial inertia (module
    doc): exact for the constrained dynamics, welded bodies moving as one.

    A weld (a, b) joins the rigid body of frame a (the moving body X that a is fixed to, and every
    body fixed to X) and that of frame b (moving body Y). When X is too light and Y's rigid body is
    not, each body Z of Y's rigid body with a mass keeps 1/(k + 1) of its inertia and each of the k
    bodies X welded to Y receives 1/(k + 1), expressed in X's frame through the coinciding frames:
    :math:`{}^{X}T_{Z} = {}^{X}T_{a}\,({}^{Y}T_{b})^{-1}\,{}^{Y}T_{Z}`. Pairs (a, b) count as ``6d``.
    Returns the names of the bodies that received inertia.
    """
    receivers: dict[str, list[tuple[mujoco._specs.MjsBody, np.ndarray, np.ndarray]]] = {}
    for closure in closures:
        if len(closure) == 3 and closure[2] != "6d":
            continue
        frames = [spec.body(closure[0]), spec.body(closure[1])]
        for k, frame in enumerate(frames):
            if frame is None:
                raise ParamsError(f"{source}: closure frame {closure[k]!r} is not a body of the URDF (fused?)")
        for x_frame, y_frame in (frames, frames[::-1]):
            X, Y = _moving_root(x_frame), _moving_root(y_frame)
            if (not X.joints or not Y.joints or subtree_mass(X) > minimum
                    or sum(inertia_of(z)[0] for z in _rigid_members(Y)) <= minimum
                    or any(X.name == x.name for x, _, _ in receivers.get(Y.name, []))):
                continue
            R_xa, t_xa = _pose_in_root(x_frame, X)
            R_yb, t_yb = _pose_in_root(y_frame, Y)
            R = R_xa @ R_yb.T  # ^X T_Y = ^X T_a (^Y T_b)^-1
            receivers.setdefault(Y.name, []).append((X, R, t_xa - R @ t_yb))
    for donor, takers in receivers.items():
        share = 1.0 / (len(takers) + 1)
        Y = spec.body(donor)
        for Z in _rigid_members(Y):
            m_z, c_z, I_z = inertia_of(Z)
            if m_z == 0.0:
                continue
            R_yz, t_yz = _pose_in_root(Z, Y)
            set_inertia(Z, share * m_z, c_z, share * I_z)  # the part that stays
            for X, R_xy, t_xy in takers:
                R, t = R_xy @ R_yz, R_xy @ t_yz + t_xy  # ^X T_Z
                m, c, I = _sum_inertias(*inertia_of(X), share * m_z, R @ c_z + t, share * (R @ I_z @ R.T))
                set_inertia(X, m, c, I)
    return [X.name for takers in receivers.values() for X, _, _ in takers]


def placeholder_inertias(spec: mujoco.MjSpec) -> list[tuple[str, float, np.ndarray, np.ndarray]]:
    """Give every moving body MuJoCo might refuse :data:`PLACEHOLDER` on top of what it has: a mass
    or a principal moment below :data:`MINVAL`. Returns (name, mass kg, com m, inertia about the com
    kg m^2), in the body frame, of each as the URDF gives it (what :func:`write_back_inertias`
    restores).

    Every such body, not only those MuJoCo's rule names: a massless body whose child is massive
    compiles, but a chain of two massless bodies (the first two revolutes of a spherical joint as
    CAD tools export it, ``<link>`` without ``<inertial>`` between them) is refused at the first,
    although its subtree has mass (MuJoCo 4.0.1). Written back, a placeholder on a body MuJoCo would
    have accepted changes nothing either."""
    changed = []
    for body in spec.bodies[1:]:  # [0] is the world; bodies without a joint are not checked
        if not body.joints:
            continue
        mass, com, inertia = inertia_of(body)
        if mass >= MINVAL and np.linalg.eigvalsh(inertia)[0] >= MINVAL:
            continue
        changed.append((body.name, mass, com, inertia))
        set_inertia(body, mass + PLACEHOLDER[0], com, inertia + PLACEHOLDER[1] * np.eye(3))
    return changed


def write_back_inertias(model: mujoco.MjModel, changed: list[tuple[str, float, np.ndarray, np.ndarray]]) -> None:
    """The URDF's exact inertias into the compiled model (principal moments along ``body_iquat``)."""
    for name, mass, com, inertia in changed:
        k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        moments, axes = np.linalg.eigh(inertia)
        if np.linalg.det(axes) < 0:
            axes[:, 0] = -axes[:, 0]
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, np.ascontiguousarray(axes).reshape(-1))
        model.body_mass[k], model.body_ipos[k] = mass, com
        model.body_inertia[k], model.body_iquat[k] = np.maximum(moments, 0.0), quat
    subtree = model.body_mass.copy()  # the subtree masses mj_comPos divides by (parents precede children)
    for k in range(model.nbody - 1, 0, -1):
        subtree[model.body_parentid[k]] += subtree[k]
    model.body_subtreemass[:] = subtree


def compile_spec(spec: mujoco.MjSpec, source: str) -> mujoco.MjModel:
    """``spec.compile()``; MuJoCo's refusal as a DescriptionError naming ``source``."""
    try:
        return spec.compile()
    except ValueError as exc:
        raise DescriptionError(f"{source}: MuJoCo cannot compile the tree ({' '.join(str(exc).split())})") from None


def tree_spec(urdf: str, gravity: np.ndarray, *, source: str = "<text>",
              error: type[Exception] = ParamsError) -> mujoco.MjSpec:
    """The ``MjSpec`` of a URDF's spanning tree, not yet compiled: :data:`COMPILER_OPTIONS` injected
    (every link a body of its own, the URDF's inertias untouched), gravity (m/s^2, shape (3,), in the
    root frame), contacts and joint limits off, dense Jacobians. No closure, no actuator.

    Raises:
        error (``ParamsError`` by default): no ``<robot>`` element, or a URDF MuJoCo cannot read.
    """
    try:
        spec = mujoco.MjSpec.from_string(with_compiler_options(urdf, source=source))
    except ParamsError as exc:
        raise error(str(exc)) from None
    except ValueError as exc:
        raise error(f"{source}: MuJoCo cannot read the URDF ({str(exc).splitlines()[0]})") from None
    spec.option.gravity = np.asarray(gravity, dtype=float)
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_LIMIT
    spec.option.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    for j in spec.joints:
        j.limited = mujoco.mjtLimited.mjLIMITED_FALSE
    return spec


def add_closure_constraints(spec: mujoco.MjSpec, closures: list[tuple[str, str, str]], *, source: str = "<text>",
                            error: type[Exception] = ParamsError, site_welds: bool = True) -> None:
    """One equality constraint per closure (a, b, kind) between sites at the two frames' origins
    (``closure_<frame>``, added once per frame): ``mjEQ_WELD`` for ``6d`` ("the sites coincide"),
    ``mjEQ_CONNECT`` for ``3d`` ("their origins coincide"), stiff (:data:`WELD_SOLREF`,
    :data:`WELD_SOLIMP`). ``site_welds`` False only to show why sites are needed: body-based welds,
    whose relative pose MuJoCo takes from qpos0.

    Raises:
        error: a closure frame that is no body of the spec.
    """
    for a, b, kind in closures:
        for name in (a, b):
            body = spec.body(name)
            if body is None:
                raise error(f"{source}: closure frame {name!r} is not a body of the URDF")
            if site_welds and spec.site(SITE_PREFIX + name) is None:
                body.add_site(name=SITE_PREFIX + name, pos=[0.0, 0.0, 0.0], quat=[1.0, 0.0, 0.0, 0.0])
        kind_of = mujoco.mjtEq.mjEQ_WELD if kind == "6d" else mujoco.mjtEq.mjEQ_CONNECT
        eq = spec.add_equality(name=f"{a}={b}", type=kind_of)
        if site_welds:
            eq.objtype, eq.name1, eq.name2 = mujoco.mjtObj.mjOBJ_SITE, SITE_PREFIX + a, SITE_PREFIX + b
        else:
            eq.objtype, eq.name1, eq.name2 = mujoco.mjtObj.mjOBJ_BODY, a, b
        eq.solref, eq.solimp = WELD_SOLREF, WELD_SOLIMP
