"""A closed-chain robot ready for dynamics: its description, an assembled home and its structure.

:func:`load_mechanism` reads the URDF and sidecar (:mod:`.description`), assembles the robot with
the reference engine's model of the tree (:func:`.closed_chain.assemble`, from the configuration
the user gives or else from the middle of the joint limits, where the URDF gives them, and 0
elsewhere; the assembly never leaves the limits, so a home outside them is never returned), and
analyses the constraint Jacobian there (:func:`.closed_chain.analyse`): rank, redundant rows,
mobility, the independent coordinates (the motors, then the idle joints) and the condition number.
Every engine then closes samples with its own primitives from this home (:func:`tree_model`).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np

from ..errors import ClosureError, DescriptionError
from . import REFERENCE_ENGINE, engine as _engine_package
from .closed_chain import ASSEMBLY_TOLERANCE, SINGULAR_CONDITION, Structure, analyse, assemble
from .description import DEFAULT_GRAVITY, RobotDescription, load_description
from .tree import TreeModel

LIMIT_SLACK = 1e-9
"""rad or m: rounding room on the joint limits when a configuration is checked against them."""


@dataclass(frozen=True, eq=False)
class Mechanism:
    """A robot loaded, assembled and analysed (see the module docstring).

    Attributes:
        description: the files' content.
        home: the assembled home configuration, joint order, shape (nv,).
        home_residual: max |r| there (m, rad).
        structure: rank, rows, coordinates, idle joints, condition number at home.
        reference: the engine that assembled home.
    """

    description: RobotDescription
    home: np.ndarray
    home_residual: float
    structure: Structure
    reference: str

    @property
    def name(self) -> str:
        return self.description.name

    @property
    def nv(self) -> int:
        return self.description.nv

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self.description.joint_names

    @property
    def motor_names(self) -> tuple[str, ...]:
        return self.description.motors

    @property
    def idle_names(self) -> tuple[str, ...]:
        return tuple(self.joint_names[i] for i in self.structure.idle)

    @property
    def coordinate_names(self) -> tuple[str, ...]:
        """The independent coordinates, motors first then the idle joints."""
        return tuple(self.joint_names[i] for i in self.structure.coordinates)

    @property
    def mobility(self) -> int:
        return self.structure.mobility

    @property
    def redundant_rows(self) -> int:
        return self.structure.rows - self.structure.rank

    def limits(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of every joint, NaN where the URDF gives none."""
        return _limits(self.description)

    def half_spans(self, joints: np.ndarray) -> np.ndarray:
        """(upper − lower) / 2 of the joints at indices ``joints`` (rad or m), 1 where the URDF gives a
        joint no limits: the scale the motions and studies take about home."""
        lo, hi = self.limits()
        half = 0.5 * (hi[joints] - lo[joints])
        return np.where(np.isnan(half), 1.0, half)

    def coordinate_motion(self, q_m: np.ndarray, qd_m: np.ndarray,
                          qdd_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_c, q̇_c, q̈_c), each (N, mobility): the motors' motion (N, motors each) completed by the
        idle coordinates held at home."""
        q_m = np.atleast_2d(np.asarray(q_m, dtype=float))
        n, n_m = q_m.shape[0], len(self.structure.motors)
        q_c = np.tile(self.home[self.structure.coordinates], (n, 1))
        qd_c, qdd_c = np.zeros_like(q_c), np.zeros_like(q_c)
        q_c[:, :n_m], qd_c[:, :n_m], qdd_c[:, :n_m] = q_m, qd_m, qdd_m
        return q_c, qd_c, qdd_c


def _limits(d: RobotDescription) -> tuple[np.ndarray, np.ndarray]:
    lo = np.array([np.nan if j.lower is None else j.lower for j in d.joints])
    hi = np.array([np.nan if j.upper is None else j.upper for j in d.joints])
    return lo, hi


def tree_model(description: RobotDescription | Mechanism, engine: str = REFERENCE_ENGINE) -> TreeModel:
    """Engine ``engine``'s model of the tree (``icaro.multibody.<engine>.mechanism.load_tree``).

    Raises:
        EngineError: an unknown or missing engine (the message names the pip extra).
    """
    d = description.description if isinstance(description, Mechanism) else description
    package = _engine_package(engine)
    module = importlib.import_module(f"{package.__name__}.mechanism")
    return module.load_tree(d)


def _indices(d: RobotDescription, names: object, what: str) -> np.ndarray:
    if isinstance(names, str):
        names = [n for n in names.split(",") if n]
    out = []
    for n in names:  # type: ignore[union-attr]
        if n not in d.joint_names:
            raise DescriptionError(f"{what}: joint {n!r} is not a one-dof joint of {d.source}")
        out.append(d.joint_names.index(n))
    return np.array(out, dtype=int)


def start_configuration(d: RobotDescription, home: Mapping[str, float] | np.ndarray | None = None) -> np.ndarray:
    """Where assembly starts: the middle of each joint's limits (0 without limits, 0 moved inside a
    limit given on one side only), with the joints
    named in ``home`` (a mapping name -> value, or a full vector in joint order) set as given.

    Raises:
        DescriptionError: an unknown joint name, a vector of the wrong length or a non-finite value.
    """
    lo, hi = _limits(d)
    # both limits: their middle; one (a <limit> with lower or upper only): 0 moved inside it; none: 0
    one_sided = np.clip(0.0, np.nan_to_num(lo, nan=-np.inf), np.nan_to_num(hi, nan=np.inf))
    q = np.where(np.isnan(lo) | np.isnan(hi), one_sided, 0.5 * (lo + hi))
    if home is None:
        return q
    if isinstance(home, Mapping):
        for name, value in home.items():
            (k,) = _indices(d, [name], "home")
            try:
                q[k] = float(value)
            except (TypeError, ValueError):
                raise DescriptionError(f"home: joint {name!r}: expected a number (rad or m), "
                                       f"got {value!r:.60}") from None
    else:
        try:
            h = np.asarray(home, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise DescriptionError(f"home: expected {d.nv} joint positions (numbers, rad or m)") from None
        if h.shape != (d.nv,):
            raise DescriptionError(f"home: expected {d.nv} joint positions ({', '.join(d.joint_names[:4])}...), "
                                   f"got {h.size}")
        q = h.copy()
    if not np.all(np.isfinite(q)):
        raise DescriptionError("home: expected finite joint positions")
    return q


def outside_limits(d: RobotDescription, q: np.ndarray) -> list[str]:
    """The joints of configuration q outside their limits (by more than :data:`LIMIT_SLACK`), as text."""
    lo, hi = _limits(d)
    bad = []
    for k, j in enumerate(d.joints):
        if (not np.isnan(lo[k]) and q[k] < lo[k] - LIMIT_SLACK) or (not np.isnan(hi[k]) and q[k] > hi[k] + LIMIT_SLACK):
            bad.append(f"{j.name} = {q[k]:.6g} outside [{lo[k]:.6g}, {hi[k]:.6g}]")
    return bad


def build_mechanism(description: RobotDescription, *, home: Mapping[str, float] | np.ndarray | None = None,
                    idle: object = None, engine: str = REFERENCE_ENGINE) -> Mechanism:
    """Assemble and analyse ``description`` (module docstring) with engine ``engine``'s tree.

    Raises:
        ClosureError: the closures cannot be assembled (the residual reached is named), or home is
            singular (the condition number is named), or the motors are not independent.
        DescriptionError: a bad ``home`` or ``idle``.
    """
    d = description
    tree = tree_model(d, engine)
    q0 = start_configuration(d, home)
    lo, hi = _limits(d)
    start = "the given home" if home is not None else "the middle of the joint limits"
    if d.closures:
        r0, J0 = tree.closure(np.clip(q0, np.nan_to_num(lo, nan=-np.inf), np.nan_to_num(hi, nan=np.inf)))
        if not (np.all(np.isfinite(r0)) and np.all(np.isfinite(J0))):
            raise ClosureError(f"{d.source}: {engine} returned a non-finite closure residual or Jacobian at "
                               f"{start} (NaN or inf); nothing to assemble from")
        q, err = assemble(tree, q0, lower=lo, upper=hi)
        if not err < ASSEMBLY_TOLERANCE:
            raise ClosureError(f"{d.source}: the closures cannot be assembled from {start} within the joint limits: "
                               f"residual {err:.3g} reached (tolerance {ASSEMBLY_TOLERANCE:g}); give a start "
                               "closer to an assembled configuration (--home)")
    else:
        q, err = q0, 0.0
    bad = outside_limits(d, q)
    if bad:
        raise ClosureError(f"{d.source}: home is outside the joint limits ({bad[0]})")
    _, J = tree.closure(q)
    idle_idx = None if idle is None else _indices(d, idle, "idle")
    if idle_idx is not None and set(idle_idx.tolist()) & set(d.motor_indices.tolist()):
        raise DescriptionError("idle: a motor cannot be an idle coordinate")
    structure = analyse(J, d.motor_indices, nv=d.nv, idle=idle_idx)
    if not structure.condition <= SINGULAR_CONDITION:
        raise ClosureError(f"{d.source}: home is singular (condition number of the closure {structure.condition:.3g} "
                           f"> {SINGULAR_CONDITION:.3g}); give another home (--home)")
    return Mechanism(d, q, err, structure, engine)


def load_mechanism(urdf: str | Path, closures: str | Path | None = None, *, gravity: object = DEFAULT_GRAVITY,
                   home: Mapping[str, float] | np.ndarray | None = None, idle: object = None,
                   engine: str = REFERENCE_ENGINE) -> Mechanism:
    """Read, assemble and analyse a robot: :func:`.description.load_description` then
    :func:`build_mechanism` (the sidecar defaults to the ``.yaml`` beside the URDF; none: a tree robot).
    """
    return build_mechanism(load_description(urdf, closures, gravity=gravity), home=home, idle=idle, engine=engine)


__all__ = ["LIMIT_SLACK", "Mechanism", "build_mechanism", "load_mechanism", "outside_limits", "start_configuration",
           "tree_model"]
