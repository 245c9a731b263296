"""URDF out: the one writer of the tree every engine loads (:func:`tree_urdf`), a description
written as a URDF with its closure sidecar (:func:`urdf_pair_text`, ``icaro convert``), and the
writer of any URDF + sidecar pair that replaces only files icaro wrote (:func:`write_pair`).

:func:`tree_urdf` writes a description's tree: links with their inertias and nothing else (dynamics
needs no geometry, and CAD exports name meshes, ``package://``, that rarely resolve), joints with
their placements and axes and open limits (:data:`~icaro.multibody.description.OPEN_LIMIT`;
``continuous`` written as ``revolute``, one coordinate in every engine), and each site as a massless
link on a fixed joint to its link.
"""

from __future__ import annotations

import contextlib
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from ..._output import check_output_file, make_parents, remove_created, write_output_file
from ...errors import DescriptionError
from ..description import OPEN_LIMIT, Link, Placement, RobotDescription
from ._text import num, vec
from .urdf import INERTIA_KEYS

def _origin_element(parent: ET.Element, p: Placement) -> None:
    ET.SubElement(parent, "origin", xyz=vec(p.xyz), rpy=vec(p.rpy))


def _link_element(robot: ET.Element, link: Link) -> None:
    el = ET.SubElement(robot, "link", name=link.name)
    if link.inertial is not None:
        i = link.inertial
        inertial = ET.SubElement(el, "inertial")
        _origin_element(inertial, i.origin)
        ET.SubElement(inertial, "mass", value=num(i.mass))
        ET.SubElement(inertial, "inertia", **{k: num(v) for k, v in zip(INERTIA_KEYS, i.inertia)})


def tree_urdf(d: RobotDescription) -> str:
    """The URDF every engine loads (module docstring): the tree of ``d`` in its file order, no
    geometry, open limits, each site a massless link fixed to its link."""
    robot = ET.Element("robot", name=d.name)
    for name in d.links:
        _link_element(robot, d.bodies[name])
    every = d.joints + d.fixed_joints
    order = {n: k for k, n in enumerate(d.joint_order or [j.name for j in every])}
    for j in sorted(every, key=lambda j: order.get(j.name, len(order))):
        el = ET.SubElement(robot, "joint", name=j.name, type="revolute" if j.type == "continuous" else j.type)
        _origin_element(el, j.origin)
        ET.SubElement(el, "parent", link=j.parent)
        ET.SubElement(el, "child", link=j.child)
        if j.type != "fixed":
            ET.SubElement(el, "axis", xyz=vec(j.axis))
            ET.SubElement(el, "limit", lower=repr(-OPEN_LIMIT), upper=repr(OPEN_LIMIT), effort=repr(OPEN_LIMIT),
                          velocity=repr(OPEN_LIMIT))
    taken = set(d.links)
    for s in d.sites:
        if s.name in taken:
            raise DescriptionError(f"{d.source}: site {s.name!r} has the name of a link or another site; "
                                   "expected a name of its own")
        taken.add(s.name)
        ET.SubElement(robot, "link", name=s.name)
        el = ET.SubElement(robot, "joint", name=f"{s.name}__site", type="fixed")
        _origin_element(el, s.placement)
        ET.SubElement(el, "parent", link=s.link)
        ET.SubElement(el, "child", link=s.name)
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


# -- the URDF + sidecar pair of a description (icaro convert) ---------------------------------

PAIR_URDF_SIGNATURE = "URDF written by icaro convert"
"""The opening comment of a URDF ``icaro convert`` writes (an existing file is replaced only when it has it)."""

PAIR_YAML_SIGNATURE = "Loop closures of the URDF beside this file, written by icaro convert"
"""The opening comment of the sidecar written beside it."""


