r"""Controllers of the study, in actuated-joint space, built on the paper's model only.

Every controller is a small object with one method,

    ``controller(t, qa, qda, ref) -> tau``

from the time t (s), the measured slider positions q_a (m) and velocities q̇_a (m/s), shape (3,),
and the reference :class:`Reference` at t, to the commanded motor forces τ (N, shape (3,); τ_i the
force motor i exerts on slider i along +a_i, the sign of eq. 47). A user adds one by writing any
object with that call and a ``name`` (see :class:`Controller`). The forces are clipped at the
motors' limit by the plant's actuators (:mod:`.plant`), never here: the controller does not know
the robot's limits, only what the paper's model tells it.

With e = q_ref − q_a and ė = q̇_ref − q̇_a (m, m/s):

- ``pd``: τ = K_p e + K_d ė, decentralised (diagonal gains);
- ``pd_gravity``: τ = K_p e + K_d ė + Ĝ(q_a);
- ``feedforward``: τ = K_p e + K_d ė + τ̂(q_ref, q̇_ref, q̈_ref), the paper model's eq. (47) along
  the reference;
- ``computed_torque_full``, ``computed_torque_no_coriolis``, ``computed_torque_diagonal_mass``:

  .. math:: \tau = \hat M(q_a)\,(\ddot q_{ref} + k_d \dot e + k_p e) + \hat V(q_a, \dot q_a) + \hat G(q_a)

  with M̂, V̂ as each variant of the paper's model has them (eq. 47 full; V̂ = 0 without Coriolis; eq. 50
  M̂ = M' = diag M). One call of the paper's inverse dynamics at (q_a, q̇_a, q̈_cmd) gives exactly
  this sum.

Backends (:data:`BACKENDS`): the model-based controllers evaluate the paper's model with numpy
(``"numpy"``, :mod:`icaro.paper`) or through its generated C (``"c"``, :func:`icaro.codegen.load`:
the same numbers to round-off, a fraction of the cost per call).

The hats mark the paper's model on the *model* parameter set (by default the reference set without
the U-joint crosses, as the paper has it), which is all a controller ever sees.

The gain rule (:class:`Gains`), the same for every controller so the comparison is fair: one
closed-loop natural frequency ω_n and damping ζ. Computed torque linearises the loop exactly
(when M̂, V̂, Ĝ are the plant's), ë + k_d ė + k_p e = 0 with k_p = ω_n², k_d = 2ζω_n (1/s², 1/s).
A decentralised controller sees each slider as a mass M̂_ii(home) (the paper model's M at the
workspace centre), so K_p,i = M̂_ii ω_n², K_d,i = 2ζω_n M̂_ii (N/m, N s/m) give the same
characteristic polynomial s² + 2ζω_n s + ω_n² on each axis at home, the couplings and the
gravity load left to the feedback.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .._arrays import MAX_MAGNITUDE, real_number
from ..errors import InputError
from ..paper.dynamics import VARIANTS, inverse_dynamics, mass_matrix
from ..params import Params
from .interface import Controller, Reference

CONTROLLERS: tuple[str, ...] = (
    "pd",
    "pd_gravity",
    "feedforward",
    "computed_torque_full",
    "computed_torque_no_coriolis",
    "computed_torque_diagonal_mass",
)
"""Names of the built-in controllers, in the order of the reports."""

BACKENDS: tuple[str, ...] = ("numpy", "c")
"""How a model-based controller evaluates the paper's model: numpy (icaro.paper) or the generated C (icaro.codegen)."""


def check_backend(backend: object) -> str:
    """``backend`` if it is one of :data:`BACKENDS`; :class:`InputError` otherwise."""
    if not isinstance(backend, str) or backend not in BACKENDS:
        raise InputError(f"controller backend: expected one of {', '.join(BACKENDS)}, got {backend!r}")
    return backend


