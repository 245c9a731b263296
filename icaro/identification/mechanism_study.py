r"""Identification of any closed chain loaded by :func:`icaro.multibody.mechanism.load_mechanism`.

The regressor through the closure: along a closed motion (q, v, v̇ of every joint, from the
independent coordinates q_c by :func:`icaro.multibody.closed_chain.close_motion`), Pinocchio's
joint-torque regressor of the spanning tree, τ_tree = Y(q, v, v̇) π
(:func:`icaro.multibody.pinocchio.tree.joint_torque_regressor`, ten parameters per joint body,
π the URDF's inertias), projected onto the coordinates by the closure's null basis N (v = N q̇_c):

.. math:: \tau_c = N^\top \tau_{tree} = N^\top Y(q, v, \dot v)\,\pi = Y_c\,\pi,
          \qquad N_{coordinates} = 1,\quad N_{dependent} = -J_d^{-1} J_{r,c},

the rows of the motors kept (the motors are what is measured; idle coordinates are held still).
On a tree robot (no closure) N = 1 and Y_c is Pinocchio's own regressor. Then, as for I.Ca.Ro.:

1. base parameters (:func:`.base.base_parameters`) of Y_c stacked over :data:`STATES` random
   closed states (the coordinates uniform within :data:`RANGE` of each joint's half-range about
   home, or ±:data:`RANGE` rad/m without limits; rates ±1, accelerations ±5, SI), checked on a
   tree robot against the rank of Pinocchio's plain ``computeJointTorqueRegressor`` on random states;
2. an exciting motion on the motors: a Fourier series (:class:`.excitation.FourierMotion`, period
   :data:`PERIOD`, :data:`HARMONICS` harmonics) about home, the best of :data:`CANDIDATES` random
   ones for the base regressor's condition number, its amplitudes within :data:`RANGE`;
3. the experiment on an engine: Pinocchio's ``rnea`` (through the closure's
   :func:`~icaro.multibody.closed_chain.inverse_dynamics`) on a "true" robot, the URDF's bodies
   changed (:func:`true_parameters`), noisy motor positions and forces at 1 kHz, the states
   estimated by the filter and closed again, and the three estimators of :mod:`.estimators`,
   the URDF's values as the prior;
4. validation on a second motion, and a Monte-Carlo over noise draws (``--trials``).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..errors import ClosureError, InputError
from .base import base_parameters
from .excitation import FourierMotion
from .experiment import Filter, estimate_states

STATES = 300
"""Random closed states of the stacked regressor that fixes the base parameters."""
RANGE = 0.4
"""Fraction of each coordinate's half-range (about home) that states and motions stay within."""
PERIOD = 2.0
"""s, the exciting motion's period (harmonics up to 1.5 Hz: a small robot needs faster motions
than I.Ca.Ro.'s 6 s for its inertial forces to stand out of gravity's)."""
FILTER = Filter(window=101, order=4)
"""The state filter: 0.1 s at 1 kHz (relative gain error of the second derivative about 6e-5 at
1.5 Hz, scaling I.Ca.Ro.'s measured 4e-5 at 0.67 Hz with 201 samples as (f · window)⁴)."""
HARMONICS = 3
"""Harmonics of the exciting motion."""
CANDIDATES = 6
"""Random exciting motions tried; the best condition number is kept."""
RATE = 1000.0
"""Hz, sampling."""
PARAMETERS = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
"""Names of the ten parameters of a body (Pinocchio's order, :data:`icaro.multibody.pinocchio.tree.REGRESSOR_PARAMETERS`)."""


def _mechanism_parts(mechanism):
    from ..multibody.pinocchio.tree import load_tree, regressor_bodies  # the regressor is Pinocchio's own

    tree = load_tree(mechanism.description)
    bodies = regressor_bodies(tree)
    names = tuple(f"{p}_{b}" for b in bodies for p in PARAMETERS)
    slices = [(b, slice(10 * k, 10 * k + 10)) for k, b in enumerate(bodies)]
    return tree, names, slices


def half_ranges(mechanism) -> np.ndarray:
    """Half of :data:`RANGE` × each coordinate's limits span, rad or m (``RANGE`` where none)."""
    return RANGE * mechanism.half_spans(mechanism.structure.coordinates)


def motor_regressor(tree, structure, motion) -> np.ndarray:
    """Y_c of the module docstring along a :class:`~icaro.multibody.closed_chain.ClosedMotion`, motor
    rows: (N, n_motors, 10 nv)."""
    from ..multibody.closed_chain import project_to_coordinates
    from ..multibody.pinocchio.tree import joint_torque_regressor

    s = structure
    n = motion.q.shape[0]
    # The engine's regressor sample by sample; the projection (the closed chain's N^T) over every sample at once.
    Y = np.array([joint_torque_regressor(tree, motion.q[k], motion.v[k], motion.a[k]) for k in range(n)]
                 ).reshape(n, s.nv, 10 * s.nv)
    return project_to_coordinates(s, motion, Y, len(s.motors))


