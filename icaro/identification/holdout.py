r"""Validation on motions the identification never saw: predicted against measured motor forces.

Motions (:func:`validation_motions`): a second exciting motion (:func:`.excitation.optimise_excitation`
from another seed, one period) and the paper's circle cases (``circle``, ``fast_circle``), sampled
at :data:`.experiment.SAMPLE_RATE`. Each is run on the plant and measured like the identification
experiment (the same noise, the same filter for q̂, q̂̇, q̂̈: :func:`.experiment.record_trajectory`),
and every model predicts the measured forces from the estimated states:

.. math:: \hat\tau = W_b(\hat q, \hat{\dot q}, \hat{\ddot q})\,\hat\beta, \qquad
          e_i = \tau_{i,\mathrm{measured}} - \hat\tau_i,

RMS and max |e_i| per motor (N), for every estimator's β̂ and for the prior (the model's parameter
set, β = K π_prior: W π = W_b K π exactly). The measured forces carry the force noise, so the RMS
cannot go below it (``noise_rms_n``, the RMS of the noise drawn). Beside it, eq. 48 on the exact
states against the plant's noise-free forces (max over time per axis), before (prior) and after.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from ..params import Params
from ..validation.cases import load_cases
from ..validation.metrics import eq48_error
from ..paper.regressor import regressor_total
from .base import BaseParameters
from .excitation import FourierMotion, optimise_excitation
from .experiment import SAMPLE_RATE, Filter, Noise, base_regressor, record_trajectory

CASES = ("circle", "fast_circle")
"""The paper's validation cases used as validation motions."""
SECOND_MOTION = "excitation_2"
"""Name of the second exciting motion."""


SECOND_MOTION_ITERATIONS = 15
"""SLSQP iterations of the second motion: a validation motion needs to be exciting and within the
limits, not optimal (15 iterations give a condition number near 7.7, against 6.7 for the
identification's; each iteration costs about 0.18 s of CPU)."""


def second_motion(model_params: Params, base: BaseParameters, *, seed: int) -> FourierMotion:
    """Another exciting motion: the optimiser from seed ``seed`` (one start, :data:`SECOND_MOTION_ITERATIONS`)."""
    return optimise_excitation(model_params, base, seed=seed, starts=1, max_iterations=SECOND_MOTION_ITERATIONS)[0]


def validation_motions(model_params: Params, base: BaseParameters, *, seed: int, rate: float = SAMPLE_RATE,
                       motion: FourierMotion | None = None) -> dict[str, tuple[np.ndarray, ...]]:
    """(t, qa, qda, qdda) of every validation motion, sampled at ``rate``; ``motion`` replaces the
    optimised second exciting motion when given."""
    m = motion if motion is not None else second_motion(model_params, base, seed=seed)
    t = np.arange(int(round(m.period * rate))) / rate
    out: dict[str, tuple[np.ndarray, ...]] = {SECOND_MOTION: (t, *m(t))}
    cases = {c.name: c for c in load_cases(list(CASES))}
    for name in CASES:
        # The case's own duration, sampled at the controller's rate.
        coarse = cases[name].trajectory(model_params)
        n = int(round(float(coarse.t[-1]) * rate)) + 1
        tr = cases[name].trajectory(model_params, samples=n)
        out[name] = (tr.t, tr.qa, tr.qda, tr.qdda)
    return out


def _errors(tau: np.ndarray, pred: np.ndarray) -> dict[str, list[float]]:
    e = tau - pred
    return {"rms_n": np.sqrt(np.mean(e**2, axis=0)).tolist(), "max_n": np.max(np.abs(e), axis=0).tolist()}


def validate(model_params: Params, base: BaseParameters, plant_inverse_dynamics: Callable, plant: Params,
             motions: dict[str, tuple[np.ndarray, ...]], estimates: dict[str, np.ndarray], beta_prior: np.ndarray,
             *, noise: Noise = Noise(), filt: Filter = Filter(), seed: int = 0
             ) -> tuple[dict[str, Any], dict[str, Any]]:
    """The validation of the module docstring; returns (summary, traces for the figure).

    Args:
        estimates: β̂ by estimator name; beta_prior: K π of the model's parameter set.
        seed: the noise of motion k is drawn from ``seed + k``.

    Returns:
        summary: ``{motion: {"prior" | estimator: {rms_n, max_n, eq48_max}, "noise_rms_n", "samples"}}``.
    """
    summary: dict[str, Any] = {}
    traces: dict[str, Any] = {}
    models = {"prior": np.asarray(beta_prior, dtype=float), **estimates}
    for k, (name, (t, qa, qda, qdda)) in enumerate(motions.items()):
        exp = record_trajectory(plant_inverse_dynamics, plant, t, qa, qda, qdda, noise=noise, seed=seed + k)
        W_b, tau, keep = base_regressor(model_params, base, exp.measured, filt=filt)
        W_exact = base.columns(regressor_total(model_params, qa, qda, qdda))
        row: dict[str, Any] = {"samples": int(keep.sum()),
                               "noise_rms_n": np.sqrt(np.mean((tau - exp.exact.tau[keep]) ** 2, axis=0)).tolist()}
        trace = {"t": t[keep], "measured": tau, "plant": exp.exact.tau[keep]}
        for model, beta in models.items():
            pred = W_b @ beta
            row[model] = {**_errors(tau, pred),
                          "eq48_max": np.max(eq48_error(exp.exact.tau, W_exact @ beta), axis=0).tolist()}
            trace[model] = pred
        summary[name] = row
        traces[name] = trace
    return summary, traces


__all__ = ["CASES", "SECOND_MOTION", "second_motion", "validate", "validation_motions"]
