r"""The identification experiment: a plant standing in for the robot, noisy measurements, least squares.

The plant is the Pinocchio engine (:mod:`icaro.icaro_robot.pinocchio`) on a "true" parameter set the
identification never reads: its inverse dynamics along the exciting motion gives the motor forces.
The identification sees only sampled positions and forces, both noisy (:class:`Noise`), and the
geometry and gravity of its own parameter set; velocities and accelerations are estimated from the
noisy positions (:func:`estimate_states`), never taken from the simulator.

Estimator: weighted least squares on the base regressor, τ = W_b β + ε, weights 1/σ_i per motor:

.. math:: \hat\beta = (W_b^\top \Sigma^{-1} W_b)^{-1} W_b^\top \Sigma^{-1} \tau, \qquad
          \mathrm{cov}\,\hat\beta = (W_b^\top \Sigma^{-1} W_b)^{-1},

Σ = diag(σ̂_i²) estimated from the residual of an ordinary least-squares pass, per motor (so
σ̂_i also carries the regressor's error from the estimated velocities and accelerations). σ of
each base parameter is the square root of the diagonal of the covariance.

The ordinary least squares beside it (:func:`ordinary_least_squares`) weights every motor alike.
Neither enforces physical consistency; :mod:`.consistent` does (every body's pseudo-inertia ⪰ 0),
and :mod:`.estimators` sets the three side by side. Two necessary conditions are also checked here
(:func:`consistency`): the translating mass β(m_slider_R) > 0 and β(Ixx_link1_R) > 0.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np
import scipy.signal

from .._numbers import fmt_bytes
from .._resources import available_memory
from ..errors import InputError
from ..params import Params
from ..paper.regressor import regressor_total
from .base import BaseParameters
from .excitation import FourierMotion

SAMPLE_RATE = 1000.0
"""Hz, the controller's sampling of positions and forces."""

BYTES_PER_SAMPLE = 2048
"""Memory the study needs per recorded sample: measured at about 0.9 KiB (peak resident memory of
``icaro identify`` at 3 and 12 periods), doubled."""


@dataclass(frozen=True)
class Noise:
    """Measurement noise, white and Gaussian (standard deviations).

    Attributes:
        force: N, on each motor force: 2 N, about 0.5 % of the motors' 420 N (a force estimated
            from the motor current through a calibrated force constant).
        position: m, on each slider position: 5 µm (a linear encoder of 1 µm resolution with
            electrical noise and mounting vibration; conservative).
    """

    force: float = 2.0
    position: float = 5e-6


@dataclass(frozen=True)
class Filter:
    """Savitzky-Golay estimation of q, q̇, q̈ from the noisy positions (``scipy.signal.savgol_filter``).

    A local polynomial of degree ``order`` fitted over ``window`` samples (0.2 s at 1 kHz),
    differentiated analytically; zero phase. At the excitation's highest harmonic (0.67 Hz) the
    relative gain error is 4e-5 on the second derivative and 6e-5 on the first (measured on a
    sine at 1 kHz; 3e-3 and 5e-3 at 2 Hz). Half a window at each end of the record is
    dropped (the fit is one-sided there).
    """

    window: int = 201
    order: int = 4


def with_cross_mass(params: Params, mass: float) -> Params:
    """``params`` with U-joint crosses of ``mass`` kg: the set's own cross shape, its inertia scaled
    with the mass, or a point mass at {C}'s origin when the set has no cross (the cross only
    translates, ω = 0: neither its inertia nor its first moment does any work on the motors)."""
    c = params.body("cross")
    inertia = c.inertia * (mass / c.mass) if c.mass > 0 else np.zeros((3, 3))
    com = c.com if c.mass > 0 else np.zeros(3)
    return params.with_body("cross", mass=mass, com=com, inertia=inertia)