def random_closed_states(mechanism, tree, n: int, seed: int):
    """n closed states, each from home (:data:`STATES`' law in the module docstring): the first n
    of 4n random candidates that close."""
    from ..multibody import closed_chain as cc

    s = mechanism.structure
    # Every candidate drawn up front, (q_c, q̇_c, q̈_c) of each in turn: the numbers drawing them one at a
    # time gives (uniform(a, b) is a + (b - a) random()).
    u = np.random.default_rng(seed).random((4 * n, 3, s.mobility))
    q_c = mechanism.home[s.coordinates] + (-1 + 2 * u[:, 0]) * half_ranges(mechanism)
    qd_c, qdd_c = -1 + 2 * u[:, 1], -5 + 10 * u[:, 2]
    try:  # the first n all close (the usual case): one call, each sample's Newton from home
        return cc.close_motion(tree, s, mechanism.home, q_c[:n], qd_c[:n], qdd_c[:n],
                               guesses=np.tile(mechanism.home, (n, 1)))
    except ClosureError:
        pass
    kept = []
    for k in range(4 * n):
        try:
            kept.append(cc.close_motion(tree, s, mechanism.home, q_c[k:k + 1], qd_c[k:k + 1], qdd_c[k:k + 1]))
        except ClosureError:
            continue
        if len(kept) == n:
            break
    if len(kept) < n:
        raise InputError(f"{mechanism.description.source}: only {len(kept)} of {4 * n} random states about home "
                         f"close; expected {n}")
    fields = cc.ClosedMotion._fields[:-1]  # tau_tree: not asked for
    return cc.ClosedMotion(*(np.concatenate([getattr(m, f) for m in kept]) for f in fields))


