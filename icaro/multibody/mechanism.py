"""A closed-chain robot ready for dynamics: its description, an assembled home and its structure.

:func:`load_mechanism` reads the URDF and sidecar (:mod:`.description`), assembles the robot with
the reference engine's model of the tree (:func:`.closed_chain.assemble`, from the configuration
the user gives or else from the middle of the joint limits, where the URDF gives them, and 0
elsewhere, then, where that start does not assemble, from q = 0 and seeded starts within the limits:
:func:`assemble_within_limits`; the assembly never leaves the limits, so a home outside them is never
returned), and
analyses the constraint Jacobian there (:func:`.closed_chain.analyse`): rank, redundant rows,
mobility, the independent coordinates (the motors, then the idle joints) and the condition number.
Every engine then closes samples with its own primitives from this home (:func:`tree_model`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np

from ..errors import ClosureError, DescriptionError
from . import REFERENCE_ENGINE, adapter
from .closed_chain import ASSEMBLY_TOLERANCE, SINGULAR_CONDITION, Structure, analyse, assemble, close
from .closed_chain.assembly import RESTARTS, _max_abs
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
    def massless_bodies(self) -> tuple[str, ...]:
        """The child links of the one-dof joints whose rigid body (the link and every link fixed to it)
        has no mass in the URDF: the massless moving bodies CAD exports have (the links between the
        revolutes of a spherical or universal joint, a cup carrying a closure frame), joint order."""
        d = self.description
        fixed: dict[str, list[str]] = {}
        for j in d.fixed_joints:
            fixed.setdefault(j.parent, []).append(j.child)

        def mass(link: str) -> float:
            return d.link_masses.get(link, 0.0) + sum(mass(c) for c in fixed.get(link, []))

        return tuple(j.child for j in d.joints if mass(j.child) == 0.0)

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
    """Engine ``engine``'s model of the tree (``icaro.multibody.<engine>.tree.load_tree``): a new
    evaluator each call, on the engine's cached compiled model (:mod:`.tree`: one per thread).

    Raises:
        EngineError: an unknown or missing engine (the message names the pip extra).
    """
    d = description.description if isinstance(description, Mechanism) else description
    return adapter(engine).load_tree(d)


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


SEEDED_STARTS = 16
"""Starts drawn (seeded) within the joint limits when neither the middle of the limits nor q = 0 assembles."""
KEPT_ASSEMBLIES = 4
"""Assembled configurations collected from those starts before the one deepest inside the limits is kept."""


def limit_margin(lo: np.ndarray, hi: np.ndarray, q: np.ndarray) -> float:
    """How deep q is inside the limits: min over the joints with both limits of
    min(q − lower, upper − q) / (upper − lower) (0 on a limit, 0.5 in the middle; 0.5 with no limits)."""
    span = hi - lo
    both = np.isfinite(span) & (span > 0)
    if not both.any():
        return 0.5
    return float(np.min(np.minimum(q[both] - lo[both], hi[both] - q[both]) / span[both]))


def assemble_within_limits(tree: TreeModel, q0: np.ndarray, lower: np.ndarray, upper: np.ndarray, *,
                           seeded: bool = True, motors: np.ndarray | None = None) -> tuple[np.ndarray, float, str]:
    """(q, max |r|, what was tried beyond q0, in words): an assembled configuration within the joint
    limits (NaN: none), from q0 first.

    :func:`.closed_chain.assemble` runs from q0 (with its own restarts about q0 when not ``seeded``:
    a start the user gave). With ``seeded`` (q0 is the middle of the limits, which CAD files do not
    make assembled) and q0 failing, it runs again from q = 0 moved inside the limits (the pose CAD
    tools export, often close to assembled), then from :data:`SEEDED_STARTS` starts drawn uniformly
    within the limits (±π about q0 on a side without one; numpy's generator seeded with 0), until
    :data:`KEPT_ASSEMBLIES` assemble away from a singularity (:func:`_regular`); of those, the one deepest inside the limits
    (:func:`limit_margin`), then moved inside the limits along its coordinates (``motors`` first;
    :func:`_centred`), is returned: a home on a limit leaves no room for a motion about it.
    Deterministic. When none assembles, the best residual reached is returned.
    """
    lo = np.where(np.isnan(lower), -np.inf, lower)
    hi = np.where(np.isnan(upper), np.inf, upper)
    q, err = assemble(tree, q0, lower=lower, upper=upper, restarts=0 if seeded else RESTARTS)
    if err < ASSEMBLY_TOLERANCE or not seeded:
        return q, err, ""
    motors = np.zeros(0, dtype=int) if motors is None else np.asarray(motors, dtype=int)
    rng = np.random.default_rng(0)
    low = np.where(np.isfinite(lo), lo, q0 - np.pi)
    high = np.where(np.isfinite(hi), hi, q0 + np.pi)
    starts = [np.clip(np.zeros_like(q0), lo, hi)] + [rng.uniform(low, high) for _ in range(SEEDED_STARTS)]
    best_q, best_err, found = q, err, []
    for start in starts:
        q, err = assemble(tree, start, lower=lower, upper=upper, restarts=0)
        if err < ASSEMBLY_TOLERANCE and _regular(tree, q, motors):
            found.append(q)
            if len(found) >= KEPT_ASSEMBLIES:
                break
        elif err < best_err:
            best_q, best_err = q, err
    tried = f", from q = 0 and from {SEEDED_STARTS} seeded starts within the limits"
    if not found:
        return best_q, best_err, tried
    q = _centred(tree, max(found, key=lambda x: limit_margin(lo, hi, x)), lo, hi, motors)
    return q, _max_abs(tree.residual(q)), tried + ", then moved inside them"


def _regular(tree: TreeModel, q: np.ndarray, motors: np.ndarray) -> bool:
    """Whether the motors are independent coordinates at the assembled q and the closure's condition
    number there is within :data:`.closed_chain.SINGULAR_CONDITION` (a start far from the working
    configuration can close onto a collapsed, singular one: I.Ca.Ro. from q = 0)."""
    try:
        return analyse(tree.closure(q)[1], motors, nv=len(q)).condition <= SINGULAR_CONDITION
    except ClosureError:
        return False


CENTRING_STEPS = 40
"""Steps of the path along which :func:`_centred` moves an assembly toward the middle of the limits."""


def _centred(tree: TreeModel, q: np.ndarray, lo: np.ndarray, hi: np.ndarray, motors: np.ndarray) -> np.ndarray:
    """The assembled configuration deepest inside the limits (:func:`limit_margin`) along the straight
    path of the independent coordinates (the motors, then the idle joints of :func:`.closed_chain.analyse`
    at q) from q toward the middle of their limits, the other joints closed by Newton at each of
    :data:`CENTRING_STEPS` steps; the path stops where a sample does not close or leaves the limits.
    Levenberg–Marquardt projected on the limits lands on them (the nearest assembled configuration
    to a start outside the assembled set is often on a limit), which leaves no room for a motion."""
    _, J = tree.closure(q)
    try:
        s = analyse(J, motors, nv=len(q))
    except ClosureError:
        return q
    c = s.coordinates
    middle = np.where(np.isfinite(lo[c]) & np.isfinite(hi[c]), 0.5 * (lo[c] + hi[c]), q[c])
    best, best_margin, current = q, limit_margin(lo, hi, q), q
    for f in np.linspace(0.0, 1.0, CENTRING_STEPS + 1)[1:]:
        try:
            current, _, _ = close(tree, s, current, q[c] + f * (middle - q[c]))
        except ClosureError:
            break
        if np.any(current < lo - LIMIT_SLACK) or np.any(current > hi + LIMIT_SLACK):
            break
        margin = limit_margin(lo, hi, current)
        if margin > best_margin:
            best, best_margin = current, margin
    return best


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
        q, err, tried = assemble_within_limits(tree, q0, lo, hi, seeded=home is None, motors=d.motor_indices)
        if not err < ASSEMBLY_TOLERANCE:
            raise ClosureError(f"{d.source}: the closures cannot be assembled within the joint limits from {start}"
                               f"{tried}: residual {err:.3g} reached (tolerance {ASSEMBLY_TOLERANCE:g}); give a start "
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


__all__ = ["KEPT_ASSEMBLIES", "LIMIT_SLACK", "Mechanism", "SEEDED_STARTS", "assemble_within_limits", "build_mechanism",
           "limit_margin", "load_mechanism", "outside_limits", "start_configuration",
           "tree_model"]
