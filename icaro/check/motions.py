r"""The motions ``icaro check`` runs a robot along: profiles of its independent coordinates.

A :class:`Motion` gives, at N instants t (s), the positions, velocities and accelerations of the
mechanism's independent coordinates (the motors, then the idle joints; rad or m, rad/s or m/s,
rad/s² or m/s²), shape (N, n_c) each. The dependent joints follow by closing the loops
(:func:`icaro.multibody.closed_chain.close_motion`, in each engine).

- :func:`harmonic`: motor k moves as :math:`q_k(t) = h_k + A_k \sin(\omega_k t)` about home h,
  with :math:`\omega_k = 2\pi f\,(1 + k/(2 n_m))` (the motors at different frequencies, so that
  their forces are not proportional), velocities and accelerations exact; the idle joints held at
  home. :math:`A_k` is ``amplitude`` times the motor's half range of limits (a motor without limits
  moves by ``amplitude`` rad or m).
- :func:`random_states`: independent states near home (positions within the same amplitudes,
  velocities within :math:`\omega A`, accelerations within :math:`\omega^2 A`), idle joints held; the
  samples carry no time (t is the sample index times 1 ms, only to order them).
- :func:`read_csv`: a CSV with the columns ``t``, ``q_<c>``, ``qd_<c>``, ``qdd_<c>`` for every
  coordinate c (extra columns are ignored).

Every profile is checked against the joint limits before any work (:func:`check_limits`); the
closed motion is checked again, every joint, once closed.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..errors import InputError
from ..multibody.mechanism import LIMIT_SLACK, Mechanism

DEFAULT_AMPLITUDE = 0.2
"""Fraction of each motor's half range of limits (rad or m where it has none)."""
DEFAULT_FREQUENCY = 0.5
"""Hz."""
DEFAULT_DURATION = 2.0
"""s."""
DEFAULT_SAMPLES = 201


class Motion(NamedTuple):
    """A motion of the independent coordinates (module docstring).

    Attributes:
        kind: ``harmonic``, ``random`` or ``csv``.
        t: s, (N,); q_c, qd_c, qdd_c: (N, n_c) in ``mechanism.coordinate_names`` order.
        timed: whether t is physical time (energy balance and the native forward path need it).
    """

    kind: str
    t: np.ndarray
    q_c: np.ndarray
    qd_c: np.ndarray
    qdd_c: np.ndarray
    timed: bool


def amplitudes(mechanism: Mechanism, amplitude: float) -> np.ndarray:
    """A_k for every motor (rad or m): ``amplitude`` times its half range, or ``amplitude`` itself."""
    return mechanism.half_spans(mechanism.structure.motors) * amplitude


def harmonic(mechanism: Mechanism, *, amplitude: float = DEFAULT_AMPLITUDE, frequency: float = DEFAULT_FREQUENCY,
             duration: float = DEFAULT_DURATION, samples: int = DEFAULT_SAMPLES) -> Motion:
    """The harmonic motion of the motors about home (module docstring), ``samples`` evenly over
    [0, ``duration``]."""
    t = np.linspace(0.0, duration, samples)
    motors = mechanism.structure.motors
    n_m = len(motors)
    A = amplitudes(mechanism, amplitude)
    w = 2 * math.pi * frequency * (1 + np.arange(n_m) / (2 * n_m))
    wt = np.outer(t, w)
    q, qd, qdd = mechanism.coordinate_motion(mechanism.home[motors] + A * np.sin(wt), A * w * np.cos(wt),
                                             -A * w**2 * np.sin(wt))
    return Motion("harmonic", t, q, qd, qdd, True)


def random_states(mechanism: Mechanism, *, amplitude: float = DEFAULT_AMPLITUDE,
                  frequency: float = DEFAULT_FREQUENCY, samples: int = DEFAULT_SAMPLES, seed: int = 0) -> Motion:
    """Independent random states near home (module docstring); the first is home at rest."""
    rng = np.random.default_rng(seed)
    motors = mechanism.structure.motors
    A = amplitudes(mechanism, amplitude)
    w = 2 * math.pi * frequency
    u = rng.uniform(-1.0, 1.0, size=(3, samples, len(motors)))
    u[:, 0] = 0.0
    q, qd, qdd = mechanism.coordinate_motion(mechanism.home[motors] + A * u[0], A * w * u[1], A * w**2 * u[2])
    return Motion("random", np.arange(samples) * 1e-3, q, qd, qdd, False)


