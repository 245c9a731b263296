r"""Closed-chain robots written from their assembled shape: the URDF of the spanning tree and its
loop-closure sidecar, for the test robots of ``robots/`` and the big mechanisms of the benchmark.

A :class:`Design` is given the world pose of every joint frame at one assembled configuration (the
*design* pose: the closure frames coincide there by construction) and writes the URDF the way CAD
exports look: every joint origin relative to its parent link, rpy angles, full inertia tensors in
the link frames, optional ``package://`` meshes. Each joint k gets a zero offset :math:`c_k`: its
origin is :math:`T_k = W_{parent}^{-1}\, W_k\, \mathrm{Rot}(a_k, -c_k)` (revolute; a translation
:math:`-c_k a_k` for a prismatic joint), so that the robot is assembled at :math:`q = c` (the
*working* configuration, :meth:`Design.working`) and not at q = 0; the joint limits written are
:math:`c_k \pm w_k`, so the middle of the limits is the working configuration.

Units: m, rad, kg, kg m². Numbers are written in full (Python's shortest repr; below 1e-15 as 0), so
the design pose is closed to round-off (about 1e-16 m).

:func:`five_bar_chain` and :func:`four_bar_ladder` build the big planar mechanisms of the benchmark
(tens of joints, tens of loops).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from .formats._frames import rpy_from_matrix

_LOCAL_AXES = {"z": (0.0, 0.0, 1.0), "-z": (0.0, 0.0, -1.0), "x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0)}


def _fmt(x: float) -> str:
    v = 0.0 if abs(x) < 1e-15 else float(x)
    return "0" if v == 0 else repr(v)


def _vec(v: Sequence[float]) -> str:
    return " ".join(_fmt(x) for x in v)


def _unit(v: Sequence[float]) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    return a / np.linalg.norm(a)


def rotation_about(axis: Sequence[float], angle: float) -> np.ndarray:
    """Rodrigues: the rotation by ``angle`` (rad) about the unit ``axis``, (3, 3)."""
    k = _unit(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def frame_with_z(axis: Sequence[float], ref: Sequence[float] = (1.0, 0.0, 0.0)) -> np.ndarray:
    """A rotation (columns x, y, z in world coordinates) whose z is ``axis`` and whose x is the
    part of ``ref`` orthogonal to it (world z when ``ref`` is nearly parallel)."""
    z = _unit(axis)
    r = np.asarray(ref, dtype=float)
    if abs(float(_unit(r) @ z)) > 0.95:
        r = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.95 else np.array([0.0, 1.0, 0.0])
    x = _unit(r - (r @ z) * z)
    return np.column_stack([x, np.cross(z, x), z])


def _to_z(local: np.ndarray) -> np.ndarray:
    """A rotation Q with Q local = e_z (local one of ±e_i)."""
    z = np.array([0.0, 0.0, 1.0])
    c = np.cross(local, z)
    if np.linalg.norm(c) < 1e-12:
        return np.eye(3) if local @ z > 0 else rotation_about((1, 0, 0), math.pi)
    return rotation_about(c, math.acos(float(np.clip(local @ z, -1, 1))))


def rod_inertia(mass: float, p0: Sequence[float], p1: Sequence[float], radius: float
                ) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, centre of mass, inertia about it in world coordinates) of a solid cylinder from p0 to p1."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    u = _unit(p1 - p0)
    length = float(np.linalg.norm(p1 - p0))
    axial = 0.5 * mass * radius**2
    transverse = mass * (3 * radius**2 + length**2) / 12
    inertia = transverse * np.eye(3) + (axial - transverse) * np.outer(u, u)
    return mass, 0.5 * (p0 + p1), inertia


def ball_inertia(mass: float, centre: Sequence[float], radius: float) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, centre, inertia) of a solid sphere (2/5 m r²)."""
    return mass, np.asarray(centre, float), 0.4 * mass * radius**2 * np.eye(3)


@dataclass
class _Link:
    name: str
    R: np.ndarray
    p: np.ndarray
    inertial: tuple[float, np.ndarray, np.ndarray] | None = None
    meshes: list[str] = field(default_factory=list)


@dataclass
class _Joint:
    name: str
    type: str
    parent: str
    child: str
    local_axis: np.ndarray
    offset: float
    limits: tuple[float, float] | None
    comment: str | None = None


