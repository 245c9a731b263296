"""The loop-closure sidecar of a tree URDF (the YAML beside it), read the same way everywhere.

The sidecar follows Gepetto's example-parallel-robots convention: ``closed_loop`` (pairs of frames
that coincide when the robot is assembled), ``type`` (one per pair: ``6d`` = a weld, ``3d`` = a
point contact; case-insensitive) and ``name_mot`` (the actuated joints, in the order of the motor
coordinates). Lists may be inline or in block form, names quoted or not.

Two optional keys, as the convention's own loader (example-parallel-robots' ``completeRobotLoader``,
which builds the Pinocchio model the toolbox-parallel-robots functions take) reads them:
``joint_name`` (joints of the URDF) and ``joint_type`` (one per name) replace a URDF joint by
another before the closures are made:

- ``SPHERICAL``: a ball joint (3 rotations) at the joint frame, whatever the joint's type and axis
  (the loader's ``JointModelSpherical``);
- ``CARDAN``: a universal joint, a rotation about the joint frame's x then about the new frame's y
  (the loader adds ``<name>_X`` and ``<name>_Y``);
- ``FIXED``: the joint locked at 0 (the loader's ``buildReducedModel`` at the neutral configuration).

Each changes the dynamics (coordinates added or removed), so each is applied
(:func:`icaro.multibody.formats.urdf.apply_joint_types`); any other value, and any other key, is
refused by name: a sidecar is never half read.
"""

from __future__ import annotations

from dataclasses import dataclass

import yaml

from .._arrays import shown
from ..errors import DescriptionError
from .description import CLOSURE_KINDS


JOINT_TYPES = ("SPHERICAL", "CARDAN", "FIXED")
"""The ``joint_type`` values the convention's loader applies (module docstring)."""

KEYS = ("closed_loop", "type", "name_mot", "joint_name", "joint_type")
"""Every key of the convention; another is refused."""


@dataclass(frozen=True)
class Sidecar:
    """A sidecar as read: frame ``pairs``, their ``kinds`` (``6d``/``3d``), the ``motors`` and the
    ``joint_types`` (joint name -> ``SPHERICAL``/``CARDAN``/``FIXED``, in the file's order)."""

    pairs: tuple[tuple[str, str], ...]
    kinds: tuple[str, ...]
    motors: tuple[str, ...]
    joint_types: tuple[tuple[str, str], ...] = ()


def _names(value: object) -> bool:
    return isinstance(value, (str, int, float)) and not isinstance(value, bool) and str(value) != ""


def read_sidecar(text: str, *, source: str = "<text>") -> tuple[list[tuple[str, str]], list[str], list[str]]:
    """(frame pairs, kinds ``6d``/``3d``, actuated joint names) of a sidecar (:func:`read_sidecar_file`)
    that changes no joint (``joint_name``/``joint_type`` are applied by the URDF reader only).

    Raises:
        DescriptionError: as :func:`read_sidecar_file`, or a sidecar with ``joint_name`` entries.
    """
    sc = read_sidecar_file(text, source=source)
    if sc.joint_types:  # a reader taking only these three lists would drop them: refused, never ignored
        raise DescriptionError(f"{source}: joint_name/joint_type change the joints of a URDF's tree; expected "
                               "none beside this robot file (they are read with a URDF only)")
    return [tuple(p) for p in sc.pairs], list(sc.kinds), list(sc.motors)  # type: ignore[misc]


def read_sidecar_file(text: str, *, source: str = "<text>") -> Sidecar:
    """The whole sidecar (:class:`Sidecar`), every key checked.

    Raises:
        DescriptionError: not YAML, a key missing or unknown, lists of different lengths, a pair
            that is not two names, an unknown kind or joint type (names ``source`` and the key).
    """
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise DescriptionError(f"{source}: not valid YAML ({(str(exc).splitlines() or ['?'])[0]})") from None
    except RecursionError:
        raise DescriptionError(f"{source}: nested too deeply to be a closure sidecar") from None
    except ValueError as exc:  # an integer of more than 4300 digits (int's own limit)
        raise DescriptionError(f"{source}: not valid YAML for icaro ({str(exc).split(';')[0]})") from None
    if not isinstance(doc, dict):
        raise DescriptionError(f"{source}: expected a mapping with the keys closed_loop, type and name_mot")
    missing = [k for k in ("closed_loop", "type", "name_mot") if k not in doc]
    if missing:
        raise DescriptionError(f"{source}: key {missing[0]!r} is missing; expected closed_loop, type and name_mot")
    loops, types, motors = doc["closed_loop"] or [], doc["type"] or [], doc["name_mot"]
    if not isinstance(loops, list):
        raise DescriptionError(f"{source}: closed_loop: expected a list of frame pairs")
    if not isinstance(types, list):
        raise DescriptionError(f"{source}: type: expected a list, one of 6d or 3d per closure")
    if len(loops) != len(types):
        raise DescriptionError(f"{source}: closed_loop has {len(loops)} pairs and type {len(types)} entries; "
                               "expected one type per pair")
    for k, p in enumerate(loops):
        if not isinstance(p, list) or len(p) != 2 or not all(_names(x) for x in p):
            raise DescriptionError(f"{source}: closed_loop[{k}]: expected a pair of frame names, got {shown(p)}")
    kinds = []
    for k, t in enumerate(types):
        kind = str(t).lower() if isinstance(t, str) else None
        if kind not in CLOSURE_KINDS:
            raise DescriptionError(f"{source}: type[{k}]: expected 6d or 3d, got {shown(t)}")
        kinds.append(kind)
    if not isinstance(motors, list) or not all(_names(m) for m in motors):
        raise DescriptionError(f"{source}: name_mot: expected a list of joint names")
    unknown = [str(k) for k in doc if k not in KEYS]
    if unknown:
        raise DescriptionError(f"{source}: key {shown(unknown[0])} is not read by icaro; expected only "
                               f"{', '.join(KEYS)} (remove it, or say what it means in an issue)")
    names, jtypes = doc.get("joint_name") or [], doc.get("joint_type") or []
    if not isinstance(names, list) or not all(_names(n) for n in names):
        raise DescriptionError(f"{source}: joint_name: expected a list of joint names")
    if not isinstance(jtypes, list):
        raise DescriptionError(f"{source}: joint_type: expected a list, one of {', '.join(JOINT_TYPES)} per joint_name")
    if len(names) != len(jtypes):
        raise DescriptionError(f"{source}: joint_name has {len(names)} entries and joint_type {len(jtypes)}; "
                               "expected one joint_type per joint_name")
    changes = []
    for k, (n, t) in enumerate(zip(names, jtypes)):
        kind = str(t).upper() if isinstance(t, str) else None
        if kind not in JOINT_TYPES:
            raise DescriptionError(f"{source}: joint_type[{k}] ({shown(n)}): {shown(t)} is not supported; expected "
                                   f"one of {', '.join(JOINT_TYPES)}")
        changes.append((str(n), kind))
    twice = sorted({n for n, _ in changes if [m for m, _ in changes].count(n) > 1})
    if twice:
        raise DescriptionError(f"{source}: joint_name lists {twice[0]!r} twice")
    return Sidecar(tuple((str(a), str(b)) for a, b in loops), tuple(kinds), tuple(str(m) for m in motors),
                   tuple(changes))  # type: ignore[arg-type]


__all__ = ["CLOSURE_KINDS", "JOINT_TYPES", "KEYS", "Sidecar", "read_sidecar", "read_sidecar_file"]