def plant_params(reference: Params) -> Params:
    """The default "true" robot: the reference set changed the way a real I.Ca.Ro. would differ.

    - slider: +5 % mass (carriage bolts, cable chain); inertia scaled alike;
    - link 1: +3 % mass, centre of mass moved by (+2, -3, +4) mm in {A}, +4 % inertia;
    - link 2: -2 % mass, centre of mass moved by (+5, -4, +10) mm in {B}, +3 % inertia;
    - U-joint crosses: 0.40 kg each instead of 0.254 (the steel cross with its four needle
      bearings and caps), inertia scaled with the mass (:func:`with_cross_mass`);
    - platform: a 2.0 kg payload, a 0.1 m cube whose centre is 0.05 m along the platform's normal
      (the vertical (1,1,1)/√3) above p, added to the platform by the parallel-axis theorem.
    """
    b = reference.bodies
    out = reference
    s = b["slider"]
    out = out.with_body("slider", mass=1.05 * s.mass, inertia=1.05 * s.inertia)
    l1 = b["link1"]
    out = out.with_body("link1", mass=1.03 * l1.mass, com=l1.com + np.array([0.002, -0.003, 0.004]),
                        inertia=1.04 * l1.inertia)
    l2 = b["link2"]
    out = out.with_body("link2", mass=0.98 * l2.mass, com=l2.com + np.array([0.005, -0.004, 0.010]),
                        inertia=1.03 * l2.inertia)
    out = with_cross_mass(out, 0.40)
    p = b["platform"]
    m_load, side = 2.0, 0.1
    r_load = 0.05 * np.ones(3) / np.sqrt(3.0)
    m = p.mass + m_load
    com = (p.mass * p.com + m_load * r_load) / m
    I = np.zeros((3, 3))
    for mass, r, I_own in ((p.mass, p.com, p.inertia), (m_load, r_load, m_load * side**2 / 6 * np.eye(3))):
        d = r - com
        I += I_own + mass * (d @ d * np.eye(3) - np.outer(d, d))
    out = out.with_body("platform", mass=m, com=com, inertia=I)
    return replace(out, source=f"{reference.source} made a real robot (identification.experiment.plant_params): "
                                "+5 % slider, +3 %/-2 % links with moved centres, 0.40 kg crosses, 2.0 kg payload")


def boundary_plant(reference: Params) -> Params:
    r"""A robot at the edge of physical consistency, to show what the consistent estimator repairs.

    On I.Ca.Ro. the base parameters β = (M, h_1y, h_1z, I_R, h_2y, h_2z) (``m_slider_R``, ``my_link1``,
    ``mz_link1``, ``Ixx_link1_R``, ``my_link2``, ``mz_link2``) are realisable exactly when M > 0 and

    .. math:: I_R \ge (|h_1| + \sqrt 3\,|h_2|)^2 / M

    (h_b = (h_y, h_z) of link b; each link needs I_xx ≥ |h_b|²/m_b, the slider, crosses and platform
    only take mass, and the bound is least with all of M in the links, split as m_2/m_1 = |h_2|/(√3|h_1|)).
    Equality holds for point-mass links with |c_1| = |c_2|/√3 and massless other bodies. This plant
    is that, but for 10 g on the slider and 1 g on each cross and the platform (the engine needs
    mass there): links 1 and 2 point masses of the reference set's masses, link 2's centre of mass
    the reference one's, link 1's at (0.01, c_2y, c_2z)/√3 m. Its β lies about 1.4e-3 kg m² of I_R
    inside the boundary; a short noisy experiment often lands outside.
    """
    out = reference.with_body("slider", mass=0.01, com=np.zeros(3), inertia=np.zeros((3, 3)))
    for name in ("cross", "platform"):
        out = out.with_body(name, mass=0.001, com=np.zeros(3), inertia=np.zeros((3, 3)))
    c2 = reference.body("link2").com
    out = out.with_body("link2", inertia=np.zeros((3, 3)))
    out = out.with_body("link1", com=np.array([0.01, c2[1], c2[2]]) / np.sqrt(3.0), inertia=np.zeros((3, 3)))
    return replace(out, source=f"{reference.source} at the edge of physical consistency "
                               "(identification.experiment.boundary_plant)")


class Record(NamedTuple):
    """Sampled data of one experiment: t (N,) s; qa (N, 3) m; tau (N, 3) N."""

    t: np.ndarray
    qa: np.ndarray
    tau: np.ndarray


class Experiment(NamedTuple):
    """A recorded experiment: the measurements the identification sees, and the exact signals.

    Attributes:
        measured: noisy positions and forces.
        exact: the exact positions and plant forces (for the noise-free test and the figures).
        qda, qdda: the exact velocities and accelerations (m/s, m/s²), never used by the estimator
            but in the noise-free check.
    """

    measured: Record
    exact: Record
    qda: np.ndarray
    qdda: np.ndarray


