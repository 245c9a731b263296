"""A closed-chain robot as files describe it: the URDF of its spanning tree and the loop-closure
sidecar beside it, read without any engine.

:func:`load_description` reads and checks both files once and returns a frozen
:class:`RobotDescription`: the one-dof joints in URDF order (the order of every joint vector icaro
gives, whatever order an engine uses inside), the fixed joints, the links (the frames a closure can
name), the closures, the motors, gravity, and :attr:`RobotDescription.tree_urdf`, the text every
engine loads: the same tree with every ``<visual>`` and ``<collision>`` removed (dynamics needs no
geometry, and CAD exports name meshes, ``package://...``, that rarely resolve) and every joint limit
opened (the engines' dynamics are limit-free; the limits stay in :attr:`JointDescription.lower` /
``upper`` for icaro's own checks).

The sidecar follows Gepetto's example-parallel-robots convention (:mod:`.sidecar`):
``closed_loop`` (pairs of frames that coincide when the robot is assembled), ``type`` (``6d``, a
weld: 6 constraint rows; ``3d``, a point contact: 3 rows) and ``name_mot`` (the actuated joints).
No sidecar means a tree robot: no closure, every joint a motor.

The engines' structure analysis (assembly, rank, mobility) is :mod:`.mechanism`; the algebra of the
closed chain is :mod:`.closed_chain`.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from .._files import decode_text
from ..errors import DescriptionError, InputError
from .sidecar import read_sidecar

DEFAULT_GRAVITY = (0.0, 0.0, -9.81)
"""m/s², in the URDF's root frame: a URDF carries no gravity."""

OPEN_LIMIT = 1.0e6
"""rad or m: the limits written into :attr:`RobotDescription.tree_urdf` (the engines never meet them)."""

MAX_FILE_BYTES = 64 * 2**20
"""The largest URDF or sidecar icaro reads (64 MiB; a CAD export with inline meshes stays far below)."""

MOVABLE_TYPES = ("revolute", "continuous", "prismatic")
"""Joint types of the tree's coordinates, one each (nq == nv). ``fixed`` joints make frames."""

_DECLARATION = re.compile(r"<!\s*(DOCTYPE|ENTITY)\b", re.IGNORECASE)
_COMMENT = re.compile(r"<!--.*?-->", re.DOTALL)

_UNSUPPORTED = {"floating": "a floating joint (6 dof)", "planar": "a planar joint (3 dof)"}


@dataclass(frozen=True)
class JointDescription:
    """One joint of the tree, as the URDF gives it.

    Attributes:
        name, type: the URDF's (``revolute``, ``continuous``, ``prismatic`` or ``fixed``).
        parent, child: link names.
        axis: unit axis in the joint frame (the URDF's ``<axis>``, default x), shape (3,).
        lower, upper: position limits (rad or m), None where the URDF gives none (continuous
            joints, a missing ``<limit>``, a ``<limit>`` without ``lower`` or ``upper``, or
            ``lower="0" upper="0"``, which CAD exporters such as SolidWorks' write when no limit
            was set; the URDF specification's default of 0 for a missing one would lock the joint).
    """

    name: str
    type: str
    parent: str
    child: str
    axis: tuple[float, float, float]
    lower: float | None
    upper: float | None

    @property
    def has_limits(self) -> bool:
        return self.lower is not None and self.upper is not None


@dataclass(frozen=True)
class Closure:
    """A loop closure: frames ``frame_a`` and ``frame_b`` (links of the tree) coincide once assembled.

    ``kind`` ``6d``: the frames coincide (6 rows: 3 of position, 3 of orientation); ``3d``: their
    origins coincide (3 rows of position).
    """

    frame_a: str
    frame_b: str
    kind: str

    @property
    def rows(self) -> int:
        return 6 if self.kind == "6d" else 3


