"""The sentences the documents quote from a control run (summary.json), computed from its numbers
so that their wording follows them (``tools/readme.py`` renders them into README.md and
docs/control.md; the tables: :mod:`.tables`). Markdown; the numbers by :mod:`icaro._numbers`.
"""

from __future__ import annotations

from typing import Any

from .._numbers import sig, slashed, value_range
from .._prose import and_list, measured_on
from .tables import name


def plant(s: dict[str, Any]) -> str:
    runs = [m for c in s["cases"].values() for m in c.values() if m.get("completed")]
    res = max(m["closure_residual_max"] for m in runs)
    h = s["plant_step_s"]
    ctrl = [f"`{c}`" for c in s.get("step_halving_controllers", [])]
    text = (f"- Plant: Pinocchio's constrained forward dynamics (`pin.constraintDynamics` on the tree with its two 6D "
            f"welds, Baumgarte-stabilised), integrated by RK4 with a {sig(1e3 * h)} ms step. ")
    if ctrl:
        text += (f"The runs of {and_list(ctrl)} are repeated on every case with a {sig(1e3 * h / 2)} ms step "
                 f"(`--step-check all`: every run): their RMS and max tracking errors change by at most "
                 f"{sig(s['step_halving_max_relative_change'])} (relative); ")
    text += (f"the weld residual stays below {sig(res)} m over every run. `--plant-engine mujoco` or `drake` puts the "
             "same robot in that engine instead, through the engine interface only "
             "(`icaro.control.plant.EnginePlant`: the engine's tree and the shared closed-chain algebra, RK4 on the "
             "sliders with the passive joints closed at every stage); the default, `pinocchio`, is the plant above.\n")
    return text


def gains(s: dict[str, Any]) -> str:
    g = s["gains"]
    m = g["decentralised_kp_n_m"][0] / g["omega_n_rad_s"] ** 2
    return (f"- One gain rule for all: closed-loop natural frequency {sig(g['natural_frequency_hz'])} Hz "
            f"(ω_n = {g['omega_n_rad_s']:.1f} rad/s), ζ = {sig(g['zeta'])}; computed torque k_p = ω_n², k_d = 2ζω_n; "
            "the decentralised controllers K_p,i = M_ii ω_n², K_d,i = 2ζω_n M_ii with M the paper model's mass matrix "
            f"at home ({m:.3g} kg).\n")


def findings(s: dict[str, Any]) -> str:
    same = {c: i["same_runs_as"] for c, i in s["case_info"].items() if i.get("same_runs_as")}
    text = ""
    for dup, orig in same.items():
        text += (f"`{dup}` is the {orig} motion with the study's sets already that case's (the crosses in the robot, "
                 f"not in the model), so its runs are the {orig}'s, computed once. ")
    sat = [(case, ctrl, m) for case, runs in s["cases"].items() if case not in same for ctrl, m in runs.items()
           if m.get("saturated_samples")]
    if sat:
        text += and_list([f"{name(ctrl)} saturates on {case} ({m['saturated_samples']} samples on motor"
                        f"{'s' if sum(f > 0 for f in m['saturation_fraction']) > 1 else ''} "
                        f"{and_list([str(k + 1) for k, f in enumerate(m['saturation_fraction']) if f > 0])})"
                        for case, ctrl, m in sat]) + "; no other run saturates. "
    else:
        text += "No run saturates. "
    ct = [m for case, runs in s["cases"].items() if case not in same for c, m in runs.items()
          if c == "computed_torque_full" and m.get("completed")]
    gap = s["gravity_gap_at_home"]
    if ct:
        text += (f"Full computed torque's errors, {value_range([m['rms_error_norm_m'] for m in ct], 2, 1e6)} µm over the "
                 f"cases ({value_range([x for m in ct for x in m['rms_error_m']], 2, 1e6)} µm per slider), are the crosses "
                 f"the paper's model neglects: their weight, {value_range(gap['force_n'], 2, 1)} N per motor, which computed "
                 f"torque turns into a static error M⁻¹ ΔG / ω_n² of {value_range(gap['static_error_m'], 2, 1e6)} µm per "
                 "slider (M at home; `summary.json`, `gravity_gap_at_home`). With the plant's own parameters in the "
                 "model, computed torque's error falls to the zero-order hold's share (`tests/test_control.py` derives "
                 "the bound and holds the error under it).")
    return text.strip() + "\n"


def cost(s: dict[str, Any]) -> str:
    t, runs = s["timing_s"], s.get("runs", {})
    cost = s["controller_cost_us"].get("computed_torque_full")
    period = 1.0 / s["rate_hz"]
    text = ""
    if cost is not None:
        text += (f"Cost and time: in this run the paper's model in the loop (computed torque, full, one state per call, "
                 f"{s['controller_backend']}) took {sig(cost)} µs per call (median), "
                 f"{sig(100 * cost * 1e-6 / period)} % of the {sig(1e3 * period)} ms period, with the study's other runs "
                 "beside it (`make bench` times the same call alone: the Performance page's table). ")
    if runs:
        text += (f"The whole study ({runs['reported']} case × controller runs, {runs['simulated']} simulated, "
                 f"{runs['step_halving']} of them again at half the step, CSVs, figures, report.html and report.pdf) "
                 f"took {sig(t['total'])} s ({sig(t['simulations'])} s of simulations on {t['jobs']} processes) "
                 f"{measured_on(s.get('machine'))}.")
    return text.strip() + "\n"


def step(s: dict[str, Any]) -> str:
    runs = [m for c in s["cases"].values() for m in c.values() if m.get("completed")]
    ctrl = and_list([f"`{c}`" for c in s.get("step_halving_controllers", [])]) if s.get("step_halving_controllers") else ""
    return (f"Halving the plant step changes the RMS and max errors of {ctrl or 'no run'} by at most "
            f"{sig(s['step_halving_max_relative_change'])} (relative); the weld residual stays below "
            f"{sig(max(m['closure_residual_max'] for m in runs))} m.\n")


def gains_default(s: dict[str, Any]) -> str:
    g = s["gains"]
    m = [kp / g["omega_n_rad_s"] ** 2 for kp in g["decentralised_kp_n_m"]]
    same = len({f"{x:.3g}" for x in m}) == 1
    return (f"With the default sets M̂_ii = {sig(m[0], 3) if same else ' / '.join(sig(x, 3) for x in m)} kg"
            f"{' on each axis' if same else ''}, so K_p,i = {slashed(g['decentralised_kp_n_m'][:1 if same else 3], 4)} N/m "
            f"and K_d,i = {slashed(g['decentralised_kd_n_s_m'][:1 if same else 3], 4)} N s/m (`summary.json`, `gains`).\n")


__all__ = ["cost", "findings", "gains", "gains_default", "plant", "step"]
