"""The URDF of I.Ca.Ro.'s spanning tree and its YAML sidecar of loop closures, written from a Params.

The tree (MODEL.md sections 1-2), leg i in its own coordinates, pre-rotated by R_i in {0}:

.. code-block:: text

    base --leg{i}_q1 (prismatic, x; actuated)--> leg{i}_slider      {S} = R_i Trans_x(q1)
         --leg{i}_q2 (revolute, x)-------------> leg{i}_link1       {A} = {S} Rot_x(q2)
         --leg{i}_q3 (prismatic, -z)-----------> leg{i}_link2       {B} = {A} Trans(-c, 0, -q3)
         --leg{i}_q4 (revolute, x)-------------> leg{i}_cross       {C} = {B} Rot_x(q4)
         --leg{i}_q5 (revolute, y)-------------> leg{i}_D           {D_i} = {C} Rot_y(q5)

The platform hangs on leg 1: ``platform`` is a fixed child of ``leg1_D`` with
^{D_1}T_1 = (R_1^T, -R_1^T e_1), so in the translational mode (q4 = -q2, q5 = 0) {1} is at p with
identity orientation. The platform also carries two fixed, massless frames ``platform_D2`` and
``platform_D3`` at ^1T_{D_i} = (R_i, e_i): where {D_2} and {D_3} sit when the robot is assembled. The
sidecar (Gepetto's example-parallel-robots convention) lists the two loop closures
``[leg{i}_D, platform_D{i}]`` as 6D weld constraints and the actuated joints ``leg{i}_q1``.

Numbers are written with ``repr`` (shortest round-trip form), so the same Params gives the same
bytes on every machine: the committed ``urdf/icaro.urdf`` can be checked for freshness.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from .._files import write_atomic
from ..params import Params, load_params

LEG_ROTATIONS: tuple[np.ndarray, ...] = (
    np.eye(3),
    np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
    np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]),
)
"""R_i, eq. (5): columns are the images in {0} of leg 1's axes; a_i = R_i x."""

for _R in LEG_ROTATIONS:
    _R.setflags(write=False)

LEGS: tuple[int, ...] = (1, 2, 3)
ACTUATED_JOINTS: tuple[str, ...] = tuple(f"leg{i}_q1" for i in LEGS)
"""Names of the actuated sliders, in the order of qa."""

PASSIVE_JOINTS: tuple[str, ...] = tuple(f"leg{i}_q{j}" for i in LEGS for j in (2, 3, 4, 5))

CLOSURES: tuple[tuple[str, str], ...] = tuple((f"leg{i}_D", f"platform_D{i}") for i in (2, 3))
"""(leg-side frame, platform-side frame) of each loop closure; they coincide when assembled."""

DEFAULT_URDF = Path("urdf/icaro.urdf")
"""Where ``icaro urdf`` writes by default (relative to the working directory)."""


def attachment_offset(params: Params, leg: int) -> np.ndarray:
    """e_i, m, in {0}: the attachment point of leg ``leg`` is D_i = p + e_i (MODEL.md section 2).

    e_1 = -(e/sqrt 2)(0, 1, 1); the others by the leg permutation, e_i = R_i e_1.
    """
    return LEG_ROTATIONS[leg - 1] @ (-(params.e / math.sqrt(2.0)) * np.array([0.0, 1.0, 1.0]))


def rpy_from_matrix(R: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix, with gimbal lock."""
    sy = math.hypot(R[0, 0], R[1, 0])
    if sy > 1e-9:
        return (math.atan2(R[2, 1], R[2, 2]), math.atan2(-R[2, 0], sy), math.atan2(R[1, 0], R[0, 0]))
    # pitch = +-pi/2: only yaw - roll (or yaw + roll) is defined; take roll = 0.
    return (0.0, math.atan2(-R[2, 0], sy), math.atan2(-R[0, 1], R[1, 1]))


def _num(x: float) -> str:
    x = float(x)
    return repr(0.0 if x == 0.0 else x)  # no "-0.0": same text for the same geometry


def _vec(v: Iterable[float]) -> str:
    return " ".join(_num(x) for x in v)


def _origin(xyz: Sequence[float] = (0.0, 0.0, 0.0), R: np.ndarray | None = None) -> str:
    rpy = (0.0, 0.0, 0.0) if R is None else rpy_from_matrix(R)
    return f'<origin xyz="{_vec(xyz)}" rpy="{_vec(rpy)}"/>'


def _inertial(params: Params, body: str) -> list[str]:
    b = params.body(body)
    I = b.inertia
    return [
        "    <inertial>",
        f"      {_origin(b.com)}",
        f'      <mass value="{_num(b.mass)}"/>',
        f'      <inertia ixx="{_num(I[0, 0])}" ixy="{_num(I[0, 1])}" ixz="{_num(I[0, 2])}" '
        f'iyy="{_num(I[1, 1])}" iyz="{_num(I[1, 2])}" izz="{_num(I[2, 2])}"/>',
        "    </inertial>",
    ]


def _visual(shape: str, xyz: Sequence[float] = (0.0, 0.0, 0.0), R: np.ndarray | None = None,
            material: str = "grey") -> list[str]:
    return [
        "    <visual>",
        f"      {_origin(xyz, R)}",
        f"      <geometry>{shape}</geometry>",
        f'      <material name="{material}"/>',
        "    </visual>",
    ]


def _box(x: float, y: float, z: float) -> str:
    return f'<box size="{_vec((x, y, z))}"/>'


def _cylinder(radius: float, length: float) -> str:
    return f'<cylinder radius="{_num(radius)}" length="{_num(length)}"/>'


def _rotation_z_to(n: np.ndarray) -> np.ndarray:
    """A rotation whose z column is the unit vector n (for a cylinder's axis)."""
    n = n / np.linalg.norm(n)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, n)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(n, x), n])