def plain_tree_rank(urdf: Path, gravity, n: int, seed: int) -> dict[str, Any]:
    """Pinocchio's own serial count for a tree robot: the rank (same tolerance) of
    ``pin.computeJointTorqueRegressor`` stacked over n random states of the URDF's model."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf))
    model.gravity.linear = np.asarray(gravity, dtype=float)
    data = model.createData()
    rng = np.random.default_rng(seed)
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    Ys = []
    for _ in range(n):
        q = rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi))
        Ys.append(pin.computeJointTorqueRegressor(model, data, q, rng.uniform(-1, 1, model.nv),
                                                  rng.uniform(-5, 5, model.nv)).copy())
    names = tuple(f"p{k}" for k in range(10 * (model.njoints - 1)))
    bp = base_parameters(np.array(Ys), names)
    return {"rank": bp.rank, "states": n, "gap": list(bp.gap), "nv": model.nv}


def fourier_candidates(mechanism, n_motors: int, seed: int) -> list[FourierMotion]:
    """Random Fourier motions of the motors about home within :data:`RANGE` (module docstring)."""
    half = half_ranges(mechanism)[:n_motors]
    rng = np.random.default_rng(seed)
    w = 2 * np.pi / PERIOD
    k = np.arange(1, HARMONICS + 1)
    out = []
    for _ in range(CANDIDATES):
        a, b = rng.normal(size=(n_motors, HARMONICS)), rng.normal(size=(n_motors, HARMONICS))
        # The position amplitude of each motor at most its half-range: Σ_k |(a_k, b_k)| / (k ω) ≤ half.
        amp = np.sum(np.hypot(a, b) / (k * w), axis=1)
        scale = (half / amp)[:, None]
        out.append(FourierMotion(mechanism.home[mechanism.structure.motors].copy(), a * scale, b * scale, PERIOD))
    return out


def true_parameters(prior: np.ndarray, slices, seed: int) -> np.ndarray:
    """The "true" robot: every body of the URDF with mass × U(0.9, 1.1), centre of mass moved by
    N(0, 2 mm) per axis and inertia about it × U(0.9, 1.1) (a body stays physical)."""
    import pinocchio as pin

    rng = np.random.default_rng(seed)
    out = prior.copy()
    for _, s in slices:
        I = pin.Inertia.FromDynamicParameters(prior[s])
        if I.mass <= 0:
            continue
        new = pin.Inertia(I.mass * rng.uniform(0.9, 1.1), I.lever + rng.normal(0, 0.002, 3),
                          I.inertia * rng.uniform(0.9, 1.1))
        out[s] = np.array(new.toDynamicParameters())
    return out


def _plant_tree(mechanism, pi: np.ndarray):
    """A second Pinocchio tree of the robot whose bodies carry π (the plant, never the model)."""
    import pinocchio as pin
    from ..multibody.pinocchio.tree import PinocchioModel, PinocchioTree

    compiled = PinocchioModel(mechanism.description)  # its own, not the cached one: π written before any use
    model = compiled.model
    for k, name in enumerate(mechanism.description.joint_names):
        model.inertias[model.getJointId(name)] = pin.Inertia.FromDynamicParameters(pi[10 * k:10 * k + 10])
    return PinocchioTree(compiled)


def run_mechanism_study(urdf: str | Path, closures: str | Path | None = None, *, seed: int = 0, periods: int = 3,
                        trials: int = 4, progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """The study of the module docstring; returns the summary (``summary.json``).

    Raises:
        IcaroError (DescriptionError, ClosureError, InputError): a robot that cannot be loaded,
            assembled, or moved about home.
    """
    from ..multibody import closed_chain as cc
    from ..multibody.mechanism import load_mechanism
    from .consistent import determined_by_data
    from .estimators import estimate_all, summary_rows
    from .excitation import condition_number
    from .experiment import Noise, weighted_least_squares
    from .monte_carlo import summarise

    say = progress or (lambda _m: None)
    t0 = time.perf_counter()
    mech = load_mechanism(urdf, closures)
    s = mech.structure
    n_m = len(s.motors)
    tree, names, slices = _mechanism_parts(mech)
    prior = tree.dynamic_parameters()
    say(f"{mech.name}: {mech.nv} joints, {s.rows} closure rows of rank {s.rank}, {n_m} motors, "
        f"{len(s.idle)} idle")

    # 1. base parameters through the closure
    states = random_closed_states(mech, tree, STATES, seed)
    W = motor_regressor(tree, s, states)
    base = base_parameters(W, names)
    tau_check = cc.inverse_dynamics(tree, s, states).tau[:, :n_m]
    regressor_error = float(np.max(np.abs(W @ prior - tau_check)) / max(float(np.max(np.abs(tau_check))), 1e-300))
    say(f"base parameters: rank {base.rank} of {len(names)} (Y_c pi against the closed inverse dynamics: "
        f"{regressor_error:.2g} relative)")
    tree_check = None
    if s.rows == 0:
        tree_check = plain_tree_rank(Path(urdf), mech.description.gravity, STATES, seed + 1)
        tree_check["same_rank"] = tree_check["rank"] == base.rank
        say(f"tree robot: Pinocchio's plain regressor rank {tree_check['rank']}")

    # 2. exciting motion on the motors
    t_grid = np.arange(60) * (PERIOD / 60)
    best = None
    for m in fourier_candidates(mech, n_m, seed + 2):
        try:
            cm = cc.close_motion(tree, s, mech.home, *mech.coordinate_motion(*m(t_grid)))
        except ClosureError:  # a candidate that does not close (or passes a singularity) is skipped
            continue
        c = condition_number(base, motor_regressor(tree, s, cm))
        if best is None or c < best[1]:
            best = (m, c)
    if best is None:
        raise InputError(f"{mech.description.source}: no exciting motion about home closes")
    motion, cond = best
    say(f"excitation: condition number {cond:.3g}")

    # 3. experiment on the plant
    true = true_parameters(prior, slices, seed + 3)
    plant = _plant_tree(mech, true)
    n1 = int(round(PERIOD * RATE))
    t = np.arange(n1 * periods) / RATE
    q_m, qd_m, qdd_m = motion(t)
    exact_motion = cc.close_motion(tree, s, mech.home, *mech.coordinate_motion(q_m, qd_m, qdd_m))
    tau_exact = cc.inverse_dynamics(plant, s, exact_motion).tau[:, :n_m]
    scale = np.max(np.abs(tau_exact), axis=0)
    noise = Noise(force=float(0.005 * np.max(scale)), position=1e-5)
    beta_true, beta_prior = base.values(true), base.values(prior)

    def estimate(seed_k: int, q_all=q_m, tau_all=tau_exact):
        rng = np.random.default_rng(seed_k)
        q_meas = q_all + rng.normal(0.0, noise.position, q_all.shape)
        tau_meas = tau_all + rng.normal(0.0, noise.force, tau_all.shape)
        q, qd, qdd, keep = estimate_states(t[:q_all.shape[0]], q_meas, FILTER)
        cm = cc.close_motion(tree, s, exact_motion.q[np.flatnonzero(keep)[0]],
                             *mech.coordinate_motion(q[keep], qd[keep], qdd[keep]))
        return base.columns(motor_regressor(tree, s, cm)), tau_meas[keep]

    W_b, tau_used = estimate(seed + 7)
    results = estimate_all(W_b, tau_used, base, slices, prior)
    estimators = summary_rows(base, results, names, prior, beta_true)
    say("estimators: " + ", ".join(f"{n} max |err|/sigma {max(abs(x) for x in e['error_over_sigma']):.2f}, "
                                   f"realisable {e['all_bodies_realisable']}" for n, e in estimators.items()))

    # 4. validation on another random motion (one period, the first of another seed's that closes),
    # and the Monte-Carlo over noise draws
    validation: dict[str, Any] = {}
    for m in fourier_candidates(mech, n_m, seed + 5):
        try:
            q2, qd2, qdd2 = m(t[:n1])
            vm = cc.close_motion(tree, s, mech.home, *mech.coordinate_motion(q2, qd2, qdd2))
        except ClosureError:  # as for the exciting motion's candidates
            continue
        tau2 = cc.inverse_dynamics(plant, s, vm).tau[:, :n_m]
        W2, tau2_meas = estimate(seed + 11, q2, tau2)
        for name, beta in [("prior", beta_prior)] + [(n, r.beta) for n, r in results.items()]:
            e = tau2_meas - W2 @ beta
            validation[name] = {"rms": np.sqrt(np.mean(e**2, axis=0)).tolist(), "max": np.max(np.abs(e), axis=0).tolist()}
        break
    betas, sigmas = [], []
    for k in range(trials):
        Wk, tk = estimate(seed + 1000 + k)
        e = weighted_least_squares(Wk, tk)
        betas.append(e.beta), sigmas.append(e.sigma)
    mc = {"trials": trials, "estimator": "wls",
          "parameters": summarise(base.names, beta_true, np.array(betas), np.array(sigmas))}

    rows = [{"name": n, "combination": base.combinations[k], "true": float(beta_true[k]),
             "identified": float(results["wls"].beta[k]), "sigma": float(results["wls"].sigma[k]),
             "reference": float(beta_prior[k])} for k, n in enumerate(base.names)]
    return {
        "robot": mech.name, "urdf": str(urdf), "joints": mech.nv, "closure_rows": s.rows, "closure_rank": s.rank,
        "motors": list(mech.motor_names), "idle": list(mech.idle_names), "standard_parameters": len(names),
        "rank": base.rank, "rank_gap": list(base.gap), "regressor_check_relative": regressor_error,
        "tree_check": tree_check, "base_parameters": rows,
        "standard_parameters_determined": determined_by_data(base.K, names),
        "excitation": {**motion.as_dict(), "condition_number": cond, "periods_recorded": periods},
        "noise": {"force": noise.force, "position": noise.position},
        "estimators": estimators, "validation": {"motion_2": validation}, "monte_carlo": mc,
        "timing_s": {"total": time.perf_counter() - t0},
    }


__all__ = ["motor_regressor", "plain_tree_rank", "random_closed_states", "run_mechanism_study", "true_parameters"]


def format_robot_table(summary: dict[str, Any]) -> str:
    """The terminal summary of a robot's identification (< 100 columns)."""
    s = summary
    lines = [f"{s['robot']}: {s['joints']} joints, closure rows {s['closure_rows']} (rank {s['closure_rank']}), "
             f"motors {', '.join(s['motors'])}; rank {s['rank']} of {s['standard_parameters']} standard parameters"]
    if s["tree_check"] is not None:
        lines.append(f"tree robot: Pinocchio's plain regressor rank {s['tree_check']['rank']} "
                     f"(same: {s['tree_check']['same_rank']})")
    lines.append(f"{'base parameter':<22} {'true':>11} {'wls':>11} {'sigma':>9} {'pc_wls':>11}")
    pc = s["estimators"]["pc_wls"]["base_parameters"]
    for r, p in zip(s["base_parameters"], pc):
        lines.append(f"{r['name'][:22]:<22} {r['true']:>11.5g} {r['identified']:>11.5g} {r['sigma']:>9.2g} "
                     f"{p['value']:>11.5g}")
    for name, e in s["estimators"].items():
        lines.append(f"{name:<7} max |err|/sigma {max(abs(z) for z in e['error_over_sigma']):.2f}, every body "
                     f"realisable: {e['all_bodies_realisable']}")
    v = s["validation"]["motion_2"]
    if v:
        lines.append("validation RMS, max over motors: " + ", ".join(f"{k} {max(x['rms']):.3g}" for k, x in v.items()))
    z2 = [r["mean_z2"] for r in s["monte_carlo"]["parameters"]]
    lines.append(f"monte carlo ({s['monte_carlo']['trials']} trials, wls): mean z^2 {min(z2):.3g} to {max(z2):.3g}")
    return "\n".join(lines)


def write_robot_study(folder: Any, summary: dict[str, Any]) -> None:
    """summary.json and base_parameters.csv of a robot's identification (no HTML/PDF report):
    :func:`.study.write_summary`, the files of I.Ca.Ro.'s study."""
    from .study import write_summary

    write_summary(folder, summary)


__all__ += ["format_robot_table", "write_robot_study"]
