"""The loop-closure sidecar of a tree URDF (the YAML beside it), read the same way everywhere.

The sidecar follows Gepetto's example-parallel-robots convention: ``closed_loop`` (pairs of frames
that coincide when the robot is assembled), ``type`` (one per pair: ``6d`` = a weld, ``3d`` = a
point contact; case-insensitive) and ``name_mot`` (the actuated joints, in the order of the motor
coordinates). Lists may be inline or in block form, names quoted or not.
"""

from __future__ import annotations


import yaml

from .._arrays import shown
from ..errors import DescriptionError, ParamsError

CLOSURE_KINDS = ("6d", "3d")


def _names(value: object) -> bool:
    return isinstance(value, (str, int, float)) and not isinstance(value, bool) and str(value) != ""


def read_sidecar(text: str, *, source: str = "<text>") -> tuple[list[tuple[str, str]], list[str], list[str]]:
    """(frame pairs, kinds ``6d``/``3d``, actuated joint names) of a sidecar.

    Raises:
        DescriptionError: not YAML, a key missing, lists of different lengths, a pair that is not
            two names, an unknown kind (names ``source`` and the key).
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
    return [(str(a), str(b)) for a, b in loops], kinds, [str(m) for m in motors]


def closures_from_yaml(text: str, *, source: str = "<text>") -> tuple[list[tuple[str, str]], list[str]]:
    """(leg-side frame, platform-side frame) pairs and the actuated joint names of I.Ca.Ro.'s
    sidecar, which closes its loops by welds only.

    Raises:
        ParamsError: as :func:`read_sidecar`, or a closure that is not a weld.
    """
    try:
        pairs, kinds, motors = read_sidecar(text, source=source)
    except DescriptionError as exc:
        raise ParamsError(str(exc)) from None
    bad = [t for t in kinds if t != "6d"]
    if bad:
        raise ParamsError(f"{source}: only 6d closures are supported, got {bad[0]!r}")
    return pairs, motors


__all__ = ["CLOSURE_KINDS", "closures_from_yaml", "read_sidecar"]
