r"""What an engine supplies for any closed-chain robot: its own model of the spanning tree.

The closed-chain algebra (:mod:`.closed_chain`: assembly, velocity and acceleration completion,
the elimination and KKT solves, simulation) is written once and calls an engine only through a
:class:`TreeModel`, built by the engine's ``load_tree(description)`` from a
:class:`~.description.RobotDescription` (``description.tree_urdf`` is the text it loads,
``description.gravity`` its gravity). Every joint vector in and out of a :class:`TreeModel` is in
the description's joint order (``description.joint_names``, the URDF's order of its one-dof
joints; an engine maps to its own order by joint name). Units: m and rad, m/s and rad/s, N and N m.

The closure rows (one block per closure of ``description.closures``, in that order; all vectors in
the root (world) frame; :math:`p_f` is the origin of frame f, :math:`R_f` its orientation,
:math:`J^{lin}_f`, :math:`J^{ang}_f` the Jacobians of its origin's velocity and its angular velocity
in world coordinates, Pinocchio's LOCAL_WORLD_ALIGNED):

- a ``6d`` closure (a, b) has 6 rows: residual :math:`r = [p_b - p_a;\ R_a \log_3(R_a^\top R_b)]`,
  Jacobian :math:`J_c = [J^{lin}_b - J^{lin}_a;\ J^{ang}_b - J^{ang}_a]`;
- a ``3d`` closure has the first 3 of them.

:math:`J_c` is the exact derivative of the position rows, and of the orientation rows where the loop
is closed (:math:`R_a = R_b`); away from it, it is the derivative to first order in |r|, which is
what Newton's and Levenberg–Marquardt's steps need. The drift :math:`\gamma = \dot J_c v` is
:math:`[a^{lin}_b - a^{lin}_a;\ \alpha_b - \alpha_a]` with zero joint accelerations (classical
accelerations of the origins and angular accelerations, world coordinates), so that
:math:`\ddot r = J_c \dot v + \gamma` on a closed configuration.

Model and data apart (Pinocchio's ``Model`` / ``Data``, Drake's System / Context): each engine
compiles a description once into an immutable model (its engine's model, index maps, closure
frames; ``load_model(description)``, cached per description) and ``load_tree(description)`` returns a
new :class:`TreeModel` on it each call, an evaluator with its own working buffers, which every call
writes into: an evaluator is not to be shared between threads. A caller that keeps one for reuse
keeps it per thread (:func:`per_thread`); no module-level cache holds an evaluator.

The tree's dynamics: :math:`\tau = M(q)\dot v + b(q, v)`, b holding the Coriolis, centrifugal
and gravity terms (gravity ``description.gravity``), τ the generalised forces on the joints (N for
prismatic, N m for revolute joints).
"""

from __future__ import annotations

import threading
from typing import Callable, Hashable, NamedTuple, Protocol, Sequence, TypeVar

import numpy as np

from .description import RobotDescription


