"""I.Ca.Ro.'s engine protocol: the calls each engine's I.Ca.Ro. module exposes, and their result types.

An engine is an independent model of the same robot: it reads the tree URDF and the closure
sidecar of :mod:`icaro.icaro_robot.urdf_writer` (the committed ``urdf/icaro.urdf`` + ``urdf/icaro.yaml`` for
the reference set), takes gravity from the parameter set, and solves the closed chain with its own
kinematics and dynamics. It shares nothing with the paper's model (:mod:`icaro.paper`), nor with
another engine.

Every engine's tenant module ``icaro.icaro_robot.<name>`` exposes, at module level::

    NAME: str
    inverse_dynamics(params, qa, qda, qdda) -> tau              # N, (3,) or (N, 3)
    forward_dynamics(params, qa, qda, tau) -> qdda              # m/s^2, same shapes
    simulate(params, qa0, qda0, tau_of_t, dt, duration) -> Simulation
    joint_state(params, qa, qda=None, qdda=None) -> JointState  # the 15 joints of the closed tree
    native_inverse_dynamics(params, qa, qda, qdda) -> tau | None  # the engine's own API, as a finding

Units and sign convention are the paper's: q_a in m, τ_i the force motor i exerts on slider i
along +a_i, in N. :class:`Engine` states this as a typing Protocol; :func:`icaro.icaro_robot.engine`
returns the module of a named engine.
"""

from __future__ import annotations

from typing import Callable, NamedTuple, Protocol

import numpy as np

from ..params import Params

TauFunction = Callable[[float, np.ndarray, np.ndarray], object]
"""``tau_of_t(t, qa, qda) -> tau``: s, m (3,), m/s (3,) -> N (3,): the actuator forces of a simulation."""


class JointState(NamedTuple):
    """Assembled joint vectors of the tree, shape (15,) or (N, 15), in the URDF's joint order
    (``leg{i}_q{j}``, i = 1..3, j = 1..5).

    Attributes:
        q: positions (m, rad); v: velocities (m/s, rad/s) or None; a: accelerations or None.
        residual: the engine's own measure of how far the welded frames are apart (rad / m; zero only
            when they coincide), per sample, shape () or (N,).
    """

    q: np.ndarray
    v: np.ndarray | None
    a: np.ndarray | None
    residual: np.ndarray


class Simulation(NamedTuple):
    """A simulated trajectory, K = number of steps + 1 samples.

    Attributes:
        t: s, shape (K,).
        qa, qda, qdda: sliders, m, m/s, m/s^2, shape (K, 3).
        tau: the applied actuator forces, N, shape (K, 3).
        q, v: the tree's joints, shape (K, 15), in the URDF's joint order.
        residual: the engine's closure residual per sample, as in :class:`JointState`, shape (K,).
    """

    t: np.ndarray
    qa: np.ndarray
    qda: np.ndarray
    qdda: np.ndarray
    tau: np.ndarray
    q: np.ndarray
    v: np.ndarray
    residual: np.ndarray


class Engine(Protocol):
    """The calls of an engine's I.Ca.Ro. module (see the module docstring)."""

    NAME: str

    def inverse_dynamics(self, params: Params, qa: object, qda: object, qdda: object) -> np.ndarray: ...

    def forward_dynamics(self, params: Params, qa: object, qda: object, tau: object) -> np.ndarray: ...

    def simulate(self, params: Params, qa0: object, qda0: object, tau_of_t: TauFunction, dt: float,
                 duration: float) -> Simulation: ...

    def joint_state(self, params: Params, qa: object, qda: object | None = None,
                    qdda: object | None = None) -> JointState: ...

    def native_inverse_dynamics(self, params: Params, qa: object, qda: object,
                                qdda: object) -> np.ndarray | None: ...
