r"""Monte-Carlo study of the estimators: the same experiment over many noise draws.

Trial k draws fresh noise on the exact record of the identification experiment (the plant's forces
along the exciting motion do not change; :func:`.experiment.measure` from seed ``seed + k``),
estimates the states by the filter and fits the base parameters (``ols``, ``wls``). Over T trials,
per base parameter (β the plant's true value, β̂_k and σ_k the k-th estimate and its reported σ):

.. math:: \mathrm{bias} = \overline{\hat\beta_k - \beta}, \quad
          \mathrm{std} = \mathrm{sd}(\hat\beta_k), \quad
          \overline{\sigma} = \overline{\sigma_k}, \quad
          \overline{z^2} = \overline{\left(\frac{\hat\beta_k - \beta}{\sigma_k}\right)^2}, \quad
          \text{within } 3\sigma = \text{share of } |z_k| \le 3.

A calibrated σ gives mean z² ≈ 1 (its own spread over T trials is about √(2/T): 0.14 at T = 100),
std ≈ mean σ, bias ≪ σ and 99.7 % within 3σ.

Trials run in ``jobs`` worker processes (multiprocessing's Pool, fork where the system has it): the
results do not depend on how many, each trial's noise coming from its own seed.

:func:`length_study`: σ of the weighted least squares for three experiment lengths (1, 2 and 3
periods by default); with white noise σ scales as 1/√(length).
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import time
from typing import Any, Sequence

import numpy as np

from .._machine import load_average
from ..errors import InputError
from ..params import Params
from .base import BaseParameters
from .experiment import (Experiment, Filter, Noise, base_regressor, measure, ordinary_least_squares,
                         weighted_least_squares)

LENGTHS = (1, 2, 3)
"""Periods of the exciting motion in the length study (3, the identification's own, is reused; each
further period costs about 0.3 s of CPU for the regressor)."""
MC_ESTIMATORS = ("ols", "wls")
"""The estimators repeated in every trial (pc_wls equals wls whenever no constraint is active)."""

_SHARED: dict[str, Any] = {}


def _init(shared: dict[str, Any]) -> None:
    """In a worker: the experiment once; SIGTERM ends it quietly, Ctrl-C is the main process's."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _SHARED.clear()
    _SHARED.update(shared)


def _trial(seed: int) -> tuple[int, np.ndarray, np.ndarray]:
    """(seed, β̂ (2, r), σ (2, r)) of one trial, ols then wls."""
    s = _SHARED
    data = measure(s["exact"], s["noise"], seed)
    W_b, tau, _ = base_regressor(s["model_params"], s["base"], data, filt=s["filt"])
    ests = (ordinary_least_squares(W_b, tau), weighted_least_squares(W_b, tau))
    return seed, np.array([e.beta for e in ests]), np.array([e.sigma for e in ests])


