r"""Forward dynamics, cross-validated: each model's forces drive the other model's simulation.

For a case and an engine, over the first :data:`WINDOW_S` seconds of the case's motion
q_a*(t) (m, in {0}):

1. **paper → engine**: the paper model's forces τ_m(t) = M q̈_a* + V + G (eq. 47) along the
   prescribed motion, applied open loop to the engine's ``simulate`` from the prescribed initial
   state. Reported: the sliders' largest deviation from the prescribed motion per axis,
   max_t |q_a(t) − q_a*(t)| (m), the engine's closure residual over the run (max |r|, m / rad),
   and the energy balance max_t |E(t) − E(0) − W(t)| (J), W(t) = ∫ τ·q̇_a dt (the motors' work,
   see :func:`_energy_balance`), E the kinetic + potential energy of the simulated state (the paper model's energy
   functions of (q_a, q̇_a), on the engine's parameter set), also as a fraction of ∫|τ·q̇_a| dt.
2. **engine → paper**: the engine's closed-chain inverse dynamics τ_e(t) along the prescribed
   motion, fed to the paper model's :func:`icaro.paper.simulate`. Reported: the same deviation and
   energy balance.

Both simulations use the step :data:`STEP_S`, and every force is sampled on the grid of the RK4
stages (spacing STEP_S / 2, the case resampled there), so an RK4 integrator sees the exact forces
of both models at its stages; between grid points (an engine that asks elsewhere) the forces are
interpolated linearly.

The gate: the exact pair
------------------------
Pinocchio (``pin.constraintDynamics``, RK4 on the tree) and the paper model (RK4 on q_a) solve the
same ODE exactly but for the integrator, so on a gated case both directions must keep the sliders
within :data:`GATE_M` of the prescribed motion. Why 1 µm at STEP_S = 1 ms over WINDOW_S = 0.5 s:

- Smooth forces (the harmonic and constant-speed cases): RK4's global error is about
  W h⁴ max|q^{(5)}| / 2880 (the classical error constant); with |q^{(5)}| ≤ A ω⁵ ≈ 60 m/s⁵ for the
  harmonic case it is ~1e-14 m (measured: 4e-14 m, and 16 times less per halving of h).
- The rest-to-rest cases (line, circle) use a trapezoidal-jerk law: τ(t) has a kink wherever the
  jerk switches, and across a kink RK4 is only Simpson's rule on a function with a jump Δj in its
  derivative, which costs at most Δj h² / 24 of velocity per switch. Over the window the open-loop
  robot is a double integrator to within 0.5 % (measured on every case: a velocity error δv gives
  at most 1.005 δv t of position), so the position error stays below n_s Δj h² W / 24. With the
  largest per-slider jerk jump of the cases (the line's j_max = 7 m/s³ along (1, −1, 1)/√3, 4.0
  m/s³ per slider), n_s = 4 switches allowed for (the line has 3 within the window, at t = 0,
  0.2 and 0.43 s) and W = 0.5 s: 4 · 4.0 · (1e-3)² / 24 · 0.5 ≈ 3.4e-7 m (measured: 1.9e-9 m on the line, 1.4e-9 m on
  the circle, and halving h halves it).

So 1 µm is three times the worst-case integrator bound and 500 times the largest error seen, while
a real model difference is far larger: a 5 % heavier link 2 moves the sliders by 4 mm within 0.2 s
and 24 mm within the window (the tests hold it). MuJoCo (stiff soft welds) and Drake (discrete
SAP, compliant welds, first order in h) are reported, not gated.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from .. import icaro_robot, paper
from ..errors import IcaroError
from ..multibody import REFERENCE_ENGINE
from ..multibody.registry import info
from ..params import Params
from .cases import Case
from .trajectories import MIN_SAMPLES, Trajectory

STEP_S = 1e-3
"""s, the step of every forward simulation (RK4 for Pinocchio, MuJoCo and the paper model; the
discrete SAP step for Drake)."""

WINDOW_S = 0.5
"""s, the simulated window: the first WINDOW_S of each case (the whole case if shorter)."""

GATE_M = 1e-6
"""m, the bound on the sliders' deviation of the exact pair (Pinocchio and the paper model), both
directions, on gated cases (module docstring)."""

GATED_ENGINES = (REFERENCE_ENGINE,)
"""The engines whose forward cross-validation is gated (the exact one); the others are reported."""


@dataclass
class Grid:
    """The prescribed motion on the RK4 stage grid: ``motion`` sampled at spacing ``step / 2``
    over the whole case, of which only the first ``2 * steps + 1`` samples (the window) are kept."""

    motion: Trajectory
    step: float
    steps: int

    @property
    def window(self) -> Trajectory:
        """The grid's samples within the window (spacing step / 2)."""
        n = 2 * self.steps + 1
        return Trajectory(*(x[:n] for x in self.motion))

    @property
    def at_steps(self) -> Trajectory:
        """The prescribed motion at the simulation's samples t_k = k step."""
        n = 2 * self.steps + 1
        return Trajectory(*(x[:n:2] for x in self.motion))