@dataclass(frozen=True, eq=False)
class RobotDescription:
    """The robot as its files describe it (see the module docstring).

    Attributes:
        name: the URDF's robot name.
        urdf_path, sidecar_path: where it was read from (None for text, or no sidecar).
        joints: the one-dof joints in URDF order: index k of every joint vector is ``joints[k]``.
        fixed_joints: the fixed joints, URDF order.
        links: every link name, URDF order; ``root`` the one that is no joint's child.
        closures: the loop closures, sidecar order.
        motors: names of the actuated joints, sidecar order (every joint for a tree robot).
        gravity: m/s², in the root frame, shape (3,).
        tree_urdf: the URDF text every engine loads (no geometry, open limits).
        link_masses: kg per link (0 where the URDF has no ``<inertial>``).
        meshes: the mesh file names the URDF referred to (removed from ``tree_urdf``).
    """

    name: str
    urdf_path: Path | None
    sidecar_path: Path | None
    joints: tuple[JointDescription, ...]
    fixed_joints: tuple[JointDescription, ...]
    links: tuple[str, ...]
    root: str
    closures: tuple[Closure, ...]
    motors: tuple[str, ...]
    gravity: np.ndarray
    tree_urdf: str
    link_masses: dict[str, float]
    meshes: tuple[str, ...]

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    @property
    def nv(self) -> int:
        """Coordinates of the tree (one per one-dof joint; nq == nv)."""
        return len(self.joints)

    @property
    def motor_indices(self) -> np.ndarray:
        """Indices of the motors in the joint vector, sidecar order."""
        names = self.joint_names
        return np.array([names.index(m) for m in self.motors], dtype=int)

    @property
    def constraint_rows(self) -> int:
        return sum(c.rows for c in self.closures)

    @property
    def source(self) -> str:
        return str(self.urdf_path) if self.urdf_path is not None else f"<urdf {self.name}>"

    def check_links(self, frames: Sequence[str]) -> None:
        """Raise InputError naming the first of ``frames`` that is not one of :attr:`links`: a frame a
        caller asks an engine for (``frame_positions``) is an argument, so an unknown one is a bad
        input, whatever the engine."""
        for name in frames:
            if name not in self.links:
                shown = ", ".join(self.links[:12]) + (f", ... ({len(self.links)} in all)" if len(self.links) > 12 else "")
                raise InputError(f"frame {name!r}: not a link of {self.source} (its links: {shown})")


def _read_text(path: Path, what: str) -> str:
    try:
        if not path.is_file():
            kind = "a folder" if path.is_dir() else "not a regular file" if path.exists() else "not found"
            raise DescriptionError(f"{path}: {kind}; expected a {what}")
        if path.stat().st_size > MAX_FILE_BYTES:
            raise DescriptionError(f"{path}: {path.stat().st_size} bytes; a {what} of at most "
                                   f"{MAX_FILE_BYTES // 2**20} MiB was expected")
        data = path.read_bytes()
    except OSError as exc:
        raise DescriptionError(f"{path}: cannot read the {what} ({exc.strerror or exc})") from None
    return decode_text(data, str(path), what, DescriptionError)


def _floats(text: str | None, n: int, default: tuple[float, ...], where: str) -> tuple[float, ...]:
    if text is None:
        if len(default) != n:  # a required attribute (<mass value>, a limit's bound): missing
            raise DescriptionError(f"{where}: expected {n} number{'s' if n > 1 else ''}, got none")
        return default
    try:
        vals = tuple(float(x) for x in text.split())
    except ValueError:
        raise DescriptionError(f"{where}: expected {n} numbers, got {text!r}") from None
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise DescriptionError(f"{where}: expected {n} finite numbers, got {text!r}")
    return vals


_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _origin(el: ET.Element | None, where: str) -> None:
    """Check an ``<origin xyz rpy>`` (the engines read it; a xacro leftover such as ``${l}`` would
    otherwise reach each engine's parser and come back as its own message, or a traceback)."""
    if el is not None:
        for key in ("xyz", "rpy"):
            _floats(el.get(key), 3, (0.0, 0.0, 0.0), f"{where} <origin {key}>")


