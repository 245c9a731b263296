r"""The forces of ``icaro simulate``: what a force function receives, the common cases, the loading.

A *force function* ``f(state) -> τ`` receives a :class:`State` (the time, every tree joint's
position and velocity in the description's joint order, and the link origins' world positions
when it asks for them, computed by the engine being simulated with its own kinematics) and returns
the generalised forces on the tree's joints, shape (nv,), description order (N m on a revolute, N
on a prismatic joint). :meth:`State.placement` gives a link's orientation too. Gravity is not among them: every engine applies the description's gravity
in its own tree dynamics. The same function drives every engine, through the shared closed-chain
algebra and through each engine's native simulation.

Helpers for the common cases (each returns a force function; :func:`total` adds them):

- :func:`motor_torques`: ``u(t)`` (n_motors,) on the motors, sidecar order;
- :func:`joint_torque`: a constant or ``u(t)`` on one named joint;
- :func:`spring_damper`: a linear spring-damper between the origins of two links, stiffness k (N/m),
  damping c (N s/m), rest length L0 (m). With :math:`d = p_b - p_a`, :math:`l = |d|`,
  :math:`\hat d = d / l` and :math:`J = J_b - J_a` (the origins' linear Jacobians, world frame),
  :math:`\dot l = \hat d^\top J v` and the generalised force is

  .. math:: \tau = -\left(k (l - L_0) + c\,\dot l\right) J^\top \hat d,

  the force :math:`-(k(l-L_0) + c\dot l)\,\hat d` on b's origin and its opposite on a's; its power
  :math:`\tau^\top v = -(k(l - L_0) + c\dot l)\,\dot l` is :math:`-\tfrac{d}{dt}\tfrac12 k(l-L_0)^2
  - c\,\dot l^2`. d and J come from the engine's own kinematics: a :class:`~icaro.multibody.tree.TreeModel`
  of a copy of the description whose only closure is ``Closure(a, b, "3d")`` gives exactly
  r = p_b − p_a and J_c = J_b − J_a (:mod:`icaro.multibody.tree`).

``--forces package.module:function`` names a force function (:func:`load_forces`); :func:`checked`
wraps one so that an exception it raises, or a τ of the wrong shape or not finite, becomes one
:class:`~icaro.errors.InputError` line naming the function, the time and (for an exception) the
user's file and line.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Callable, Sequence

import numpy as np

from .._user_code import describe_exception, load_function
from ..errors import InputError
from ..multibody.description import Closure, RobotDescription
from ..multibody.tree import TreeModel, per_thread


class State:
    """What a force function receives (module docstring).

    Attributes:
        t: the time, s.
        q, v: every tree joint's position (rad, m) and velocity (rad/s, m/s), shape (nv,),
            description order (read-only copies).
        engine: the engine whose kinematics :meth:`position` uses (``"pinocchio"``, ...).
        description: the robot.
    """

    __slots__ = ("t", "q", "v", "tree", "_cache")

    def __init__(self, t: float, q: np.ndarray, v: np.ndarray, tree: TreeModel) -> None:
        self.t = float(t)
        self.q = np.array(q, dtype=float)
        self.v = np.array(v, dtype=float)
        self.q.flags.writeable = False
        self.v.flags.writeable = False
        self.tree = tree
        self._cache: dict = {}

    @property
    def engine(self) -> str:
        return self.tree.engine

    @property
    def description(self) -> RobotDescription:
        return self.tree.description

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self.tree.description.joint_names

    def joint(self, name: str) -> tuple[float, float]:
        """(position, velocity) of the joint ``name``.

        Raises:
            InputError: not a one-dof joint of the robot.
        """
        names = self.joint_names
        if name not in names:
            raise InputError(f"State.joint: {name!r} is not a one-dof joint of {self.description.source}")
        k = names.index(name)
        return float(self.q[k]), float(self.v[k])

    def position(self, link: str) -> np.ndarray:
        """World position of link ``link``'s origin (3,), m, in the engine's own kinematics."""
        if link not in self._cache:
            self._cache[link] = self.tree.frame_positions(self.q, [link])[0]
        return self._cache[link].copy()

    def placement(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        r"""(R, p): the world orientation (3, 3) and origin (3,) of link ``link``, in the engine's own
        kinematics: the closure residual of ``Closure(root, link, "6d")`` is
        :math:`[p - p_{root};\ \log_3 R]` (the root at the world origin, world-aligned), and R is
        the exponential of that rotation vector (:func:`scipy.spatial.transform.Rotation.from_rotvec`)."""
        from scipy.spatial.transform import Rotation

        key = ("placement", link)
        if key not in self._cache:
            r, _ = _pair_tree(self.tree, self.description.root, link, "6d").closure(self.q)
            self._cache[key] = (Rotation.from_rotvec(r[3:6]).as_matrix(), r[:3].copy())
        R, p = self._cache[key]
        return R.copy(), p.copy()

    def zeros(self) -> np.ndarray:
        """A zero generalised force (nv,), to fill."""
        return np.zeros(len(self.q))


ForceFunction = Callable[[State], np.ndarray]
"""``f(state) -> τ`` (nv,), the generalised forces on the tree's joints (module docstring)."""