def _link(name: str, body: list[str] | None = None, visuals: Iterable[list[str]] = ()) -> list[str]:
    out = [f'  <link name="{name}">']
    if body:
        out += body
    for v in visuals:
        out += v
    out.append("  </link>")
    return out


def _joint(name: str, kind: str, parent: str, child: str, origin: str, axis: Sequence[float] | None = None,
           limits: tuple[float, float] | None = None, params: Params | None = None) -> list[str]:
    out = [f'  <joint name="{name}" type="{kind}">', f'    <parent link="{parent}"/>',
           f'    <child link="{child}"/>', f"    {origin}"]
    if axis is not None:
        out.append(f'    <axis xyz="{_vec(axis)}"/>')
    if limits is not None:
        assert params is not None
        # effort and velocity are the motors' peak values; URDF requires both on a limited joint.
        out.append(f'    <limit lower="{_num(limits[0])}" upper="{_num(limits[1])}" '
                   f'effort="{_num(params.max_force)}" velocity="{_num(params.max_speed)}"/>')
    out.append("  </joint>")
    return out


def _q2_limits(params: Params, leg: int) -> tuple[float, float]:
    """Range of q_{2,i} over the workspace cube (joint 2 is a limited revolute so that nq == nv).

    In leg coordinates D = (q1 - c, q3 sin q2, -q3 cos q2): q2 is the angle of (-D_z, D_y), whose
    extremes over the box of D_i = p + e_i lie at its corners unless the box holds the joint-2
    axis (then the whole turn is allowed). A 0.1 rad margin keeps the limit off the motion.
    """
    R = LEG_ROTATIONS[leg - 1]
    lo, hi = params.workspace_bounds
    ei = attachment_offset(params, leg)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    d = (corners + ei) @ R  # rows: R^T (p + e_i), leg coordinates
    dlo, dhi = d[:, 1:].min(axis=0), d[:, 1:].max(axis=0)
    if np.all(dlo <= 0.0) and np.all(dhi >= 0.0):
        return (-math.pi, math.pi)
    centre = (dlo + dhi) / 2.0
    ref = math.atan2(centre[0], -centre[1])
    ang = [ref + (math.atan2(y, -z) - ref + math.pi) % (2 * math.pi) - math.pi for y in (dlo[0], dhi[0])
           for z in (dlo[1], dhi[1])]
    return (min(ang) - 0.1, max(ang) + 0.1)


