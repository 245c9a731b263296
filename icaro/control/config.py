"""The control study's set-up: the controller's rate, the gain rule, the sensor, the plant's step
and engine (:class:`StudyConfig`), the controller's instants (:func:`controller_periods`) and the
memory a study may plan for (:func:`check_memory`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Sequence

from .._numbers import fmt_bytes
from .._resources import available_memory
from ..errors import InputError
from ..multibody.registry import REFERENCE_ENGINE
from .controllers import Gains, check_backend, check_names
from .plant import PLANT_ENGINES, Sensor

DEFAULT_RATE_HZ = 1000.0
MAX_PLANT_STEP_S = 1e-3
"""Largest plant step h, s (RK4); the study halves it to show it is fine enough."""

DEFAULT_STEP_CHECK: tuple[str, ...] = ("pd", "computed_torque_full")
"""The controllers whose runs the study repeats at half the plant step by default."""

@dataclass(frozen=True)
class StudyConfig:
    """Everything a run depends on besides the cases and the two parameter sets.

    Attributes:
        rate_hz: the controller's rate, Hz.
        gains: the gain rule (:class:`~.controllers.Gains`).
        sensor: the measurement model (:class:`~.plant.Sensor`).
        max_plant_step_s: bound on the RK4 step, s.
        step_check: the controllers whose runs are repeated with the step halved, on every case
            ("all" for every controller, () for none). The default, PD and full computed
            torque, are the largest and the smallest tracking errors, so the largest forces and
            the largest relative sensitivity to the plant's own error.
        duration_cap_s: stop every case at this time, s (None: the whole motion).
        plant_engine: the engine of the robot stand-in (:func:`~.plant.make_plant`).
        controller_backend: how the model-based controllers evaluate the paper's model, "numpy"
            or "c" (the generated C, :mod:`icaro.codegen`; :data:`~.controllers.BACKENDS`).
    """

    rate_hz: float = DEFAULT_RATE_HZ
    gains: Gains = field(default_factory=Gains)
    sensor: Sensor = field(default_factory=Sensor)
    max_plant_step_s: float = MAX_PLANT_STEP_S
    step_check: tuple[str, ...] | str = DEFAULT_STEP_CHECK
    duration_cap_s: float | None = None
    plant_engine: str = REFERENCE_ENGINE
    controller_backend: str = "numpy"

    def __post_init__(self) -> None:
        def positive(name: str, value: Any) -> None:
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise InputError(f"{name}: expected a positive finite number, got {value!r}")

        positive("rate", self.rate_hz)
        positive("max_plant_step_s", self.max_plant_step_s)
        if self.duration_cap_s is not None:
            positive("duration cap", self.duration_cap_s)
        if self.step_check != "all":
            check_names(list(self.step_check))
        if self.plant_engine not in PLANT_ENGINES:
            raise InputError(f"plant engine {self.plant_engine!r}: expected one of {', '.join(PLANT_ENGINES)}")
        check_backend(self.controller_backend)

    def checks_step(self, controller: str) -> bool:
        """Whether ``controller``'s runs are repeated at half the plant step."""
        return self.step_check == "all" or controller in self.step_check

    def substeps(self, period: float) -> int:
        """RK4 steps per control period: the fewest with h = period / n ≤ max_plant_step_s."""
        return max(1, math.ceil(period / self.max_plant_step_s - 1e-9))


BYTES_PER_RUN_SAMPLE = 4096
"""Memory one closed-loop sample costs the study, its CSV and figures included: about 30 floats
of arrays per sample plus the text of the CSV, estimated at 1 KiB and taken four times over."""


def controller_periods(duration: float, rate_hz: float) -> int:
    """K = ⌈D · rate⌉ (at least 1): the periods T = D / K of a motion of ``duration`` D (s) at
    ``rate_hz``, so that T ≤ 1 / rate (the round-off of D · rate an integer forgiven)."""
    return max(1, math.ceil(duration * rate_hz - 1e-9))


def check_memory(durations: Sequence[float], config: StudyConfig, controllers: int) -> None:
    """Refuse, before any motion is sampled at the loop's rate, a study whose runs would not fit in
    the memory (:data:`BYTES_PER_RUN_SAMPLE`; every case times every controller, an upper bound).

    Args:
        durations: each case's duration, s (:func:`case_duration`).
    """
    samples = 0
    for duration in durations:
        if config.duration_cap_s is not None:
            duration = min(duration, config.duration_cap_s)
        samples += (controller_periods(duration, config.rate_hz) + 1) * controllers
    need, available = samples * BYTES_PER_RUN_SAMPLE, available_memory()
    if need > 0.6 * available:
        raise InputError(f"--rate {config.rate_hz:g}: {len(durations)} cases x {controllers} controllers hold "
                         f"{samples:.3g} samples in all, about {fmt_bytes(need)}, and {fmt_bytes(available)} is available; lower "
                         "--rate or run fewer cases or controllers")


__all__ = ["BYTES_PER_RUN_SAMPLE", "DEFAULT_RATE_HZ", "DEFAULT_STEP_CHECK", "MAX_PLANT_STEP_S", "StudyConfig",
           "check_memory", "controller_periods"]