class Design:
    """A robot given by its design pose (see the module docstring).

    Args:
        name: the robot's name (``<robot name=...>``).
        root: the root link (at the world origin, world-aligned).
        comment: an XML comment written at the top of the URDF.
    """

    def __init__(self, name: str, root: str, comment: str | None = None) -> None:
        self.name, self.root, self.comment = name, root, comment
        self.links: dict[str, _Link] = {root: _Link(root, np.eye(3), np.zeros(3))}
        self.joints: list[_Joint] = []
        self.closures: list[tuple[str, str, str]] = []
        self.motors: list[str] = []

    def joint(self, name: str, type: str, parent: str, child: str, at: Sequence[float],
              axis: Sequence[float] | None = None, *, frame: np.ndarray | None = None, local: str = "z",
              offset: float = 0.0, half_range: float | None = None, motor: bool = False,
              limit_tag: bool = True) -> str:
        """Add joint ``name`` (``revolute``, ``continuous``, ``prismatic``, ``fixed``) from ``parent``
        to a new link ``child`` whose frame, at the design pose, is at the world point ``at`` with
        the joint axis ``axis`` (world; written as the local axis ``local``) or the rotation
        ``frame``. ``half_range``: limits ``offset ± half_range`` (None: no limits for a continuous
        joint, or a revolute without a ``<limit>`` when ``limit_tag`` is False). Returns ``child``."""
        if child in self.links:
            raise ValueError(f"link {child!r} exists")
        local_axis = np.array(_LOCAL_AXES[local])
        if frame is None:
            if axis is None:
                raise ValueError(f"joint {name!r}: give axis or frame")
            R = frame_with_z(axis) @ _to_z(local_axis)
        else:
            R = np.asarray(frame, dtype=float)
        limits = None if half_range is None else (offset - half_range, offset + half_range)
        if type in ("revolute", "prismatic") and limits is None and limit_tag:
            raise ValueError(f"joint {name!r}: a {type} joint with a <limit> needs half_range")
        if type == "fixed" and offset:
            raise ValueError(f"joint {name!r}: a fixed joint has no offset")
        self.links[child] = _Link(child, R, np.asarray(at, dtype=float))
        self.joints.append(_Joint(name, type, parent, child, local_axis, offset, limits))
        if motor:
            self.motors.append(name)
        return child

    def inertial(self, link: str, body: tuple[float, np.ndarray, np.ndarray]) -> None:
        """Set ``link``'s mass, centre of mass and inertia (world coordinates at the design pose)."""
        self.links[link].inertial = body

    def mesh(self, link: str, filename: str) -> None:
        """A visual and a collision mesh (a file name only: nothing is read)."""
        self.links[link].meshes.append(filename)

    def close(self, frame_a: str, frame_b: str, kind: str) -> None:
        """A closure ``6d`` (weld) or ``3d`` (point) between two links (coincident at design)."""
        a, b = self.links[frame_a], self.links[frame_b]
        if np.linalg.norm(a.p - b.p) > 1e-9 or (kind == "6d" and np.linalg.norm(a.R - b.R) > 1e-9):
            raise ValueError(f"closure {frame_a} - {frame_b} is not closed at the design pose")
        self.closures.append((frame_a, frame_b, kind))

    def working(self) -> dict[str, float]:
        """The working configuration (the assembled design pose): joint name -> c_k."""
        return {j.name: j.offset for j in self.joints if j.type != "fixed"}

    # -- writing ----------------------------------------------------------------------------

    def _link_xml(self, link: _Link) -> list[str]:
        out = [f'  <link name="{link.name}">']
        if link.inertial is not None:
            mass, com_w, inertia_w = link.inertial
            com = link.R.T @ (np.asarray(com_w) - link.p)
            inertia = link.R.T @ inertia_w @ link.R
            out += ["    <inertial>", f'      <origin xyz="{_vec(com)}" rpy="0 0 0"/>',
                    f'      <mass value="{_fmt(mass)}"/>',
                    f'      <inertia ixx="{_fmt(inertia[0, 0])}" ixy="{_fmt(inertia[0, 1])}" '
                    f'ixz="{_fmt(inertia[0, 2])}" iyy="{_fmt(inertia[1, 1])}" iyz="{_fmt(inertia[1, 2])}" '
                    f'izz="{_fmt(inertia[2, 2])}"/>', "    </inertial>"]
        for mesh in link.meshes:
            for tag in ("visual", "collision"):
                out += [f"    <{tag}>", '      <origin xyz="0 0 0" rpy="0 0 0"/>',
                        f'      <geometry><mesh filename="{mesh}" scale="0.001 0.001 0.001"/></geometry>',
                        f"    </{tag}>"]
        out.append("  </link>")
        return out

    def _joint_xml(self, j: _Joint) -> list[str]:
        parent, child = self.links[j.parent], self.links[j.child]
        R = child.R.copy()
        p = child.p.copy()
        if j.type in ("revolute", "continuous"):
            R = R @ rotation_about(j.local_axis, -j.offset)
        elif j.type == "prismatic":
            p = p - j.offset * (child.R @ j.local_axis)
        R_o = parent.R.T @ R
        p_o = parent.R.T @ (p - parent.p)
        out = [f'  <joint name="{j.name}" type="{j.type}">',
               f'    <origin xyz="{_vec(p_o)}" rpy="{_vec(rpy_from_matrix(R_o))}"/>',
               f'    <parent link="{j.parent}"/>', f'    <child link="{j.child}"/>']
        if j.type != "fixed":
            out.append(f'    <axis xyz="{_vec(j.local_axis)}"/>')
        if j.limits is not None:
            out.append(f'    <limit lower="{_fmt(j.limits[0])}" upper="{_fmt(j.limits[1])}" effort="100" '
                       'velocity="10"/>')
        elif j.type == "continuous":
            out.append('    <limit effort="100" velocity="10"/>')
        out.append("  </joint>")
        return out

    def urdf(self) -> str:
        """The URDF text: the root link, then each joint followed by its child link."""
        out = ['<?xml version="1.0" encoding="utf-8"?>']
        if self.comment:
            out.append(f"<!-- {self.comment} -->")
        out.append(f'<robot name="{self.name}">')
        out += self._link_xml(self.links[self.root])
        for j in self.joints:
            out += self._joint_xml(j)
            out += self._link_xml(self.links[j.child])
        out.append("</robot>")
        return "\n".join(out) + "\n"

    def sidecar(self, style: str = "inline", header: str | None = None) -> str:
        """The Gepetto-convention sidecar: ``closed_loop``, ``type``, ``name_mot``, inline lists
        with single quotes (``inline``) or block lists with double quotes (``block``)."""
        out = [f"# {line}" for line in (header or "").splitlines()]
        if style == "inline":
            pairs = ", ".join(f"['{a}', '{b}']" for a, b, _ in self.closures)
            out += [f"closed_loop: [{pairs}]", "type: [" + ", ".join(f"'{k}'" for *_, k in self.closures) + "]",
                    "name_mot: [" + ", ".join(f"'{m}'" for m in self.motors) + "]"]
        else:
            out.append("closed_loop:")
            out += [f'  - ["{a}", "{b}"]' for a, b, _ in self.closures]
            out.append("type:")
            out += [f"  - {k}" for *_, k in self.closures]
            out.append("name_mot:")
            out += [f'  - "{m}"' for m in self.motors]
        return "\n".join(out) + "\n"