def no_forces(state: State) -> np.ndarray:
    """No applied force: passive motion under gravity."""
    return state.zeros()


def total(*forces: ForceFunction) -> ForceFunction:
    """The sum of force functions."""
    def f(state: State) -> np.ndarray:
        out = state.zeros()
        for g in forces:
            out = out + np.asarray(g(state), dtype=float)
        return out

    f.__name__ = "total(" + ", ".join(getattr(g, "__name__", "?") for g in forces) + ")"
    return f


def motor_torques(u: Callable[[float], Sequence[float]]) -> ForceFunction:
    """``u(t)`` (n_motors,), the motors' torques or forces in the sidecar's order, on the motors."""
    def f(state: State) -> np.ndarray:
        d = state.description
        tau = state.zeros()
        value = np.asarray(u(state.t), dtype=float).reshape(-1)
        if value.shape != (len(d.motors),):
            raise InputError(f"motor_torques: u(t) returned {value.size} values; expected {len(d.motors)} "
                             f"(the motors {', '.join(d.motors)})")
        tau[d.motor_indices] = value
        return tau

    f.__name__ = f"motor_torques({getattr(u, '__name__', 'u')})"
    return f


def joint_torque(joint: str, value: float | Callable[[float], float]) -> ForceFunction:
    """A torque (or force) on the one-dof joint ``joint``: a constant, or ``value(t)``."""
    def f(state: State) -> np.ndarray:
        names = state.joint_names
        if joint not in names:
            raise InputError(f"joint_torque: {joint!r} is not a one-dof joint of {state.description.source}")
        tau = state.zeros()
        tau[names.index(joint)] = float(value(state.t)) if callable(value) else float(value)
        return tau

    f.__name__ = f"joint_torque({joint})"
    return f


def _pair_tree(tree: TreeModel, a: str, b: str, kind: str = "3d") -> TreeModel:
    """The engine's tree of ``tree.description`` with the single closure ``Closure(a, b, kind)``
    (``3d``: its residual p_b − p_a, its Jacobian J_b − J_a; :mod:`icaro.multibody.tree`), built once
    per (description, engine, pair, kind) and thread (:func:`~icaro.multibody.tree.per_thread`)."""
    from ..multibody.mechanism import tree_model

    d = tree.description

    def make() -> TreeModel:
        d.check_links([a, b])
        return tree_model(dataclasses.replace(d, closures=(Closure(a, b, kind),)), tree.engine)

    return per_thread(("pair", d, tree.engine, a, b, kind), make)