def _inertia(el: ET.Element | None, mass_el: ET.Element | None, where: str) -> None:
    """Check an ``<inertial>``: a ``<mass>`` and all six ``<inertia>`` moments, finite (the URDF
    specification requires both; Pinocchio's parser takes the missing ones as 0 after printing an
    error, MuJoCo refuses them: the engines would not share the tree). A non-physical inertia
    (A + B < C) is left to the engines: MuJoCo and Drake refuse it naming the link, Pinocchio takes it
    (18 of example-robot-data's 77 URDFs have one, so icaro does not refuse them for every engine)."""
    if mass_el is None:
        raise DescriptionError(f"{where} <inertial>: expected a <mass value=...> element")
    if el is None:
        raise DescriptionError(f"{where} <inertial>: expected an <inertia ixx ixy ixz iyy iyz izz> element")
    missing = [k for k in _INERTIA_KEYS if el.get(k) is None]
    if missing:
        raise DescriptionError(f"{where} <inertia>: attribute {missing[0]} missing; expected ixx ixy ixz iyy iyz izz")
    for k in _INERTIA_KEYS:
        _floats(el.get(k), 1, (), f"{where} <inertia {k}>")


def _limit(el: ET.Element | None, key: str, where: str) -> float | None:
    if el is None or el.get(key) is None:
        return None
    return _floats(el.get(key), 1, (), f"{where} <limit {key}>")[0]


def _parse_urdf(text: str, source: str) -> tuple[str, list[JointDescription], list[str], dict[str, float],
                                                  list[str], ET.Element]:
    # A URDF has no use for a document type: refusing DOCTYPE and ENTITY declarations before expat
    # sees them closes entity expansion ("billion laughs", external entities) on untrusted files.
    found = _DECLARATION.search(_COMMENT.sub("", text))
    if found:
        raise DescriptionError(f"{source}: a <!{found.group(1).upper()} ...> declaration; a URDF needs none "
                               "(entities are refused: they can expand without bound)")
    try:
        robot = ET.fromstring(text)
    except ET.ParseError as exc:
        raise DescriptionError(f"{source}: not valid XML ({exc})") from None
    if robot.tag != "robot":
        raise DescriptionError(f"{source}: expected a <robot> root element, got <{robot.tag}>")
    for el in robot.iter():
        if isinstance(el.tag, str) and el.tag.startswith("{") and "xacro" in el.tag:
            raise DescriptionError(f"{source}: a <xacro:{el.tag.split('}')[1]}> element; this is an unexpanded "
                                   "xacro file (expand it first: xacro robot.urdf.xacro > robot.urdf)")
    links, masses = [], {}
    for el in robot.findall("link"):
        name = el.get("name")
        if not name:
            raise DescriptionError(f"{source}: a <link> without a name")
        if name in masses:
            raise DescriptionError(f"{source}: link {name!r} is defined twice")
        where = f"{source}: link {name!r}"
        _origin(el.find("inertial/origin"), f"{where} <inertial>")
        mass_el = el.find("inertial/mass")
        if mass_el is not None and mass_el.get("value") is None:
            raise DescriptionError(f"{where} <mass>: expected a value attribute (kg)")
        if el.find("inertial") is not None:
            _inertia(el.find("inertial/inertia"), mass_el, where)
        mass = 0.0 if mass_el is None else _floats(mass_el.get("value"), 1, (), f"{where} <mass value>")[0]
        if mass < 0:
            raise DescriptionError(f"{source}: link {name!r} has a negative mass {mass}; expected >= 0")
        links.append(name)
        masses[name] = mass
    joints = []
    for el in robot.findall("joint"):
        name, jtype = el.get("name"), el.get("type")
        where = f"{source}: joint {name!r}"
        if not name or not jtype:
            raise DescriptionError(f"{source}: a <joint> without a name or a type")
        if jtype in _UNSUPPORTED:
            raise DescriptionError(f"{where} is {_UNSUPPORTED[jtype]}; the three engines share only revolute, "
                                   "continuous, prismatic and fixed joints")
        if jtype not in MOVABLE_TYPES + ("fixed",):
            raise DescriptionError(f"{where}: unknown joint type {jtype!r}; expected one of "
                                   f"{', '.join(MOVABLE_TYPES + ('fixed',))}")
        if el.find("mimic") is not None:
            raise DescriptionError(f"{where} has a <mimic> tag; mimic joints are not supported "
                                   "(write the coupling as a closure)")
        parent, child = el.find("parent"), el.find("child")
        if parent is None or child is None or not parent.get("link") or not child.get("link"):
            raise DescriptionError(f"{where}: expected <parent link=...> and <child link=...>")
        for end in (parent.get("link"), child.get("link")):
            if end not in masses:
                raise DescriptionError(f"{where}: link {end!r} is not defined in the URDF")
        _origin(el.find("origin"), where)
        axis = _floats(el.find("axis").get("xyz") if el.find("axis") is not None else None, 3, (1.0, 0.0, 0.0),
                       f"{where} <axis xyz>")
        norm = math.sqrt(sum(a * a for a in axis))
        if jtype != "fixed" and not norm > 1e-12:
            raise DescriptionError(f"{where}: the axis is zero; expected a direction")
        axis = tuple(a / norm for a in axis) if norm > 0 else axis
        lim = el.find("limit")
        lower = upper = None
        if jtype in ("revolute", "prismatic"):
            lower, upper = _limit(lim, "lower", where), _limit(lim, "upper", where)
            if lower is not None and upper is not None and not lower <= upper:
                raise DescriptionError(f"{where}: <limit lower={lower} upper={upper}>; expected lower <= upper")
            if lower == upper == 0.0:  # what CAD exporters write for "no limit set": a joint, not a weld
                lower = upper = None
        joints.append(JointDescription(name, jtype, parent.get("link"), child.get("link"), axis, lower, upper))
    names = [j.name for j in joints]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise DescriptionError(f"{source}: joint {sorted(dup)[0]!r} is defined twice")
    children = [j.child for j in joints]
    twice = {c for c in children if children.count(c) > 1}
    if twice:
        raise DescriptionError(f"{source}: link {sorted(twice)[0]!r} is the child of two joints; a URDF is a "
                               "tree (close loops in the sidecar)")
    if not links:
        raise DescriptionError(f"{source}: no <link>; expected the links and joints of a robot")
    roots = [ln for ln in links if ln not in children]
    if len(roots) != 1:
        raise DescriptionError(f"{source}: expected one root link (a tree), found {len(roots)}"
                               + (f": {', '.join(roots[:5])}" if roots else " (a cycle)"))
    meshes = [m.get("filename", "") for m in robot.iter("mesh")]
    return robot.get("name") or "robot", joints, links, masses, meshes, robot