def check_length(periods: int, period: float, rate: float = SAMPLE_RATE) -> None:
    """Refuse, before any work, an experiment that has no period or would not fit in the memory.

    Raises:
        InputError: naming ``periods``, with the sample count and what fits.
    """
    if periods < 1:
        raise InputError(f"argument 'periods': expected at least 1, got {periods}")
    n = int(round(period * rate)) * periods
    budget = int(0.6 * available_memory() / BYTES_PER_SAMPLE)
    if n > budget:
        raise InputError(f"argument 'periods': {periods} periods of {period:g} s at {rate:g} Hz are {n:.3g} samples; "
                         f"at most {budget:.3g} fit in this machine's memory (about {fmt_bytes(BYTES_PER_SAMPLE)} each)")


def record(plant_inverse_dynamics, plant: Params, motion: FourierMotion, *, periods: int,
           noise: Noise = Noise(), seed: int = 0, rate: float = SAMPLE_RATE) -> Experiment:
    """Run the exciting motion on the plant for ``periods`` periods and sample it at ``rate``.

    The plant's forces are its inverse dynamics along the exact motion (the plant follows the
    motion perfectly; the controller is not modelled). The motion is periodic, so the plant's
    forces over one period are computed once and repeat; the noise is drawn afresh for every sample.

    Args:
        plant_inverse_dynamics: ``(params, qa, qda, qdda) -> tau``, the engine's inverse dynamics.
        periods: number of periods recorded (≥ 1).
    """
    check_length(periods, motion.period, rate)
    n1 = int(round(motion.period * rate))
    t1 = np.arange(n1) / rate
    q1, qd1, qdd1 = motion(t1)
    tau1 = np.asarray(plant_inverse_dynamics(plant, q1, qd1, qdd1))
    t = np.arange(n1 * periods) / rate
    q, qd, qdd, tau = (np.tile(x, (periods, 1)) for x in (q1, qd1, qdd1, tau1))
    exact = Record(t, q, tau)
    return Experiment(measure(exact, noise, seed), exact, qd, qdd)


def measure(exact: Record, noise: Noise = Noise(), seed: int = 0) -> Record:
    """The measurements of an exact record: white Gaussian noise of ``noise`` on every position
    and force sample, drawn from ``seed`` (positions first, then forces)."""
    rng = np.random.default_rng(seed)
    q, tau = exact.qa, exact.tau
    return Record(exact.t, q + rng.normal(0.0, noise.position, q.shape), tau + rng.normal(0.0, noise.force, tau.shape))


def record_trajectory(plant_inverse_dynamics, plant: Params, t: np.ndarray, qa: np.ndarray, qda: np.ndarray,
                      qdda: np.ndarray, *, noise: Noise = Noise(), seed: int = 0) -> Experiment:
    """:func:`record` for any sampled motion (a validation case sampled at :data:`SAMPLE_RATE`)."""
    qa, qda, qdda = (np.asarray(x, dtype=float) for x in (qa, qda, qdda))
    exact = Record(np.asarray(t, dtype=float), qa, np.asarray(plant_inverse_dynamics(plant, qa, qda, qdda)))
    return Experiment(measure(exact, noise, seed), exact, qda, qdda)