class TreeModel(Protocol):
    """An engine's model of a robot's spanning tree (module docstring for the conventions): an
    evaluator (its own buffers on the engine's immutable compiled model ``compiled``), one per thread."""

    description: RobotDescription
    engine: str
    """The engine's name (``"pinocchio"``, ``"mujoco"``, ``"drake"``)."""

    def closure(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(r, J_c): the closure residual (m,) and the constraint Jacobian (m, nv) at q (nv,)."""
        ...

    def residual(self, q: np.ndarray) -> np.ndarray:
        """r, shape (m,), at q: what :meth:`closure` gives first, without the Jacobian's work."""
        ...

    def drift(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """γ = J̇_c v, shape (m,), at (q, v)."""
        ...

    def inverse_dynamics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """The tree's τ = M(q) a + b(q, v), shape (nv,) (the engine's RNEA or equivalent)."""
        ...

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q), shape (nv, nv), symmetric."""
        ...

    def bias(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """b(q, v) = τ at zero acceleration, shape (nv,)."""
        ...

    def potential_energy(self, q: np.ndarray) -> float:
        """U(q) = -Σ m_i gᵀ c_i, J (the engine's own; only differences are compared)."""
        ...

    def frame_positions(self, q: np.ndarray, frames: Sequence[str]) -> np.ndarray:
        """World positions of the origins of the named links, shape (len(frames), 3), m; InputError
        for a name that is not a link (:meth:`~.description.RobotDescription.check_links`)."""
        ...


_T = TypeVar("_T")
_THREAD = threading.local()
PER_THREAD = 64
"""How many values :func:`per_thread` keeps per thread (the oldest made is dropped first)."""


def per_thread(key: Hashable, make: Callable[[], _T]) -> _T:
    """The calling thread's own value for ``key``, ``make()`` on its first use in this thread: how a
    caller keeps an evaluator (a :class:`TreeModel`, mutable) for reuse without sharing it between
    threads (module docstring); at most :data:`PER_THREAD` per thread."""
    kept: dict = _THREAD.__dict__.setdefault("kept", {})
    got = kept.get(key)
    if got is None:
        if len(kept) >= PER_THREAD:
            kept.pop(next(iter(kept)))
        got = kept[key] = make()
    return got


GeneralisedForce = Callable[[float], np.ndarray]
"""``tau_of_t(t) -> τ``: s -> the generalised forces on the tree's joints, shape (nv,). A callable
whose attribute ``state_dependent`` is true (:func:`is_state_dependent`) is called
``tau_of_t(t, q, v)`` instead, with the state (nv,) each, description order: springs, dampers."""


def is_state_dependent(tau_of_t: GeneralisedForce) -> bool:
    """Whether a native path calls ``tau_of_t(t, q, v)`` rather than ``tau_of_t(t)`` (:data:`GeneralisedForce`)."""
    return bool(getattr(tau_of_t, "state_dependent", False))


class NativeRun(NamedTuple):
    """A simulation by an engine's own closed-loop forward path (its constraint solver, its
    integrator), K samples: t (K,) s; q, v (K, nv) in the description's joint order."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray


class EngineFacts(NamedTuple):
    """What icaro knows about an engine, kept in the engine's subpackage (``tree.FACTS``,
    :data:`ENGINE_MODULE`).

    Attributes:
        display: the name reports print ("Pinocchio").
        native_forward: the engine's own forward path that ``native.native_forward`` runs, in words.
        native_inverse: the engine's own inverse dynamics that ``native.native_inverse_dynamics``
            calls, and what it gets wrong on a closed chain, in words.
        native_forward_gated: whether the native forward path is exact enough to gate (a compliant
            or regularised constraint solver is reported, not gated), and why, in words.
        native_forward_brief: the native forward path's nature in a few words, for the lists of
            engines a report runs but does not gate.
        held_force: whether the engine's own simulation holds each step's generalised force
            constant over the step (the motors' work over step k is then exactly τ_k · Δq_k), rather
            than varying it within the step (RK4).
        file_parsers: what the engine's own parsers of robot files (MJCF, SDFormat) make of the
            closures, measured on the format test robots (``tools/format_parsers.py``), in words;
            every engine's tree is built from the description whatever its parsers do.
        regularisation: what the engine needs on massless moving bodies, in words: what its tree
            model does (removed exactly from the primitives the shared algebra uses) and what remains
            in its native paths (``native.native_mass_matrix`` gives that model's mass matrix;
            ``icaro check`` reports the relative change it makes to the closed chain's,
            :func:`icaro.check.run.regularisation_bound`).
    """

    display: str
    native_forward: str
    native_inverse: str
    native_forward_gated: tuple[bool, str]
    native_forward_brief: str
    held_force: bool
    file_parsers: str = ""
    regularisation: str = ""



def engine_facts(name: str, *, native_forward: str, file_parsers: str = "", regularisation: str = "") -> EngineFacts:
    """Engine ``name``'s facts: the static ones from the registry (:func:`.registry.info`: display
    name, what its native inverse dynamics gets wrong, whether its native forward path is gated,
    whether it holds the force over a step), the others as its adapter states them."""
    from .registry import info

    i = info(name)
    return EngineFacts(display=i.display, native_forward=native_forward, native_inverse=i.native_inverse_wrong,
                       native_forward_gated=i.native_forward_gated, native_forward_brief=i.native_forward_brief,
                       held_force=i.held_force, file_parsers=file_parsers, regularisation=regularisation)

ENGINE_MODULE = """Every engine subpackage ``icaro.multibody.<name>`` provides two modules.

``tree``, the adapter: the engine's model of any robot's spanning tree, which the shared
closed-chain algebra (:mod:`icaro.multibody.closed_chain`) calls, and the facts about the engine::

    FACTS: EngineFacts
    load_model(description: RobotDescription) -> the compiled model (immutable, cached per description)
    load_tree(description: RobotDescription) -> TreeModel   # a new evaluator on load_model's, each call

``native``, the engine's own forward path and inverse dynamics on the same robot (checks that do
not share icaro's closed-chain algebra), given the tree ``load_tree`` returned::

    native_forward(tree, q0, v0, tau_of_t: GeneralisedForce, dt, duration) -> NativeRun
    native_inverse_dynamics(tree, q, v, a) -> np.ndarray (nv,)   # the engine's own API, a finding
    native_mass_matrix(tree, q) -> np.ndarray (nv, nv)   # M of the model native_forward integrates
"""

__all__ = ["ENGINE_MODULE", "EngineFacts", "GeneralisedForce", "NativeRun", "PER_THREAD", "TreeModel", "engine_facts",
           "is_state_dependent", "per_thread"]