def run_trials(model_params: Params, base: BaseParameters, experiment: Experiment, *, trials: int, seed: int,
               noise: Noise = Noise(), filt: Filter = Filter(), jobs: int = 2) -> dict[str, Any]:
    """β̂ and σ of every trial: ``{"beta": (T, 2, r), "sigma": (T, 2, r), "wall_s", "jobs", ...}``.

    Raises:
        InputError: ``trials`` or ``jobs`` not a positive integer.
    """
    for name, v in (("trials", trials), ("jobs", jobs)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise InputError(f"argument '{name}': expected an integer >= 1, got {v!r}")
    shared = {"exact": experiment.exact, "noise": noise, "model_params": model_params, "base": base, "filt": filt}
    seeds = [seed + k for k in range(trials)]
    load = load_average()
    t0 = time.perf_counter()
    if jobs == 1 or trials == 1:
        _init(shared)
        results = [_trial(s) for s in seeds]
    else:
        methods = multiprocessing.get_all_start_methods()
        ctx = multiprocessing.get_context("fork" if "fork" in methods else None)
        with ctx.Pool(min(jobs, trials), initializer=_init, initargs=(shared,)) as pool:
            results = list(pool.imap_unordered(_trial, seeds, chunksize=1))
    wall = time.perf_counter() - t0
    results.sort(key=lambda x: x[0])
    return {"beta": np.array([r[1] for r in results]), "sigma": np.array([r[2] for r in results]),
            "wall_s": wall, "jobs": min(jobs, trials), "load_average_1min_at_start": load,
            "cpu_count": os.cpu_count(), "seeds": [seeds[0], seeds[-1]]}


def summarise(names: Sequence[str], true: np.ndarray, beta: np.ndarray, sigma: np.ndarray) -> list[dict[str, Any]]:
    """The rows of the module docstring for one estimator: beta, sigma (T, r)."""
    d = beta - true
    z = d / sigma
    T = beta.shape[0]
    std = np.std(beta, axis=0, ddof=1) if T > 1 else np.full(beta.shape[1], np.nan)
    return [{"name": n, "bias": float(np.mean(d[:, k])), "std": float(std[k]), "mean_sigma": float(np.mean(sigma[:, k])),
             "mean_z2": float(np.mean(z[:, k] ** 2)), "within_3sigma": float(np.mean(np.abs(z[:, k]) <= 3.0)),
             "bias_over_sigma": float(np.mean(d[:, k]) / np.mean(sigma[:, k]))}
            for k, n in enumerate(names)]


def monte_carlo_summary(base: BaseParameters, true: np.ndarray, runs: dict[str, Any]) -> dict[str, Any]:
    """``summary.json``'s ``monte_carlo``: ``parameters`` are the weighted least squares' rows,
    ``estimators`` every repeated estimator's, ``per_trial`` every trial's β̂ and σ per estimator
    (``{"wls": {"beta": (T, r), "sigma": (T, r)}, ...}``, trial k from seed ``seeds[0] + k``: the
    rows are :func:`summarise` of them, and the first trials of a shorter run are the same draws)."""
    per = {name: summarise(base.names, true, runs["beta"][:, k], runs["sigma"][:, k])
           for k, name in enumerate(MC_ESTIMATORS)}
    trials = {name: {"beta": runs["beta"][:, k].tolist(), "sigma": runs["sigma"][:, k].tolist()}
              for k, name in enumerate(MC_ESTIMATORS)}
    return {"trials": int(runs["beta"].shape[0]), "estimator": "wls", "parameters": per["wls"], "estimators": per,
            "wall_s": runs["wall_s"], "jobs": runs["jobs"], "cpu_count": runs["cpu_count"],
            "load_average_1min_at_start": runs["load_average_1min_at_start"], "seeds": runs["seeds"],
            "mean_z2_spread_if_calibrated": float(np.sqrt(2.0 / runs["beta"].shape[0])), "per_trial": trials}


def length_study(model_params: Params, base: BaseParameters, plant_inverse_dynamics, plant: Params, motion, *,
                 lengths: Sequence[int] = LENGTHS, noise: Noise = Noise(), filt: Filter = Filter(),
                 seed: int = 0, known: dict[int, Any] | None = None) -> list[dict[str, Any]]:
    """σ (weighted least squares) per base parameter for each length, one experiment each (noise
    from ``seed + periods``), with σ·√(periods) to show the 1/√(length) law.

    Args:
        known: estimates already made, by number of periods (the identification experiment's own).
    """
    from .experiment import record

    out = []
    for periods in lengths:
        if known and periods in known:
            est = known[periods]
        else:
            exp = record(plant_inverse_dynamics, plant, motion, periods=periods, noise=noise, seed=seed + periods)
            W_b, tau, _ = base_regressor(model_params, base, exp.measured, filt=filt)
            est = weighted_least_squares(W_b, tau)
        out.append({"periods": int(periods), "duration_s": float(periods * motion.period), "samples": est.samples,
                    "sigma": dict(zip(base.names, map(float, est.sigma))),
                    "sigma_times_sqrt_periods": dict(zip(base.names, map(float, est.sigma * np.sqrt(periods))))})
    return out


__all__ = ["LENGTHS", "MC_ESTIMATORS", "length_study", "monte_carlo_summary", "run_trials", "summarise"]