class _Model:
    """The paper's model of a parameter set through one backend: ``total(qa, qda, qdda, variant)``
    (τ of eq. 47, N) and ``gravity(qa)`` (G, N), one state (3,) per call."""

    def __init__(self, model_params: Params, backend: str) -> None:
        self.backend = check_backend(backend)
        self.params = model_params
        self._c = None
        if backend == "c":
            from ..codegen import load  # the extra codegen and a C compiler

            self._c = load(model_params)

    def total(self, qa: np.ndarray, qda: np.ndarray, qdda: np.ndarray, variant: str = "full") -> np.ndarray:
        if self._c is not None:
            return self._c.inverse_dynamics(qa, qda, qdda, variant=variant)
        return inverse_dynamics(self.params, qa, qda, qdda, variant=variant).total

    def gravity(self, qa: np.ndarray) -> np.ndarray:
        if self._c is not None:
            return self._c.gravity(qa)
        zero = np.zeros(3)
        return inverse_dynamics(self.params, qa, zero, zero).gravity

DEFAULT_NATURAL_FREQUENCY_HZ = 10.0
"""f_n = ω_n / 2π, Hz: fifty times below the 1 kHz loop's Nyquist frequency (ω_n T = 0.063, so the
zero-order hold's half-period delay costs 1.8° of phase at ω_n), at the low end of what a stiff
parallel robot of this size is tuned to; the same for every controller."""

DEFAULT_DAMPING = 1.0
"""ζ: critical damping, no overshoot of the error dynamics."""


@dataclass(frozen=True)
class Gains:
    r"""The one gain rule of the study: closed-loop natural frequency ω_n (rad/s) and damping ζ.

    Attributes:
        omega_n: rad/s, ω_n > 0.
        zeta: ζ > 0 (1 = critical damping).
    """

    omega_n: float = 2 * math.pi * DEFAULT_NATURAL_FREQUENCY_HZ
    zeta: float = DEFAULT_DAMPING

    def __post_init__(self) -> None:
        for name in ("omega_n", "zeta"):
            value = getattr(self, name)
            try:
                ok = real_number(value) > 0  # at most MAX_MAGNITUDE: k_p = omega_n^2 and M omega_n^2 stay finite
            except ValueError:
                ok = False
            if not ok:
                raise InputError(f"gains: '{name}' expected a positive number of at most {MAX_MAGNITUDE:g}, got {value!r}")

    @property
    def kp(self) -> float:
        """k_p = ω_n², 1/s²: the computed-torque loop's stiffness per unit mass."""
        return self.omega_n**2

    @property
    def kd(self) -> float:
        """k_d = 2ζω_n, 1/s."""
        return 2.0 * self.zeta * self.omega_n

    def decentralised(self, model_params: Params) -> tuple[np.ndarray, np.ndarray]:
        r"""(K_p, K_d) of a decentralised controller, N/m and N s/m, shape (3,) each:
        K_p,i = M̂_ii ω_n², K_d,i = 2ζω_n M̂_ii, M̂ the paper model's mass matrix (eq. 47) at home,
        q_a = p_home + c (1, 1, 1) (the Cartesian robot: J_x = J_q = I, eqs 17-19; docs/model.md section 2)."""
        home = np.asarray(model_params.workspace_center, dtype=float) + model_params.c
        m_ii = np.diag(mass_matrix(model_params, home)).copy()
        return m_ii * self.kp, m_ii * self.kd


class PD:
    """τ = K_p e + K_d ė with diagonal gains (N/m, N s/m); see :meth:`Gains.decentralised`."""

    name = "pd"

    def __init__(self, model_params: Params, gains: Gains, backend: str = "numpy") -> None:
        self.model_params = model_params
        self.gains = gains
        self.kp, self.kd = gains.decentralised(model_params)
        self.backend = check_backend(backend)  # PD itself never calls the model

    def feedback(self, qa: np.ndarray, qda: np.ndarray, ref: Reference) -> np.ndarray:
        """K_p (q_ref − q_a) + K_d (q̇_ref − q̇_a), N."""
        return self.kp * (ref.qa - qa) + self.kd * (ref.qda - qda)

    def __call__(self, t: float, qa: np.ndarray, qda: np.ndarray, ref: Reference) -> np.ndarray:
        return self.feedback(qa, qda, ref)