_Y = (0.0, 1.0, 0.0)


def circle_meet(a: np.ndarray, ra: float, b: np.ndarray, rb: float, side: float) -> np.ndarray:
    """The point of the x-z plane at distance ra from a and rb from b, on the ``side`` (+1/-1) of a->b."""
    d = b - a
    L = float(np.linalg.norm(d))
    x = (ra**2 - rb**2 + L**2) / (2 * L)
    h = math.sqrt(ra**2 - x**2)
    e = d / L
    n = np.array([-e[2], 0.0, e[0]])  # e rotated by +90 degrees in the x-z plane
    return a + x * e + side * h * n


def _rod(design: Design, link: str, p0: np.ndarray, p1: np.ndarray, mass: float, radius: float = 0.01) -> None:
    design.inertial(link, rod_inertia(mass, p0, p1, radius))


def five_bar(design: Design, base: str, origin: np.ndarray, prefix: str, *, weld: bool,
             offsets: Sequence[float], size: float = 1.0, end: np.ndarray | None = None) -> tuple[str, str]:
    """A planar five-bar in the x-z plane (axes along world y) hung from ``base`` at ``origin``:
    motors ``<prefix>m1``, ``<prefix>m2``, elbows ``<prefix>e1``, ``<prefix>e2``; closed at the
    end-effector by a point (``weld`` False: the end-effector joint is cut) or by a weld with an
    end-effector joint ``<prefix>ee`` kept in the tree. ``offsets``: zero offsets of m1, e1, m2,
    e2 (and ee). Returns (effector link, the link of the second chain's end)."""
    s = size
    a1, a2 = origin + s * np.array([-0.1, 0, 0]), origin + s * np.array([0.1, 0, 0])
    p = origin + s * np.array([0.03, 0, -0.3]) if end is None else end
    e1 = circle_meet(a1, 0.2 * s, p, 0.25 * s, +1.0)
    e2 = circle_meet(a2, 0.2 * s, p, 0.25 * s, -1.0)
    if e1[0] > e2[0]:
        e1 = circle_meet(a1, 0.2 * s, p, 0.25 * s, -1.0)
        e2 = circle_meet(a2, 0.2 * s, p, 0.25 * s, +1.0)
    c = list(offsets) + [0.0] * 5
    for k, (a, e, side) in enumerate(((a1, e1, 1), (a2, e2, 2))):
        prox = design.joint(f"{prefix}m{side}", "revolute", base, f"{prefix}proximal{side}", a, _Y,
                            offset=c[2 * k], half_range=0.6, motor=True)
        _rod(design, prox, a, e, 0.4 * s)
        dist = design.joint(f"{prefix}e{side}", "revolute", prox, f"{prefix}distal{side}", e, _Y,
                            offset=c[2 * k + 1], half_range=1.0)
        _rod(design, dist, e, p, 0.3 * s)
    rot = design.links[f"{prefix}distal1"].R
    if weld:
        eff = design.joint(f"{prefix}ee", "revolute", f"{prefix}distal1", f"{prefix}effector", p, _Y,
                           offset=c[4], half_range=1.5)
        design.inertial(eff, ball_inertia(0.05 * s, p, 0.02 * s))
        tip2 = design.joint(f"{prefix}tip2_joint", "fixed", f"{prefix}distal2", f"{prefix}tip2", p, frame=rot)
        design.close(eff, tip2, "6d")
        return eff, tip2
    tip1 = design.joint(f"{prefix}tip1_joint", "fixed", f"{prefix}distal1", f"{prefix}tip1", p, frame=rot)
    tip2 = design.joint(f"{prefix}tip2_joint", "fixed", f"{prefix}distal2", f"{prefix}tip2", p, frame=rot)
    design.close(tip1, tip2, "3d")
    return tip1, tip2


