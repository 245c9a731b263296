"""summary.json of the control study, from the runs (:func:`summary_dict`)."""

from __future__ import annotations

import math
from dataclasses import asdict
from typing import Any, Sequence

import numpy as np

from ..params import Params
from .config import StudyConfig
from .metrics import RunOutput, claims, gravity_gap, model_terms, parameter_differences
from .plant import plant_description
from .references import CaseReference


def summary_dict(outputs: Sequence[RunOutput], refs: Sequence[CaseReference], cases: Sequence[Any],
                 controllers: Sequence[str], plant_params: Params, model_params: Params, config: StudyConfig,
                 meta: dict[str, Any], same_as: dict[str, str] | None = None) -> dict[str, Any]:
    """summary.json: ``{"cases": {case: {controller: metrics}}, "claims": [...], ...}`` (SI units).

    Per run (:func:`run_metrics`): ``rms_error_m``, ``max_error_m``, ``peak_force_n``,
    ``saturation_fraction`` (per slider), ``rms_error_norm_m``, ``platform_error_max_m``,
    ``compute_us``, ``closure_residual_max``, ``step_halving``, ``completed``, ``failure``.

    ``same_as``: case -> the earlier case whose runs it reports (:func:`run_study`); such a case
    is marked ``same_runs_as`` in ``case_info`` and not counted twice in the controllers' cost.
    """
    same_as = same_as or {}
    by = {(o.case, o.controller): o for o in outputs}
    info = {c.name: c for c in cases}
    summary_cases: dict[str, dict[str, Any]] = {}
    case_info: dict[str, Any] = {}
    for ref in refs:
        summary_cases[ref.name] = {ctrl: by[(ref.name, ctrl)].metrics for ctrl in controllers}
        c = info[ref.name]
        case_info[ref.name] = {"title": c.title, "file": str(c.path), "kind": c.kind,
                               "duration_s": float(ref.t[-1]), "full_duration_s": ref.full_duration_s,
                               "capped": bool(ref.t[-1] < ref.full_duration_s - 1e-9),
                               "samples": int(ref.t.size), "effective_rate_hz": 1.0 / float(ref.t[1] - ref.t[0]),
                               "plant_neglects": list(c.multibody_neglects),
                               "model_neglects": list(c.paper_model_neglects),
                               "model_terms_n": (case_info[same_as[ref.name]]["model_terms_n"] if ref.name in same_as
                                                 else model_terms(ref))}
        if ref.name in same_as:
            case_info[ref.name]["same_runs_as"] = same_as[ref.name]
    halving = [o.metrics.get("step_halving", {}) for o in outputs]
    changes = [max(h["rms_relative_change"], h["max_relative_change"]) for h in halving if "rms_relative_change" in h]
    costs = {ctrl: float(np.median([by[(r.name, ctrl)].metrics["compute_us"]["median"] for r in refs
                                    if r.name not in same_as and "compute_us" in by[(r.name, ctrl)].metrics]))
             for ctrl in controllers}
    period_us = 1e6 / config.rate_hz
    kp, kd = config.gains.decentralised(model_params)
    return {
        "plant_params": plant_params.source,
        "model_params": model_params.source,
        "plant": plant_description(config.plant_engine),
        "plant_engine": config.plant_engine,
        "controllers": list(controllers),
        "rate_hz": config.rate_hz,
        "gains": {"omega_n_rad_s": config.gains.omega_n, "natural_frequency_hz": config.gains.omega_n / (2 * math.pi),
                  "zeta": config.gains.zeta, "kp_1_s2": config.gains.kp, "kd_1_s": config.gains.kd,
                  "decentralised_kp_n_m": kp.tolist(), "decentralised_kd_n_s_m": kd.tolist(),
                  "rule": "same closed-loop omega_n and zeta for all: computed torque kp = omega_n^2, "
                          "kd = 2 zeta omega_n; decentralised Kp_i = M_ii(home) omega_n^2, "
                          "Kd_i = 2 zeta omega_n M_ii(home), M the paper model's on the model set"},
        "sensor": asdict(config.sensor),
        "max_force_n": plant_params.max_force,
        "plant_vs_model": parameter_differences(plant_params, model_params),
        "gravity_gap_at_home": gravity_gap(plant_params, model_params, config.gains),
        "plant_step_s": max((p / config.substeps(p) for p in (float(r.t[1] - r.t[0]) for r in refs)),
                            default=config.max_plant_step_s),
        "step_halving_max_relative_change": max(changes) if changes else None,
        "step_halving_controllers": (list(controllers) if config.step_check == "all" else
                                     [c for c in controllers if c in config.step_check]),
        "duration_cap_s": config.duration_cap_s,
        "controller_backend": config.controller_backend,
        "controller_cost_us": costs,
        "controller_cost_fraction_of_period": {k: v / period_us for k, v in costs.items()},
        "case_info": case_info,
        "cases": summary_cases,
        "claims": claims(summary_cases, case_info),
        **meta,
    }


__all__ = ["summary_dict"]