class PDGravity(PD):
    """τ = K_p e + K_d ė + Ĝ(q_a): the paper model's gravity term (eq. 47 at q̇_a = q̈_a = 0) at the
    measured position."""

    name = "pd_gravity"

    def __init__(self, model_params: Params, gains: Gains, backend: str = "numpy") -> None:
        super().__init__(model_params, gains, backend)
        self.model = _Model(model_params, backend)

    def __call__(self, t: float, qa: np.ndarray, qda: np.ndarray, ref: Reference) -> np.ndarray:
        return self.feedback(qa, qda, ref) + self.model.gravity(qa)


class Feedforward(PD):
    """τ = K_p e + K_d ė + τ̂(q_ref, q̇_ref, q̈_ref): the paper model's full eq. (47) along the
    reference (no measured state enters the model)."""

    name = "feedforward"

    def __init__(self, model_params: Params, gains: Gains, backend: str = "numpy") -> None:
        super().__init__(model_params, gains, backend)
        self.model = _Model(model_params, backend)

    def __call__(self, t: float, qa: np.ndarray, qda: np.ndarray, ref: Reference) -> np.ndarray:
        return self.feedback(qa, qda, ref) + self.model.total(ref.qa, ref.qda, ref.qdda)


class ComputedTorque:
    r"""τ = M̂(q_a)(q̈_ref + k_d ė + k_p e) + V̂(q_a, q̇_a) + Ĝ(q_a), with M̂, V̂ of ``variant``.

    Args:
        variant: "full" (eq. 47), "no_coriolis" (V̂ = 0: τ ≈ M q̈ + G, after eq. 47), "diagonal_mass" (eq. 50:
            M̂ = M' = diag M, V̂ and Ĝ kept).
        backend: "numpy" or "c" (:data:`BACKENDS`).
    """

    def __init__(self, model_params: Params, gains: Gains, variant: str = "full", backend: str = "numpy") -> None:
        if not isinstance(variant, str) or variant not in VARIANTS:
            raise InputError(f"argument 'variant': expected one of {', '.join(VARIANTS)}, got {variant!r}")
        self.model_params = model_params
        self.gains = gains
        self.variant = variant
        self.name = f"computed_torque_{variant}"
        self.kp, self.kd = gains.kp, gains.kd
        self.model = _Model(model_params, backend)

    def __call__(self, t: float, qa: np.ndarray, qda: np.ndarray, ref: Reference) -> np.ndarray:
        qdda_cmd = ref.qdda + self.kd * (ref.qda - qda) + self.kp * (ref.qa - qa)
        return self.model.total(qa, qda, qdda_cmd, self.variant)


_FACTORIES: dict[str, Callable[[Params, Gains, str], Controller]] = {
    "pd": PD,
    "pd_gravity": PDGravity,
    "feedforward": Feedforward,
    "computed_torque_full": lambda p, g, b: ComputedTorque(p, g, "full", b),
    "computed_torque_no_coriolis": lambda p, g, b: ComputedTorque(p, g, "no_coriolis", b),
    "computed_torque_diagonal_mass": lambda p, g, b: ComputedTorque(p, g, "diagonal_mass", b),
}


def check_names(names: list[str] | tuple[str, ...]) -> tuple[str, ...]:
    """``names`` without duplicates, in the given order; every one must be in :data:`CONTROLLERS`.

    Raises:
        InputError: naming the first unknown controller and listing the known ones.
    """
    for n in names:
        if n not in _FACTORIES:
            raise InputError(f"unknown controller {n!r}: expected one of {', '.join(CONTROLLERS)}")
    return tuple(dict.fromkeys(names))


def make_controller(name: str, model_params: Params, gains: Gains | None = None, backend: str = "numpy") -> Controller:
    """The built-in controller ``name`` (one of :data:`CONTROLLERS`) on the paper's model of
    ``model_params``, with the gains of :class:`Gains` (default ω_n = 2π 10 rad/s, ζ = 1), the
    model evaluated by ``backend`` (:data:`BACKENDS`)."""
    (name,) = check_names([name])
    return _FACTORIES[name](model_params, gains or Gains(), check_backend(backend))


__all__ = [
    "BACKENDS",
    "CONTROLLERS",
    "ComputedTorque",
    "Controller",
    "Feedforward",
    "Gains",
    "PD",
    "PDGravity",
    "Reference",
    "check_names",
    "make_controller",
]
