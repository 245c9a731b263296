"""The closure sidecar of the tree URDF (the YAML beside it), read the same way by every engine.

The sidecar follows Gepetto's example-parallel-robots convention: ``closed_loop`` (pairs of frames,
leg side first, that coincide when the robot is assembled), ``type`` (one per pair; ``6d`` = a
weld, the only kind supported) and ``name_mot`` (the actuated joints, in the order of q_a).
"""

from __future__ import annotations

import yaml

from ..errors import ParamsError


def closures_from_yaml(text: str, *, source: str = "<text>") -> tuple[list[tuple[str, str]], list[str]]:
    """(leg-side frame, platform-side frame) pairs and the actuated joint names of a sidecar.

    Raises:
        ParamsError: not YAML, a key missing, or a value of the wrong kind (names ``source``).
    """
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ParamsError(f"{source}: not valid YAML ({(str(exc).splitlines() or ['?'])[0]})") from None
    except RecursionError:
        raise ParamsError(f"{source}: not valid YAML for icaro (nested too deeply)") from None
    if not isinstance(doc, dict) or not {"closed_loop", "type", "name_mot"} <= set(doc):
        raise ParamsError(f"{source}: expected the keys closed_loop, type and name_mot")
    loops, types, motors = doc["closed_loop"], doc["type"], doc["name_mot"]
    if (not isinstance(loops, list) or not isinstance(types, list) or len(loops) != len(types)
            or any(not isinstance(p, list) or len(p) != 2 for p in loops)):
        raise ParamsError(f"{source}: closed_loop must be a list of frame pairs, one type each")
    if any(not isinstance(f, str) for p in loops for f in p):
        raise ParamsError(f"{source}: closed_loop must be a list of pairs of frame names (strings)")
    bad = [t for t in types if not isinstance(t, str) or t.lower() != "6d"]
    if bad:
        shown = bad[0] if isinstance(bad[0], (str, int, float, bool)) or bad[0] is None else type(bad[0]).__name__
        raise ParamsError(f"{source}: only 6d closures are supported, got {shown!r}")
    if not isinstance(motors, list) or any(not isinstance(m, str) for m in motors):
        raise ParamsError(f"{source}: name_mot must be a list of joint names (strings)")
    return [(str(a), str(b)) for a, b in loops], [str(m) for m in motors]


__all__ = ["closures_from_yaml"]