def spring_length(state: State, a: str, b: str) -> tuple[float, float, np.ndarray]:
    """(l, l̇, Jᵀd̂): the distance between the origins of links a and b (m), its rate (m/s) and the
    generalised direction of its growth (nv,), in the engine's own kinematics (module docstring)."""
    key = ("spring", a, b)
    if key not in state._cache:
        r, J = _pair_tree(state.tree, a, b).closure(state.q)
        length = float(np.linalg.norm(r))
        if not length > 0:
            raise InputError(f"spring_damper({a}, {b}): the two origins coincide (length 0): no direction")
        g = J.T @ (r / length)
        state._cache[key] = (length, float(g @ state.v), g)
    length, rate, g = state._cache[key]
    return length, rate, g.copy()


def spring_damper(a: str, b: str, stiffness: float, damping: float = 0.0, rest_length: float = 0.0) -> ForceFunction:
    r"""A linear spring-damper between the origins of links ``a`` and ``b``: k (N/m), c (N s/m), L0 (m)
    (module docstring: :math:`\tau = -(k(l - L_0) + c\dot l)\,J^\top\hat d`).

    Raises:
        InputError: a negative or non-finite k, c or L0.
    """
    for name, x in (("stiffness", stiffness), ("damping", damping), ("rest_length", rest_length)):
        if not (math.isfinite(float(x)) and float(x) >= 0):
            raise InputError(f"spring_damper: {name} = {x!r}; expected a finite number >= 0")
    k, c, L0 = float(stiffness), float(damping), float(rest_length)

    def f(state: State) -> np.ndarray:
        length, rate, g = spring_length(state, a, b)
        return -(k * (length - L0) + c * rate) * g

    f.__name__ = f"spring_damper({a}, {b})"
    f.potential = lambda state: 0.5 * k * (spring_length(state, a, b)[0] - L0) ** 2  # type: ignore[attr-defined]
    f.dissipation = lambda state: c * spring_length(state, a, b)[1] ** 2  # type: ignore[attr-defined]
    return f


def load_forces(spec: str) -> ForceFunction:
    """The force function named ``package.module:function`` (``--forces``):
    :func:`icaro._user_code.load_function`.

    Raises:
        InputError: not of that form, the module cannot be imported (or raises on import: the
            exception and the user's file:line), or the name is not a callable.
    """
    return load_function(spec, "--forces")


def name_of(func: Callable) -> str:
    """The name a message gives a force function."""
    module = getattr(func, "__module__", None)
    name = getattr(func, "__qualname__", None) or getattr(func, "__name__", None) or repr(func)
    return f"{module}:{name}" if module and module != "icaro.simulate.forces" else name


def checked(func: ForceFunction, nv: int, label: str | None = None) -> ForceFunction:
    """``func`` called through one checkpoint: an exception it raises (other than
    :class:`KeyboardInterrupt` and the like), or a result that is not nv finite numbers, is an
    :class:`~icaro.errors.InputError` naming ``label`` (default :func:`name_of`), the time and, for
    an exception, its type, message and the user's file:line."""
    label = label or name_of(func)

    def f(state: State) -> np.ndarray:
        try:
            tau = func(state)
        except InputError as exc:
            raise InputError(f"force function {label} at t = {state.t:.9g} s: {exc}") from None
        except Exception as exc:
            raise InputError(f"force function {label} raised at t = {state.t:.9g} s: {describe_exception(exc)}") from None
        try:
            out = np.asarray(tau, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"force function {label} at t = {state.t:.9g} s: returned {type(tau).__name__}; "
                             f"expected {nv} generalised forces (numbers)") from None
        if out.shape != (nv,):
            raise InputError(f"force function {label} at t = {state.t:.9g} s: returned shape {out.shape}; expected "
                             f"({nv},), one generalised force per tree joint")
        if not np.all(np.isfinite(out)):
            bad = int(np.flatnonzero(~np.isfinite(out))[0])
            raise InputError(f"force function {label} at t = {state.t:.9g} s: returned a non-finite force "
                             f"({float(out[bad])!r} on {state.joint_names[bad]})")
        return out

    f.__name__ = label
    return f


__all__ = ["ForceFunction", "State", "checked", "joint_torque", "load_forces", "motor_torques", "name_of",
           "no_forces", "spring_damper", "spring_length", "total"]
