"""``icaro convert``: the same robot, closures included, in another format.

:func:`convert` reads a robot file (URDF + sidecar, MJCF or SDFormat, :func:`icaro.multibody.formats.read`),
writes it as an MJCF (:func:`~icaro.multibody.formats.mjcf.mjcf_text`: closures as ``connect`` /
``weld`` equalities between sites, motors as ``<motor>`` actuators) or as a URDF with its sidecar
(:func:`~icaro.multibody.formats.urdf_write.write_pair`), reads what it wrote back with the reader of
that format, and compares the two descriptions (:func:`compare`) before anything is written: the
same joints, closures and motors, and the same tree dynamics and closure residuals at random
states. A file that would not read back the same is not written (exit 1 from the command line).

Geometry (meshes, collision shapes) is not written: the written robot is the one every engine
computes with (the description has no geometry).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import NamedTuple, Sequence

import numpy as np

from ...errors import DescriptionError, InputError
from ..description import DEFAULT_GRAVITY, RobotDescription
from ..registry import REFERENCE_ENGINE

TARGETS = ("mjcf", "urdf")

TOLERANCE = 1e-12
"""Relative agreement of the written robot's tree dynamics with the original's (max |Δτ| / max |τ|
over random states, and the closure residuals, max |Δr| / max(1, max |r|)): both are the same
rigid bodies written in another frame convention, so the differences are round-off in the
placements (a rotation through roll-pitch-yaw or a quaternion and back, about 1e-16)."""

SAMPLES = 5


class ConvertError(Exception):
    """The written robot does not read back the same: a gate failed (exit 1, not a bad input)."""


class Comparison(NamedTuple):
    """How the written robot compares with the original (:func:`compare`)."""

    forces: float
    residuals: float
    engine: str


def with_motors(d: RobotDescription, names: Sequence[str], *, flag: str = "--motors") -> RobotDescription:
    """``d`` with its motors replaced by ``names`` (one-dof joints, each once).

    Raises:
        InputError: naming ``flag``: an unknown joint, a joint twice, an empty list.
    """
    import dataclasses

    joints = set(d.joint_names)
    if not names:
        raise InputError(f"{flag}: expected the actuated joints, got none")
    for n in names:
        if n not in joints:
            shown = ", ".join(d.joint_names[:12]) + (" ..." if len(d.joint_names) > 12 else "")
            raise InputError(f"{flag}: {n!r} is not a revolute, continuous or prismatic joint of {d.source} "
                             f"(its joints: {shown})")
    if len(set(names)) != len(names):
        raise InputError(f"{flag}: a joint is named twice")
    kept = tuple(n for n in d.notes if "--motors" not in n)  # the reader's "name the motors" is answered
    return dataclasses.replace(d, motors=tuple(names), notes=kept)


def compare(a: RobotDescription, b: RobotDescription, *, engine: str = REFERENCE_ENGINE, seed: int = 0) -> Comparison:
    """Compare two descriptions of one robot: the same one-dof joints (by name; ``b``'s order may
    differ), the same closure kinds and motors, then at ``SAMPLES`` random states (q, v, a ~ U(-1, 1))
    in ``engine``: the tree's inverse dynamics (relative max |Δτ| / max |τ|) and the closure residuals
    (max |Δr|, the closures in the same order). Raises ConvertError naming what differs."""
    from ..mechanism import tree_model

    if sorted(a.joint_names) != sorted(b.joint_names):
        raise ConvertError(f"the written robot's joints {sorted(set(b.joint_names) ^ set(a.joint_names))} differ")
    if [c.kind for c in a.closures] != [c.kind for c in b.closures]:
        raise ConvertError(f"the written robot's closures {[c.kind for c in b.closures]} are not the original's "
                           f"{[c.kind for c in a.closures]}")
    if tuple(a.motors) != tuple(b.motors):
        raise ConvertError(f"the written robot's motors {list(b.motors)} are not the original's {list(a.motors)}")
    perm = np.array([b.joint_names.index(n) for n in a.joint_names], dtype=int)  # b's index of a's joint k
    ta, tb = tree_model(a, engine), tree_model(b, engine)
    rng = np.random.default_rng(seed)
    forces = residuals = 0.0
    for _ in range(SAMPLES):
        q, v, acc = (rng.uniform(-1.0, 1.0, a.nv) for _ in range(3))
        Q, V, A = np.empty(a.nv), np.empty(a.nv), np.empty(a.nv)
        Q[perm], V[perm], A[perm] = q, v, acc
        tau_a, tau_b = ta.inverse_dynamics(q, v, acc), tb.inverse_dynamics(Q, V, A)[perm]
        forces = max(forces, float(np.max(np.abs(tau_a - tau_b)) / max(float(np.max(np.abs(tau_a))), 1e-300)))
        if a.closures:
            ra, rb = ta.residual(q), tb.residual(Q)
            residuals = max(residuals, float(np.max(np.abs(ra - rb)) / max(1.0, float(np.max(np.abs(ra))))))
    return Comparison(forces, residuals, engine)


def converted_text(d: RobotDescription, to: str) -> tuple[str, str | None]:
    """(robot text, sidecar text or None) of ``d`` in the format ``to`` (:data:`TARGETS`)."""
    if to == "mjcf":
        from .mjcf import mjcf_text

        return mjcf_text(d), None
    from .urdf_write import urdf_pair_text

    return urdf_pair_text(d)


def _read_back(text: str, sidecar: str | None, to: str, d: RobotDescription) -> RobotDescription:
    try:
        if to == "mjcf":
            from .mjcf import read_mjcf

            return read_mjcf(text, None, gravity=d.gravity)
        from .urdf import read_urdf

        return read_urdf(text, sidecar, gravity=d.gravity)
    except DescriptionError as exc:
        body = re.search(r"mjMINVAL Element name '([^']+)'", str(exc))
        if body:  # MuJoCo's one refusal an exact MJCF of a CAD robot meets
            raise DescriptionError(f"{d.source}: cannot be written as MJCF: MuJoCo refuses the moving body "
                                   f"{body.group(1)!r}, which has no mass and no massive body below it; give it a "
                                   "mass in the source file") from None
        raise DescriptionError(f"{d.source}: cannot be written as {to.upper()}: {exc}") from None


class Converted(NamedTuple):
    files: tuple[Path, ...]
    comparison: Comparison
    notes: tuple[str, ...]


def convert(robot: str | Path, to: str, out: str | Path, *, closures: str | Path | None = None,
            motors: Sequence[str] | None = None, gravity: object = DEFAULT_GRAVITY) -> Converted:
    """Write ``robot`` in the format ``to`` at ``out`` (module docstring).

    Raises:
        InputError / DescriptionError: bad input (named), before anything is written.
        OutputError: ``out`` cannot be written or holds a file icaro did not write.
        ConvertError: the written robot would not read back the same.
    """
    from ..._output import check_output_file, write_output_file
    from .. import description as _description
    from .mjcf import MJCF_SIGNATURE
    from .urdf_write import PAIR_URDF_SIGNATURE, PAIR_YAML_SIGNATURE, write_pair

    if to not in TARGETS:
        raise InputError(f"--to: expected one of {', '.join(TARGETS)}, got {to!r}")
    suffix = ".xml" if to == "mjcf" else ".urdf"
    if Path(out).suffix != suffix:
        raise InputError(f"OUT {out}: expected a {suffix} path for --to {to}")
    if to == "mjcf":
        check_output_file(out, signature=MJCF_SIGNATURE, flag="OUT", suffix=suffix)
    else:
        check_output_file(out, signature=PAIR_URDF_SIGNATURE, flag="OUT", suffix=suffix)
        check_output_file(Path(out).with_suffix(".yaml"), signature=PAIR_YAML_SIGNATURE, flag="OUT (its sidecar)")
    d = _description.load_description(robot, closures, gravity=gravity)
    if motors is not None:
        d = with_motors(d, motors)
    if d.closures and not d.motors:
        raise InputError(f"{d.source}: the file names no motors; name them with --motors")
    text, sidecar = converted_text(d, to)
    back = _read_back(text, sidecar, to, d)
    comparison = compare(d, back)
    if comparison.forces > TOLERANCE or comparison.residuals > TOLERANCE:
        raise ConvertError(f"{d.source}: the {to.upper()} written differs from the original: tree forces "
                           f"{comparison.forces:.2g}, closure residuals {comparison.residuals:.2g} (relative; "
                           f"gate {TOLERANCE:g}); nothing written")
    if to == "mjcf":
        files: tuple[Path, ...] = (write_output_file(out, text, signature=MJCF_SIGNATURE, flag="OUT"),)
    else:
        pair = write_pair(text, sidecar or "", out, urdf_signature=PAIR_URDF_SIGNATURE,  # the bytes read back
                          yaml_signature=PAIR_YAML_SIGNATURE, flag="OUT")
        files = (pair.urdf, pair.yaml)
    notes = list(d.notes)
    if d.meshes:
        notes.append(f"{len(d.meshes)} mesh reference(s) not written: the written robot has no geometry")
    return Converted(files, comparison, tuple(notes))


__all__ = ["Comparison", "ConvertError", "Converted", "SAMPLES", "TARGETS", "TOLERANCE", "compare", "convert",
           "converted_text", "with_motors"]
