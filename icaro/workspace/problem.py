r"""What one workspace run evaluates at every sample: the robot, the engine, the end frame, the
velocity and acceleration bounds; built once in the driver, sent to every worker.

The end frame E (``--end LINK``, default the first closure's first frame) gives the point cloud
and the serial-singularity measure. Its rows come from the engine itself: the description is
extended by a ``6d`` closure from the root to E (:func:`augmented`), whose rows are
:math:`p_E - p_{root}` and E's orientation, and whose Jacobian rows are E's linear and angular
velocity Jacobians in world coordinates (:mod:`icaro.multibody.tree`'s conventions). The output
rows kept (:func:`output_rows`) are n_m of those six, chosen once at home by pivoted QR of
:math:`J_E N_m` (N_m the motors' columns of the null basis): position rows first, orientation
rows only where the position cannot account for every motor (a leg's foot pitch).

A payload (``--payload LINK:MASS``) is a point mass at the link's origin, added to the link's
inertial in the URDF every engine loads (:func:`with_payload`: mass, centre of mass and inertia
combined by the parallel-axis theorem), so each engine carries it in its own dynamics.
"""

from __future__ import annotations

import dataclasses
import hashlib
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..errors import InputError
from ..multibody import closed_chain as cc
from ..multibody.description import Closure, Inertial, Placement, RobotDescription
from ..multibody.mechanism import Mechanism, tree_model
from ..multibody.tree import TreeModel, per_thread

CONTINUATION_STEP = 0.125
"""The largest step of a continuation path from home, a fraction of each motor's sampled range
(at most 1/CONTINUATION_STEP / 2 = 4 steps from the box's middle to its edge; Newton from the
tangent prediction converges in 2-3 iterations at that step on the test robots)."""


@dataclass(frozen=True, eq=False)
class Problem:
    """One run's evaluation (module docstring). ``step``: the continuation step of each motor
    (rad or m); ``output_rows``: indices into E's six rows (linear then angular), None when E's
    motion cannot account for every motor (the serial measure is then NaN); ``key``: what the
    workers cache their engine models under."""

    mechanism: Mechanism
    engine: str
    end: str
    output_rows: tuple[int, ...] | None
    velocity: float
    acceleration: float
    step: tuple[float, ...]
    key: str

    def for_engine(self, engine: str) -> "Problem":
        return dataclasses.replace(self, engine=engine, key=_key(self.mechanism.description, engine, self.end))

    @property
    def dynamic(self) -> bool:
        return self.velocity > 0 or self.acceleration > 0


def _key(d: RobotDescription, engine: str, end: str) -> str:
    h = hashlib.sha256()
    for part in (d.tree_urdf, repr(d.closures), repr(d.motors), repr(list(d.gravity)), engine, end):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()[:16]


def augmented(d: RobotDescription, end: str) -> RobotDescription:
    """``d`` with one more ``6d`` closure, root -> ``end``, last (module docstring)."""
    return dataclasses.replace(d, closures=d.closures + (Closure(d.root, end, "6d"),))


def models(problem: Problem) -> tuple[TreeModel, TreeModel]:
    """(tree, augmented tree) of the problem's engine, loaded once per thread (a worker keeps them;
    :func:`~icaro.multibody.tree.per_thread`)."""
    d = problem.mechanism.description
    return per_thread(("workspace", problem.key), lambda: (tree_model(d, problem.engine),
                                                          tree_model(augmented(d, problem.end), problem.engine)))


def default_end(d: RobotDescription) -> str:
    """The first closure's first frame (the root for a tree robot)."""
    return d.closures[0].frame_a if d.closures else d.links[-1]


def output_rows(mechanism: Mechanism, augmented_tree: TreeModel) -> tuple[int, ...] | None:
    """The n_m rows of E's six kept for the serial measure (module docstring), or None."""
    s = mechanism.structure
    n_m = len(s.motors)
    _, J = augmented_tree.closure(mechanism.home)
    J_c, J_E = J[:s.rows], J[s.rows:]
    P = J_E @ cc.null_basis(J_c, s)[:, :n_m]  # (6, n_m): E's motion per motor
    chosen: list[int] = []
    for rows in ((0, 1, 2), (3, 4, 5)):
        need = n_m - len(chosen)
        if need <= 0:
            break
        block = P[list(rows)]
        if chosen:  # what the chosen rows already account for is removed first
            Q, _ = np.linalg.qr(P[chosen].T)
            block = block - block @ Q @ Q.T
        _, R, perm = scipy.linalg.qr(block.T, mode="economic", pivoting=True)
        d = np.abs(np.diag(R))
        rank = int(np.count_nonzero(d > cc.RANK_TOLERANCE * max(float(np.abs(P).max()), 1e-300)))
        chosen += [rows[k] for k in perm[:min(need, rank)]]
    return tuple(sorted(chosen)) if len(chosen) == n_m else None


def with_payload(d: RobotDescription, link: str, mass: float) -> RobotDescription:
    """``d`` with a point mass ``mass`` (kg) at the origin of ``link`` (module docstring).

    Raises:
        InputError: an unknown link or a mass that is not positive.
    """
    if link not in d.links:
        raise InputError(f"--payload: {link!r} is not a link of {d.source}")
    if not mass > 0:
        raise InputError(f"--payload: expected a positive mass (kg), got {mass!r}")
    body = d.bodies[link].inertial
    m0, c0, I0 = 0.0, np.zeros(3), np.zeros((3, 3))
    if body is not None:
        m0, c0 = body.mass, np.array(body.origin.xyz, dtype=float)
        R = body.origin.rotation()
        I0 = R @ body.inertia_matrix() @ R.T  # about the com, in the link's axes
    m = m0 + mass
    c = m0 * c0 / m  # the payload sits at the link's origin

    def shift(mass_: float, d_: np.ndarray) -> np.ndarray:
        return mass_ * (float(d_ @ d_) * np.eye(3) - np.outer(d_, d_))

    inertia = I0 + shift(m0, c0 - c) + shift(mass, -c)
    moments = tuple(float(inertia[i, j]) for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)))
    return d.with_inertial(link, Inertial(m, Placement(tuple(float(x) for x in c), (0.0, 0.0, 0.0)),  # type: ignore
                                          moments))  # type: ignore[arg-type]


def make_problem(mechanism: Mechanism, *, engine: str, end: str, velocity: float, acceleration: float,
                 lower: np.ndarray, upper: np.ndarray) -> Problem:
    """The problem of a run (its output rows found at home with ``engine``'s tree)."""
    d = mechanism.description
    d.check_links([end])
    step = tuple(float(x) for x in CONTINUATION_STEP * (np.asarray(upper) - np.asarray(lower)))
    problem = Problem(mechanism, engine, end, None, float(velocity), float(acceleration), step, _key(d, engine, end))
    rows = output_rows(mechanism, models(problem)[1])
    return dataclasses.replace(problem, output_rows=rows)


__all__ = ["CONTINUATION_STEP", "Problem", "augmented", "default_end", "make_problem", "models", "output_rows",
           "with_payload"]