def estimate_states(t: np.ndarray, qa: np.ndarray, filt: Filter = Filter()
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """q̂, q̂̇, q̂̈ from sampled positions by :class:`Filter`, and the mask of samples kept.

    Returns:
        (qa, qda, qdda, keep): the first three (N, 3) in m, m/s, m/s²; ``keep`` (N,) bool drops half
        a window at each end.
    """
    dt = float(t[1] - t[0])
    if qa.shape[0] < 2 * filt.window:
        raise InputError(f"argument 'qa': {qa.shape[0]} samples, expected at least {2 * filt.window}")
    est = [scipy.signal.savgol_filter(qa, filt.window, filt.order, deriv=d, delta=dt, axis=0) for d in (0, 1, 2)]
    keep = np.zeros(qa.shape[0], dtype=bool)
    h = filt.window // 2
    keep[h:qa.shape[0] - h] = True
    return est[0], est[1], est[2], keep


class Estimate(NamedTuple):
    """Weighted least-squares estimate of the base parameters.

    Attributes:
        beta: identified base parameters, (r,).
        sigma: their standard deviations, (r,).
        covariance: (r, r).
        residual_rms: N, per motor, RMS of the weighted fit's residual (the weights' σ̂_i come from
            the ordinary pass's residual, with its degrees of freedom).
        samples: number of samples used.
        fitted: N, the fit's forces W_b β̂ on the samples used, (samples, 3).
        used: which samples of the record were used, bool (N_record,) (the filter drops the ends).
    """

    beta: np.ndarray
    sigma: np.ndarray
    covariance: np.ndarray
    residual_rms: np.ndarray
    samples: int
    fitted: np.ndarray
    used: np.ndarray


def weighted_least_squares(W_b: np.ndarray, tau: np.ndarray) -> Estimate:
    """The estimator of the module docstring; W_b (N, m, r), tau (N, m) for m motors (3 here)."""
    N, m, r = W_b.shape
    A = W_b.reshape(-1, r)
    y = tau.reshape(-1)
    beta0 = np.linalg.lstsq(A, y, rcond=None)[0]
    res = (y - A @ beta0).reshape(N, m)
    sig = np.sqrt(np.sum(res**2, axis=0) / (N - r / m))
    # Noise-free data fit to round-off: a floor far below any real noise keeps the weights finite
    # (they then fall back to equal ones, which is what such data call for).
    sig = np.maximum(sig, 1e-12 * max(float(np.max(np.abs(tau))), 1.0))
    w = np.tile(1.0 / sig, N)
    Aw, yw = A * w[:, None], y * w
    beta = np.linalg.lstsq(Aw, yw, rcond=None)[0]
    cov = np.linalg.inv(Aw.T @ Aw)
    fitted = (A @ beta).reshape(N, m)
    res = tau - fitted
    return Estimate(beta, np.sqrt(np.diag(cov)), cov, np.sqrt(np.mean(res**2, axis=0)), N, fitted,
                    np.ones(N, dtype=bool))


def ordinary_least_squares(W_b: np.ndarray, tau: np.ndarray) -> Estimate:
    r"""Ordinary least squares, every motor weighted alike; W_b (N, 3, r), tau (N, 3).

    .. math:: \hat\beta = (W_b^\top W_b)^{-1} W_b^\top \tau, \qquad
              \mathrm{cov}\,\hat\beta = s^2 (W_b^\top W_b)^{-1},\quad s^2 = \frac{\|\tau - W_b\hat\beta\|^2}{3N - r},

    s² the pooled residual variance (one noise level for the three motors).
    """
    N, m, r = W_b.shape
    A = W_b.reshape(-1, r)
    y = tau.reshape(-1)
    beta = np.linalg.lstsq(A, y, rcond=None)[0]
    fitted = (A @ beta).reshape(N, m)
    res = tau - fitted
    s2 = max(float(np.sum(res**2)) / (A.shape[0] - r), (1e-12 * max(float(np.max(np.abs(tau))), 1.0)) ** 2)
    cov = s2 * np.linalg.inv(A.T @ A)
    return Estimate(beta, np.sqrt(np.diag(cov)), cov, np.sqrt(np.mean(res**2, axis=0)), N, fitted,
                    np.ones(N, dtype=bool))


def base_regressor(model_params: Params, base: BaseParameters, data: Record, *, filt: Filter = Filter(),
                   states: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The base regressor on the estimated states and the forces it must explain.

    Returns:
        (W_b, tau, keep): (M, 3, r) on the kept samples, (M, 3) N, and the mask of kept samples (N,).
    """
    if states is None:
        q, qd, qdd, keep = estimate_states(data.t, data.qa, filt)
    else:
        q, qd, qdd = states
        keep = np.ones(q.shape[0], dtype=bool)
    Y = regressor_total(model_params, q[keep], qd[keep], qdd[keep])
    return base.columns(Y), data.tau[keep], keep


def identify(model_params: Params, base: BaseParameters, data: Record, *, filt: Filter = Filter(),
             states: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None) -> Estimate:
    """Identify the base parameters from a record (weighted least squares).

    Args:
        model_params: the identification's parameter set; only its geometry and gravity are used.
        data: positions and forces.
        states: exact (qa, qda, qdda) to use instead of the filter's estimates (the noise-free check).
    """
    W_b, tau, keep = base_regressor(model_params, base, data, filt=filt, states=states)
    return weighted_least_squares(W_b, tau)._replace(used=keep)


def consistency(base: BaseParameters, beta: np.ndarray) -> dict[str, bool]:
    """The necessary conditions of the module docstring, by base-parameter name."""
    out = {}
    for name in ("m_slider_R", "Ixx_link1_R"):
        if name in base.names:
            out[f"{name} > 0"] = bool(beta[base.names.index(name)] > 0)
    return out


__all__ = ["Estimate", "Experiment", "Filter", "Noise", "Record", "SAMPLE_RATE", "base_regressor", "boundary_plant",
           "consistency",
           "estimate_states", "identify", "measure", "ordinary_least_squares", "plant_params", "record",
           "record_trajectory", "weighted_least_squares", "with_cross_mass"]
