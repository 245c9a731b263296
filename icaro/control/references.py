"""A case's reference at the controller's instants, on the two parameter sets it runs on
(:class:`CaseReference`, :func:`case_reference`)."""

from __future__ import annotations

import hashlib
from typing import Any, NamedTuple

import numpy as np

from ..errors import InputError
from ..params import Params
from ..validation.trajectories import MIN_SAMPLES
from .config import StudyConfig, controller_periods


class CaseReference(NamedTuple):
    """A case's reference at the controller's instants (SI units, shapes (K,) and (K, 3)), with the
    two parameter sets it runs on (the case's ``[models]`` neglects applied)."""

    name: str
    t: np.ndarray
    qa: np.ndarray
    qda: np.ndarray
    qdda: np.ndarray
    p: np.ndarray
    full_duration_s: float
    plant_params: Params
    model_params: Params

    def key(self) -> str:
        """Equal for two references whose runs are bound to be identical: the same instants and
        motion, and the same physical parameter sets (their sources aside)."""
        h = hashlib.sha256()
        for a in (self.t, self.qa, self.qda, self.qdda):
            h.update(np.ascontiguousarray(a, dtype=float).tobytes())
        h.update(params_fingerprint(self.plant_params))
        h.update(params_fingerprint(self.model_params))
        return h.hexdigest()


def params_fingerprint(params: Params) -> bytes:
    """The physical content of a parameter set (every number, not its source) as bytes."""
    numbers = [params.c, params.e, *params.q3_range, *params.gravity, params.max_force, params.max_speed,
               *params.workspace_center, params.workspace_edge]
    for name in sorted(params.bodies):
        b = params.bodies[name]
        numbers += [b.mass, *b.com, *np.ravel(b.inertia)]
    return np.asarray(numbers, dtype=float).tobytes()


def _model_set(case: Any, model_params: Params) -> Params:
    """The model set without the case's ``paper_model_neglects`` (as ``icaro validate`` applies them)."""
    return case.paper_model_params(model_params)


def case_duration(case: Any, model_params: Params) -> float:
    """The duration D of the case's motion on the model set, s (sampled at the case's own dt: cheap).

    Raises:
        ReachError: the motion leaves the workspace or the legs' reach.
    """
    return float(case.trajectory(_model_set(case, model_params), samples=MIN_SAMPLES).t[-1])  # the same last instant


def case_reference(case: Any, plant_params: Params, model_params: Params, config: StudyConfig, *,
                   duration: float | None = None) -> CaseReference:
    """The case's motion on the model set, sampled at K + 1 instants over its duration, K =
    ⌈D · rate⌉ (:func:`controller_periods`), cut at ``config.duration_cap_s``; the plant set without
    the case's ``multibody_neglects``, the model set without its ``paper_model_neglects`` (as
    ``icaro validate`` applies them).

    The platform reference is p_ref = q_ref − c (1, 1, 1): the robot is Cartesian (eqs 17-19,
    J_x = J_q = I), with the model set's c.

    Args:
        duration: D, s, when the caller has it (:func:`case_duration`).

    Raises:
        ReachError: the motion leaves the workspace or the legs' reach.
    """
    plant_c = case.multibody_params(plant_params)
    model_c = _model_set(case, model_params)
    if duration is None:
        duration = case_duration(case, model_params)
    K = controller_periods(duration, config.rate_hz)
    if K + 1 < MIN_SAMPLES:
        raise InputError(f"--rate {config.rate_hz:g}: case {case.name!r} lasts {duration:.4g} s, which gives "
                         f"{K + 1} controller instants; expected at least {MIN_SAMPLES}")
    tr = case.trajectory(model_c, samples=K + 1)
    keep = tr.t.size
    if config.duration_cap_s is not None:
        keep = min(keep, int(np.searchsorted(tr.t, config.duration_cap_s + 1e-12, side="right")))
        keep = max(keep, 2)
    sl = slice(0, keep)
    qa = np.ascontiguousarray(tr.qa[sl])
    return CaseReference(case.name, tr.t[sl].copy(), qa, np.ascontiguousarray(tr.qda[sl]),
                         np.ascontiguousarray(tr.qdda[sl]), qa - model_c.c, duration, plant_c, model_c)


__all__ = ["CaseReference", "case_duration", "case_reference", "params_fingerprint"]