def _tree_urdf(robot: ET.Element) -> str:
    """The URDF without geometry and with open limits (see the module docstring)."""
    for link in robot.findall("link"):
        for tag in ("visual", "collision"):
            for el in link.findall(tag):
                link.remove(el)
    for tag in ("material", "transmission", "gazebo"):
        for el in robot.findall(tag):
            robot.remove(el)
    for parent in list(robot.iter()):  # elements of other XML namespaces: no engine reads them
        for el in list(parent):
            if isinstance(el.tag, str) and el.tag.startswith("{"):
                parent.remove(el)
    for j in robot.findall("joint"):
        jtype = j.get("type")
        if jtype not in MOVABLE_TYPES:
            continue
        if jtype == "continuous":  # one coordinate in every engine (Pinocchio would use cos, sin)
            j.set("type", "revolute")
        for el in j.findall("limit") + j.findall("safety_controller") + j.findall("dynamics"):
            j.remove(el)
        ET.SubElement(j, "limit", lower=repr(-OPEN_LIMIT), upper=repr(OPEN_LIMIT), effort=repr(OPEN_LIMIT),
                      velocity=repr(OPEN_LIMIT))
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


def _as_gravity(gravity: object) -> np.ndarray:
    try:
        g = np.array(gravity, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise DescriptionError(f"gravity: expected three numbers (m/s^2), got {gravity!r}") from None
    if g.shape != (3,) or not np.all(np.isfinite(g)) or not np.max(np.abs(g)) < 1e6:
        raise DescriptionError(f"gravity: expected three finite numbers of at most 1e6 m/s^2, got {gravity!r}")
    return g


def describe(urdf_text: str, sidecar_text: str | None = None, *, gravity: object = DEFAULT_GRAVITY,
             urdf_path: Path | None = None, sidecar_path: Path | None = None) -> RobotDescription:
    """A :class:`RobotDescription` from the URDF text and the sidecar text (None: a tree robot).

    Raises:
        DescriptionError: naming the file and the key: not XML / YAML, a joint type the engines
            cannot share, an unknown link, frame or motor, lists of different lengths, a loop in
            the tree.
    """
    source = str(urdf_path) if urdf_path is not None else "<urdf>"
    name, joints, links, masses, meshes, robot = _parse_urdf(urdf_text, source)
    movable = [j for j in joints if j.type in MOVABLE_TYPES]
    fixed = [j for j in joints if j.type == "fixed"]
    if not movable:
        raise DescriptionError(f"{source}: no revolute, continuous or prismatic joint; nothing moves")
    children = {j.child for j in joints}
    root = next(ln for ln in links if ln not in children)
    if sidecar_text is None:
        closures: tuple[Closure, ...] = ()
        motors = tuple(j.name for j in movable)
    else:
        sc_source = str(sidecar_path) if sidecar_path is not None else "<sidecar>"
        pairs, kinds, motor_list = read_sidecar(sidecar_text, source=sc_source)
        link_set = set(links)
        for k, (a, b) in enumerate(pairs):
            for frame in (a, b):
                if frame not in link_set:
                    raise DescriptionError(f"{sc_source}: closed_loop[{k}]: frame {frame!r} is not a link of "
                                           f"{source}")
            if a == b:
                raise DescriptionError(f"{sc_source}: closed_loop[{k}]: both frames are {a!r}; expected two "
                                       "different links")
        closures = tuple(Closure(a, b, kind) for (a, b), kind in zip(pairs, kinds))
        by_name = {j.name: j for j in joints}
        for k, m in enumerate(motor_list):
            if m not in by_name:
                raise DescriptionError(f"{sc_source}: name_mot[{k}]: joint {m!r} is not in {source}")
            if by_name[m].type not in MOVABLE_TYPES:
                raise DescriptionError(f"{sc_source}: name_mot[{k}]: joint {m!r} is {by_name[m].type}; "
                                       "expected a revolute, continuous or prismatic joint")
        if len(set(motor_list)) != len(motor_list):
            raise DescriptionError(f"{sc_source}: name_mot lists a joint twice")
        if not motor_list:
            raise DescriptionError(f"{sc_source}: name_mot is empty; expected the actuated joints")
        motors = tuple(motor_list)
    return RobotDescription(name=name, urdf_path=urdf_path, sidecar_path=sidecar_path, joints=tuple(movable),
                            fixed_joints=tuple(fixed), links=tuple(links), root=root, closures=closures,
                            motors=motors, gravity=_as_gravity(gravity), tree_urdf=_tree_urdf(robot),
                            link_masses=masses, meshes=tuple(meshes))


def load_description(urdf: str | Path, closures: str | Path | None = None, *,
                     gravity: object = DEFAULT_GRAVITY) -> RobotDescription:
    """Read ``urdf`` and its sidecar (``closures``, by default the ``.yaml`` beside the URDF if it
    exists; none means a tree robot).

    Raises:
        DescriptionError: as :func:`describe`, and for a file that cannot be read, is not UTF-8,
            is not a regular file or is larger than :data:`MAX_FILE_BYTES`.
    """
    urdf_path = Path(urdf)
    text = _read_text(urdf_path, "URDF")
    sidecar_path: Path | None
    if closures is None:
        sidecar_path = urdf_path.with_suffix(".yaml")
        if not sidecar_path.exists():
            sidecar_path = None
    else:
        sidecar_path = Path(closures)
    sc_text = _read_text(sidecar_path, "closure sidecar (YAML)") if sidecar_path is not None else None
    return describe(text, sc_text, gravity=gravity, urdf_path=urdf_path, sidecar_path=sidecar_path)


__all__ = ["Closure", "DEFAULT_GRAVITY", "DescriptionError", "JointDescription", "MOVABLE_TYPES",
           "RobotDescription", "describe", "load_description"]