def read_csv(path: str | Path, mechanism: Mechanism) -> Motion:
    """The motion of a CSV file (module docstring).

    Raises:
        InputError: naming the file: unreadable, a missing column, non-finite values, fewer than
            two samples, or times that do not increase.
    """
    import pandas as pd

    p = Path(path)
    try:
        frame = pd.read_csv(p)
    except (OSError, ValueError, UnicodeDecodeError) as exc:
        raise InputError(f"{p}: cannot read the motion CSV ({str(exc).splitlines()[0] if str(exc) else exc})") from None
    names = mechanism.coordinate_names
    needed = ["t"] + [f"{k}_{c}" for k in ("q", "qd", "qdd") for c in names]
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise InputError(f"{p}: column {missing[0]!r} is missing; expected t and q_<c>, qd_<c>, qdd_<c> for the "
                         f"coordinates {', '.join(names)}")
    try:
        data = frame[needed].to_numpy(dtype=float)
    except ValueError:
        raise InputError(f"{p}: expected numbers in the columns {', '.join(needed[:4])}...") from None
    if data.shape[0] < 2:
        raise InputError(f"{p}: expected at least two samples, got {data.shape[0]}")
    bad = np.argwhere(~np.isfinite(data))
    if bad.size:
        raise InputError(f"{p}: sample {bad[0, 0]}: column {needed[bad[0, 1]]!r} is not a finite number")
    t = data[:, 0]
    if not np.all(np.diff(t) > 0):
        k = int(np.argmax(~(np.diff(t) > 0)))
        raise InputError(f"{p}: t must increase; sample {k + 1} (t = {t[k + 1]:g}) does not")
    n = len(names)
    return Motion("csv", t, data[:, 1:1 + n], data[:, 1 + n:1 + 2 * n], data[:, 1 + 2 * n:], True)


def check_limits(mechanism: Mechanism, motion: Motion, q_full: np.ndarray | None = None) -> None:
    """Refuse a motion that leaves the joint limits: the coordinates of ``motion`` (before any
    work), or every joint of the closed motion ``q_full`` (N, nv).

    Raises:
        InputError: naming the joint, the sample, its time and the limits.
    """
    lo, hi = mechanism.limits()
    names = mechanism.joint_names
    if q_full is None:
        idx, q = mechanism.structure.coordinates, motion.q_c
    else:
        idx, q = np.arange(mechanism.nv), q_full
    low, high = lo[idx], hi[idx]
    below = ~np.isnan(low) & (q < low - LIMIT_SLACK)
    above = ~np.isnan(high) & (q > high + LIMIT_SLACK)
    out = below | above
    if out.any():
        k, j = (int(x) for x in np.argwhere(out)[0])
        what = "motion" if q_full is None else "closed motion"
        raise InputError(f"the {what} leaves the joint limits: {names[idx[j]]} = {q[k, j]:.6g} at sample {k} "
                         f"(t = {motion.t[k]:.6g} s), limits [{low[j]:.6g}, {high[j]:.6g}]{amplitude_hint(motion)}")


def amplitude_hint(motion: Motion) -> str:
    """What to append to a refusal of ``motion`` (out of the limits, near a singularity): the advice
    of a smaller ``--amplitude`` for the motions icaro makes, nothing for a CSV (the user's own)."""
    return "" if motion.kind == "csv" else "; try a smaller --amplitude"


__all__ = ["DEFAULT_AMPLITUDE", "DEFAULT_DURATION", "DEFAULT_FREQUENCY", "DEFAULT_SAMPLES", "Motion", "amplitude_hint",
           "amplitudes", "check_limits", "harmonic", "random_states", "read_csv"]