def stage_grid(case: Case, params: Params, *, step: float = STEP_S, window: float = WINDOW_S) -> Grid:
    """The case's motion resampled on a grid of spacing ≈ step / 2 that ends at its last instant,
    of which the window alone is computed (about 2 window / step + 1 samples, whatever the case's length).

    The step is adjusted (by less than one part in 2 × duration / step) so that the grid covers the
    case exactly; the window is rounded to a whole number of steps.
    """
    duration = float(case.trajectory(params, samples=MIN_SAMPLES).t[-1])
    intervals = max(MIN_SAMPLES, 2 * int(round(duration / step)))
    h = 2.0 * duration / intervals
    steps = max(1, min(intervals // 2, int(round(min(window, duration) / h))))
    # Only the window's 2 steps + 1 instants of the grid are computed: a case of hours costs the
    # window alone (its samples are those of the whole grid, np.linspace's values).
    motion = case.trajectory(params, samples=intervals + 1, first=2 * steps + 1)
    return Grid(motion, h, steps)


def _forces_of_t(t_grid: np.ndarray, tau: np.ndarray) -> Callable[[float, np.ndarray, np.ndarray], np.ndarray]:
    """An open-loop ``tau_of_t``: exact on the grid, linear in between (see the module docstring)."""
    cols = [np.ascontiguousarray(tau[:, i]) for i in range(3)]

    def tau_of_t(t: float, qa: np.ndarray, qda: np.ndarray) -> np.ndarray:
        return np.array([np.interp(t, t_grid, c) for c in cols])

    return tau_of_t


def _energy_balance(params: Params, t: np.ndarray, qa: np.ndarray, qda: np.ndarray, tau: np.ndarray, *,
                    held: bool = False) -> tuple[float, float]:
    """(max_k |E_k − E_0 − W_k| in J, the same over the energy the motors exchange, ∫|τ·q̇_a| dt).

    E from the paper model's energy functions (kinetic + potential) of the simulated sliders. W_k,
    the motors' work: for forces held over each step (``held``), Σ_j τ_j · (q_{j+1} − q_j), exact;
    otherwise the composite Simpson rule on the power over pairs of steps (fourth order, so the
    quadrature stays below the integrators' own error), at the even samples. The normaliser does
    not vanish when the net work does (a horizontal circle).
    """
    if held:
        dw = np.sum(tau[:-1] * np.diff(qa, axis=0), axis=1)
        W, gross, idx = np.concatenate(([0.0], np.cumsum(dw))), float(np.sum(np.abs(dw))), slice(None)
    else:
        n = len(t) - (len(t) + 1) % 2  # an odd number of samples: whole pairs of steps
        power = np.sum(tau[:n] * qda[:n], axis=1)
        h = np.diff(t[:n:2]) / 2.0
        W = np.concatenate(([0.0], np.cumsum(h / 3.0 * (power[:-2:2] + 4.0 * power[1::2] + power[2::2]))))
        gross = float(np.sum(h / 3.0 * (np.abs(power[:-2:2]) + 4.0 * np.abs(power[1::2]) + np.abs(power[2::2]))))
        idx = slice(0, n, 2)
    E = (paper.kinetic_energy(params, qa[idx], qda[idx]) + paper.potential_energy(params, qa[idx]))
    miss = float(np.max(np.abs(E - E[0] - W)))
    return miss, miss / gross if gross > 0 else float("inf")


def _deviation(sim_qa: np.ndarray, ref_qa: np.ndarray) -> list[float]:
    n = min(len(sim_qa), len(ref_qa))
    return np.max(np.abs(sim_qa[:n] - ref_qa[:n]), axis=0).tolist()


def engine_from_paper(name: str, grid: Grid, paper_params: Params, engine_params: Params) -> dict[str, Any]:
    """Direction 1 (module docstring): the paper model's τ(t) open loop into the engine's simulate."""
    eng = icaro_robot.engine(name)
    win = grid.window
    tau = np.asarray(paper.inverse_dynamics(paper_params, win.qa, win.qda, win.qdda).total)
    t0 = time.perf_counter()
    sim = eng.simulate(engine_params, win.qa[0], win.qda[0], _forces_of_t(win.t, tau), grid.step,
                       grid.steps * grid.step)
    seconds = time.perf_counter() - t0
    miss, rel = _energy_balance(engine_params, sim.t, sim.qa, sim.qda, sim.tau, held=info(name).held_force)
    res = np.asarray(sim.residual, dtype=float)
    return {
        "max_deviation_m": _deviation(sim.qa, grid.at_steps.qa),
        "closure_residual_max": float(np.max(res)),
        "closure_residual_drift": float(res[-1] - res[0]),
        "energy_balance_J": miss,
        "energy_balance_rel": rel,
        "us_per_step": seconds / grid.steps * 1e6,
    }


def paper_from_engine(name: str, grid: Grid, paper_params: Params, engine_params: Params) -> dict[str, Any]:
    """Direction 2: the engine's inverse dynamics τ(t) into the paper model's simulate."""
    eng = icaro_robot.engine(name)
    win = grid.window
    tau = np.asarray(eng.inverse_dynamics(engine_params, win.qa, win.qda, win.qdda), dtype=float)
    sim = paper.simulate(paper_params, win.qa[0], win.qda[0], _forces_of_t(win.t, tau), grid.step,
                         grid.steps * grid.step)
    miss, rel = _energy_balance(paper_params, sim.t, sim.qa, sim.qda, sim.tau)
    return {"max_deviation_m": _deviation(sim.qa, grid.at_steps.qa), "energy_balance_J": miss,
            "energy_balance_rel": rel}


def cross_validate(name: str, grid: Grid, paper_params: Params, engine_params: Params, *,
                   gated: bool) -> dict[str, Any]:
    """Both directions for one engine, as its entry of a case's ``"forward"`` in summary.json.

    Keys: those of :func:`engine_from_paper` (paper → engine), ``"paper_from_engine"`` (engine →
    paper), ``"step_s"``, ``"window_s"``, ``"gated"`` (this engine on a gated case is the exact
    pair), ``"tolerance_m"`` (:data:`GATE_M`), ``"within_tolerance"`` (both directions within it; reported
    for every engine, binding for the gated ones) and ``"error"`` (a simulation that failed, e.g.
    left the workspace: then ``"within_tolerance"`` is false).
    """
    out: dict[str, Any] = {"step_s": grid.step, "window_s": grid.steps * grid.step,
                           "gated": bool(gated and name in GATED_ENGINES), "tolerance_m": GATE_M}
    try:
        out.update(engine_from_paper(name, grid, paper_params, engine_params))
        out["paper_from_engine"] = paper_from_engine(name, grid, paper_params, engine_params)
    except IcaroError as exc:
        out["error"] = str(exc)
        out["within_tolerance"] = False
        return out
    worst = max(max(out["max_deviation_m"]), max(out["paper_from_engine"]["max_deviation_m"]))
    out["within_tolerance"] = bool(np.isfinite(worst) and worst <= GATE_M)
    return out