def five_bar_chain(n: int) -> Design:
    """``n`` planar five-bars stacked, each hung from the previous one's effector, each closed by a
    weld: 5n joints, 6n constraint rows (rank 3n), 2n motors (n = 6: 30 joints, 36 rows)."""
    design = Design(f"five_bar_chain_{n}", "base", f"{n} five-bars in series, written by icaro.multibody.synthetic")
    parent, origin = "base", np.zeros(3)
    for k in range(n):
        eff, _ = five_bar(design, parent, origin, f"fb{k}/", weld=True,
                          offsets=(0.3 + 0.01 * k, -0.4, -0.2, 0.5, 0.6), size=0.5**0)
        parent, origin = eff, design.links[eff].p.copy()
    return design


def four_bar_ladder(n: int) -> Design:
    """``n`` planar four-bars in series (x-z plane), each one's coupler the next one's ground, each
    cut at its coupler-rocker pin and closed by a point: 3n joints, 3n rows (rank 2n), n motors
    (n = 26: 78 joints, 26 loops)."""
    design = Design(f"four_bar_ladder_{n}", "base", f"{n} four-bars in series, written by icaro.multibody.synthetic")
    ground, ga, gb = "base", np.array([0.0, 0, 0]), np.array([0.3, 0, 0])
    for k in range(n):
        pre = f"cell{k}/"
        e = _unit(gb - ga)
        nrm = np.array([-e[2], 0.0, e[0]])
        ang = math.radians(70)
        c = ga + 0.1 * (math.cos(ang) * e + math.sin(ang) * nrm)
        d = circle_meet(gb, 0.2, c, 0.28, -1.0)
        if (d - ga) @ nrm < 0:
            d = circle_meet(gb, 0.2, c, 0.28, +1.0)
        crank = design.joint(pre + "crank", "revolute", ground, pre + "crank", ga, _Y, offset=0.2, half_range=0.6,
                             motor=True)
        _rod(design, crank, ga, c, 0.2)
        coupler = design.joint(pre + "coupler", "revolute", crank, pre + "coupler", c, _Y, offset=-0.3,
                               half_range=1.0)
        _rod(design, coupler, c, d, 0.3)
        rocker = design.joint(pre + "rocker", "revolute", ground, pre + "rocker", gb, _Y, offset=0.25,
                              half_range=1.0)
        _rod(design, rocker, gb, d, 0.25)
        t1 = design.joint(pre + "pin_a_joint", "fixed", coupler, pre + "pin_a", d, frame=design.links[coupler].R)
        t2 = design.joint(pre + "pin_b_joint", "fixed", rocker, pre + "pin_b", d, frame=design.links[coupler].R)
        design.close(t1, t2, "3d")
        ground, ga, gb = coupler, c, d
    return design


__all__ = ["Design", "ball_inertia", "circle_meet", "five_bar", "five_bar_chain", "four_bar_ladder", "frame_with_z", "rod_inertia",
           "rotation_about"]