def urdf_pair_text(d: RobotDescription) -> tuple[str, str]:
    """(URDF, sidecar) texts of ``d``: the tree as :func:`tree_urdf` writes it (inertias, no geometry,
    each site a massless link on a fixed joint ``<site>__site``) with the joints' own types and limits
    put back (a revolute joint without limits written ``continuous``, a prismatic one with a
    ``<limit>`` that has no bounds), and the sidecar of its closures between those links, motors
    ``d.motors``."""
    robot = ET.fromstring(tree_urdf(d))
    by_name = {j.name: j for j in d.joints}
    for el in robot.findall("joint"):
        j = by_name.get(el.get("name", ""))
        if j is None:
            continue
        lim = el.find("limit")
        if j.type in ("revolute", "continuous") and not j.has_limits:
            el.set("type", "continuous")
            if lim is not None:
                el.remove(lim)
            continue
        el.set("type", j.type)
        assert lim is not None
        for key in ("lower", "upper"):
            value = getattr(j, key)
            if value is None:
                del lim.attrib[key]
            else:
                lim.set(key, num(value))
        lim.set("effort", "0.0")
        lim.set("velocity", "0.0")
    ET.indent(robot)
    said = f" from {d.source}".replace("--", "- -")
    urdf = (f'<?xml version="1.0"?>\n<!-- {PAIR_URDF_SIGNATURE}{said}; its loop closures are in the .yaml beside '
            f'it -->\n{ET.tostring(robot, encoding="unicode")}\n')
    pairs = ", ".join(f"[{_quoted(a)}, {_quoted(b)}]" for a, b in ((c.frame_a, c.frame_b) for c in d.closures))
    yaml = (f"# {PAIR_YAML_SIGNATURE} (Gepetto convention){said}.\n"
            f"closed_loop: [{pairs}]\n"
            f"type: [{', '.join(_quoted(c.kind) for c in d.closures)}]\n"
            f"name_mot: [{', '.join(_quoted(m) for m in d.motors)}]\n")
    return urdf, yaml


def _quoted(name: str) -> str:
    return "'" + name.replace("'", "''") + "'"  # YAML's single-quoted scalar


def sidecar_path(urdf_path: str | Path) -> Path:
    """The YAML sidecar beside a URDF: same stem, ``.yaml``."""
    return Path(urdf_path).with_suffix(".yaml")


@dataclass(frozen=True)
class WrittenFiles:
    """Paths written by :func:`write_pair`."""

    urdf: Path
    yaml: Path


def write_pair(urdf: str, yaml: str, out: str | Path, *, urdf_signature: str, yaml_signature: str,
               flag: str = "--out") -> WrittenFiles:
    """Write the URDF text ``urdf`` to ``out`` (a ``.urdf`` path) and the sidecar text ``yaml`` beside it.

    Both paths are checked before either is written: an existing file is replaced only when icaro
    wrote it (its opening comment, ``urdf_signature`` / ``yaml_signature``). Each file is replaced
    atomically, the sidecar first: a run stopped between the two leaves the previous URDF with the
    new sidecar, never a new URDF without its closures (which would load as a bare tree); a sidecar
    this call created is removed again when the URDF cannot be written, and so are the folders it
    made for them (if still empty).

    Raises:
        OutputError: ``out`` does not end in .urdf, is a folder, or one of the two files exists and
            was not written by icaro, or cannot be written.
    """
    target = check_output_file(out, signature=urdf_signature, flag=flag, suffix=".urdf")
    side = sidecar_path(target)
    side_flag = f"{flag} (its sidecar {side.name})"
    check_output_file(side, signature=yaml_signature, flag=side_flag)
    new_side = not side.exists()
    created = make_parents(target.parent, flag, os.fspath(out))  # here, for both: removed again on failure
    written = None  # the new sidecar (where it went, through a link if its name is one) and its inode
    try:
        side_path = write_output_file(side, yaml, signature=yaml_signature, flag=side_flag)
        written = (side_path, os.lstat(side_path)) if new_side else None
        write_output_file(target, urdf, signature=urdf_signature, flag=flag)
    except BaseException:
        with contextlib.suppress(OSError):
            if written is not None and os.path.samestat(os.lstat(written[0]), written[1]):
                written[0].unlink()  # still the file this call wrote
        remove_created(created)  # only while empty, so nothing else is ever removed
        raise
    return WrittenFiles(target, side)


__all__ = ["PAIR_URDF_SIGNATURE", "PAIR_YAML_SIGNATURE", "WrittenFiles", "sidecar_path", "tree_urdf", "urdf_pair_text",
           "write_pair"]