def urdf_text(params: Params) -> str:
    """The URDF of the spanning tree of ``params`` (see the module docstring); deterministic text."""
    lo, hi = params.workspace_bounds
    c = params.c
    q3_lo, q3_hi = params.q3_range
    rod = q3_hi + 0.1  # link 2's visual: from D toward the guide, past the longest reach
    reach = float(np.max(hi)) + c + 0.1
    origin = Path(params.source).name.replace("--", "-")  # "--" may not appear inside an XML comment
    lines = ['<?xml version="1.0"?>',
             f"<!-- I.Ca.Ro. spanning tree, generated by icaro.pinocchio_model.urdf from {origin}; "
             "loop closures in the .yaml beside this file. Do not edit by hand. -->",
             '<robot name="icaro">',
             '  <material name="grey"><color rgba="0.6 0.6 0.6 1.0"/></material>',
             '  <material name="blue"><color rgba="0.2 0.3 0.8 1.0"/></material>',
             '  <material name="orange"><color rgba="0.9 0.5 0.1 1.0"/></material>']
    guides = [_visual(_box(reach, 0.04, 0.04), R[:, 0] * reach / 2.0, R) for R in LEG_ROTATIONS]
    lines += _link("base", visuals=guides)
    for i in LEGS:
        R = LEG_ROTATIONS[i - 1]
        q2_lim = _q2_limits(params, i)
        names = {k: f"leg{i}_{k}" for k in ("slider", "link1", "link2", "cross", "D")}
        lines += _joint(f"leg{i}_q1", "prismatic", "base", names["slider"], _origin(R=R), (1.0, 0.0, 0.0),
                        (lo[i - 1] + c, hi[i - 1] + c), params)
        lines += _link(names["slider"], _inertial(params, "slider"), [_visual(_box(0.2, 0.12, 0.06), material="blue")])
        lines += _joint(f"leg{i}_q2", "revolute", names["slider"], names["link1"], _origin(), (1.0, 0.0, 0.0),
                        q2_lim, params)
        lines += _link(names["link1"], _inertial(params, "link1"),
                       [_visual(_box(c, 0.04, 0.04), (-c / 2.0, 0.0, 0.0)),
                        _visual(_cylinder(0.03, 0.15), (-c, 0.0, 0.0))])
        lines += _joint(f"leg{i}_q3", "prismatic", names["link1"], names["link2"], _origin((-c, 0.0, 0.0)),
                        (0.0, 0.0, -1.0), (q3_lo, q3_hi), params)
        lines += _link(names["link2"], _inertial(params, "link2"),
                       [_visual(_cylinder(0.015, rod), (0.0, 0.0, rod / 2.0), material="orange")])
        lines += _joint(f"leg{i}_q4", "revolute", names["link2"], names["cross"], _origin(), (1.0, 0.0, 0.0),
                        (-q2_lim[1], -q2_lim[0]), params)
        lines += _link(names["cross"], _inertial(params, "cross"),
                       [_visual(_box(0.06, 0.02, 0.02)), _visual(_box(0.02, 0.06, 0.02))])
        # q5 = 0 in the translational mode; +-pi/2 is the U-joint's mechanical range.
        lines += _joint(f"leg{i}_q5", "revolute", names["cross"], names["D"], _origin(), (0.0, 1.0, 0.0),
                        (-math.pi / 2.0, math.pi / 2.0), params)
        lines += _link(names["D"])
    R1, e1 = LEG_ROTATIONS[0], attachment_offset(params, 1)
    lines += _joint("leg1_D_to_platform", "fixed", "leg1_D", "platform", _origin(-R1.T @ e1, R1.T))
    n = np.ones(3) / math.sqrt(3.0)
    lines += _link("platform", _inertial(params, "platform"),
                   [_visual(_cylinder(1.2 * params.e, 0.02), R=_rotation_z_to(n), material="blue")])
    for leg_frame, plat_frame in CLOSURES:
        i = int(plat_frame[-1])
        lines += _joint(f"platform_to_{plat_frame}", "fixed", "platform", plat_frame,
                        _origin(attachment_offset(params, i), LEG_ROTATIONS[i - 1]))
        lines += _link(plat_frame)
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def yaml_text(params: Params) -> str:
    """The sidecar of loop closures, in Gepetto's example-parallel-robots convention."""
    del params  # the closures and motors are the same for every parameter set of the family
    pairs = ", ".join(f"['{a}', '{b}']" for a, b in CLOSURES)
    return (
        "# Loop closures of urdf/icaro.urdf (Gepetto example-parallel-robots convention): each pair of\n"
        "# frames coincides when the robot is assembled; 6d = a weld. Generated, do not edit by hand.\n"
        f"closed_loop: [{pairs}]\n"
        f"type: [{', '.join(repr('6d') for _ in CLOSURES)}]\n"
        f"name_mot: [{', '.join(repr(n) for n in ACTUATED_JOINTS)}]\n"
    )


def sidecar_path(urdf_path: str | Path) -> Path:
    """The YAML sidecar beside a URDF: same stem, ``.yaml``."""
    return Path(urdf_path).with_suffix(".yaml")


@dataclass(frozen=True)
class WrittenFiles:
    """Paths written by :func:`write_urdf`."""

    urdf: Path
    yaml: Path


def write_urdf(params: Params, out: str | Path) -> WrittenFiles:
    """Write the URDF of ``params`` to ``out`` and its YAML sidecar beside it (same stem, .yaml)."""
    out = Path(out)
    write_atomic(out, urdf_text(params))
    side = sidecar_path(out)
    write_atomic(side, yaml_text(params))
    return WrittenFiles(out, side)


def register(subparsers: argparse._SubParsersAction, name: str) -> None:
    """Add ``icaro urdf [--params FILE] [--out FILE]`` to the command line (see :mod:`icaro.cli`)."""
    p = subparsers.add_parser(name, help="write the URDF (and its .yaml sidecar of loop closures) of a parameter set",
                              description="Write the URDF of I.Ca.Ro.'s spanning tree and, beside it with the same "
                                          "stem, the .yaml sidecar listing the loop closures and the actuated joints.")
    p.add_argument("--params", metavar="FILE", default=None,
                   help="parameter set (TOML); default: the bundled reference set")
    p.add_argument("--out", metavar="FILE", default=str(DEFAULT_URDF),
                   help=f"URDF to write (default: {DEFAULT_URDF}); the sidecar goes to the same stem .yaml")
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    params = load_params(args.params)
    files = write_urdf(params, args.out)
    print(f"wrote {files.urdf} and {files.yaml}")
    return 0
