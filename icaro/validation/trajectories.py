"""Actuated-joint motions for the validation cases, generated analytically.

Every motion is written for the platform position p(t) (m, in {0}) with exact first and second
derivatives, then mapped to the actuated joints: the robot is "Cartesian" (docs/model.md section 2,
eqs 17-19: J_x = J_q = I), so q_a = p + c (1, 1, 1), qd_a = pd and qdd_a = pdd.

Public surface (each returns a :class:`Trajectory` ``(t, qa, qda, qdda)``, arrays (N,) and (N, 3),
SI units)::

    harmonic(params, amplitude, *, frequency=None, peak_speed=None, phase=0, center=None,
             duration, dt=None, samples=None)
    line(params, end, *, start=None, v_max, a_max, j_max, dt=None, samples=None)
    circle(params, *, radius, v_max, a_max, j_max=None, laps=1, center=None, start_angle=0,
           approach=True, dt=None, samples=None)
    constant_speed_circle(params, *, radius, speed, laps=1, center=None, start_angle=0,
                          dt=None, samples=None)

Every generator also takes ``max_samples`` (refuse a finer sampling) and ``first`` (keep only the
first instants of the sampling: a window of a long motion, computed alone).

``center``, ``start`` and ``end`` are platform positions p in {0}; None means home
(``params.workspace_center``). "Horizontal" is the plane perpendicular to gravity.

Every generator refuses, with a :class:`~icaro.errors.ReachError` naming the sample, a motion that
leaves the workspace cube (``params.workspace_bounds``) or whose passive strokes q_3 leave
``params.q3_range`` (the singularity margin, via :func:`icaro.paper.kinematics.check_reach`). Motor
limits (``params.max_speed``, ``params.max_force``) are not enforced here: the validation results
flag them.

Timing laws. Rest-to-rest moves use a piecewise-constant-jerk ("trapezoidal jerk", S-curve)
profile of the path abscissa s(t): jerk +-j_max, acceleration bounded by a_max and continuous,
speed bounded by v_max; with ``j_max = a_max**2 / v_max`` the acceleration phases are triangles
(the paper's "triangular profiles of acceleration", section 6). On a circle v_max and a_max bound
the path speed |s'| and the tangential acceleration |s''|; the normal acceleration s'^2 / r is set by
the geometry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, NamedTuple, Sequence

import numpy as np

from ..errors import InputError, ReachError
from .._resources import available_memory
from ..params import Params

__all__ = [
    "Trajectory",
    "ScurveProfile",
    "scurve",
    "harmonic",
    "line",
    "circle",
    "constant_speed_circle",
    "horizontal_basis",
    "sample_motion",
]

# A motion: t (N,) -> (p, pd, pdd), each (N, 3), m, m/s, m/s^2 in {0}; with its duration, s.
MotionFn = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]

# Positions may touch the cube's faces; this absorbs round-off only (m).
_BOUNDS_TOL = 1e-9


class Trajectory(NamedTuple):
    """Sampled actuated-joint motion: t (N,) s; qa (N, 3) m; qda (N, 3) m/s; qdda (N, 3) m/s^2."""

    t: np.ndarray
    qa: np.ndarray
    qda: np.ndarray
    qdda: np.ndarray


@dataclass(frozen=True)
class _Motion:
    duration: float
    fn: MotionFn

    def __call__(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.fn(t)


# --------------------------------------------------------------------------------------------
# Timing law: piecewise constant jerk
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ScurveProfile:
    """A rest-to-rest scalar timing law s(t) made of constant-jerk segments.

    Attributes:
        durations: s, one per segment (zero-length segments dropped).
        jerks: m/s^3, one per segment.
        length: m, s at the end.
        v_peak: m/s, the largest speed reached; a_peak: m/s^2, the largest |acceleration|.
    """

    durations: np.ndarray
    jerks: np.ndarray
    length: float
    v_peak: float
    a_peak: float

    @property
    def duration(self) -> float:
        return float(np.sum(self.durations))

    def __call__(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s, s', s'') at the times t (clipped to [0, duration]); vectorised over t."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        starts = np.concatenate(([0.0], np.cumsum(self.durations)[:-1]))
        # State at the start of each segment (a loop over the <= 7 segments, not over samples).
        n = len(self.durations)
        s0, v0, a0 = np.zeros(n), np.zeros(n), np.zeros(n)
        s, v, a = 0.0, 0.0, 0.0
        for k, (d, j) in enumerate(zip(self.durations, self.jerks)):
            s0[k], v0[k], a0[k] = s, v, a
            s, v, a = s + v * d + a * d**2 / 2 + j * d**3 / 6, v + a * d + j * d**2 / 2, a + j * d
        k = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, n - 1)
        tau = t - starts[k]
        j = self.jerks[k]
        acc = a0[k] + j * tau
        vel = v0[k] + a0[k] * tau + j * tau**2 / 2
        pos = s0[k] + v0[k] * tau + a0[k] * tau**2 / 2 + j * tau**3 / 6
        return pos, vel, acc


def scurve(length: float, *, v_max: float, a_max: float, j_max: float) -> ScurveProfile:
    """The fastest rest-to-rest move over ``length`` (m) with |s'| <= v_max, |s''| <= a_max and
    |s'''| <= j_max (the 7-segment trapezoidal-jerk profile; acceleration continuous).

    When the move is too short to reach v_max (or a_max) the peak speed (acceleration) is lowered
    so that the profile has no cruise (constant-acceleration) phase.
    """
    for name, value in (("length", length), ("v_max", v_max), ("a_max", a_max), ("j_max", j_max)):
        if not (math.isfinite(value) and value > 0):
            raise InputError(f"scurve: {name} must be a positive finite number, got {value}")
    try:
        return _scurve(float(length), float(v_max), float(a_max), float(j_max))
    except ArithmeticError:  # a square or a quotient of the bounds overflows or divides by zero
        raise InputError(f"scurve: the move over {length:g} m with v_max = {v_max:g}, a_max = {a_max:g}, "
                         f"j_max = {j_max:g} cannot be computed in floating point (overflow)") from None


def _scurve(length: float, v_max: float, a_max: float, j_max: float) -> ScurveProfile:
    v, a, j = v_max, a_max, j_max
    if v * j < a * a:  # v_max is reached before a_max: triangular acceleration
        a = math.sqrt(v * j)
    if v * (v / a + a / j) > length:  # no cruise: lower the peak speed
        v = a / 2 * (-(a / j) + math.sqrt((a / j) ** 2 + 4 * length / a))
        if v * j < a * a:  # not even a_max: triangular acceleration, no cruise
            a = (length * j * j / 2) ** (1 / 3)
            v = a * a / j
    tj = a / j
    ta = v / a - tj  # constant-acceleration time
    tv = (length - v * (v / a + a / j)) / v  # cruise time
    durations = np.array([tj, max(ta, 0.0), tj, max(tv, 0.0), tj, max(ta, 0.0), tj])
    jerks = np.array([j, 0.0, -j, 0.0, -j, 0.0, j])
    if not (np.all(np.isfinite(durations)) and math.isfinite(v) and math.isfinite(a)):
        raise InputError(f"scurve: the move over {length:g} m with v_max = {v_max:g}, a_max = {a_max:g}, "
                         f"j_max = {j_max:g} cannot be computed in floating point (overflow)")
    keep = durations > 1e-12
    if not np.any(keep):
        raise InputError(f"scurve: the move over {length:g} m with v_max = {v_max:g}, a_max = {a_max:g}, "
                         f"j_max = {j_max:g} lasts {float(np.sum(durations)):.3g} s, too short to sample")
    return ScurveProfile(durations[keep], jerks[keep], float(length), v, a)


# --------------------------------------------------------------------------------------------
# Paths
# --------------------------------------------------------------------------------------------


def horizontal_basis(params: Params) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(u, w, n): n the upward vertical -g/|g|, u and w an orthonormal basis of the horizontal
    plane (u the projection of x of {0}, w = n x u), all in {0}."""
    g = np.asarray(params.gravity, dtype=float)
    gn = np.linalg.norm(g)
    if gn == 0:
        raise InputError(f"{params.source}: key 'gravity.vector' is zero, so a horizontal circle (in the plane "
                         "perpendicular to gravity) is not defined; give a non-zero gravity")
    n = -g / gn
    seed = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = seed - (seed @ n) * n
    u /= np.linalg.norm(u)
    return u, np.cross(n, u), n


def _point(params: Params, value: Sequence[float] | np.ndarray | None, name: str) -> np.ndarray:
    if value is None:
        return np.array(params.workspace_center, dtype=float)
    a = np.asarray(value, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise InputError(f"{name}: expected 3 finite numbers (m, in {{0}}), got {value!r}")
    return a


def _vec3(value: float | Sequence[float], name: str) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected a number or 3 finite numbers, got {value!r}") from None
    if a.ndim == 0:
        a = np.full(3, float(a))
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise InputError(f"{name}: expected a number or 3 finite numbers, got {value!r}")
    return a


def _positive(value: float, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise InputError(f"{name}: expected a positive finite number, got {value!r}")
    return float(value)


def _line_motion(start: np.ndarray, end: np.ndarray, v_max: float, a_max: float, j_max: float) -> _Motion:
    d = end - start
    length = float(np.linalg.norm(d))
    if length == 0:
        raise InputError("line: start and end coincide")
    u = d / length
    prof = scurve(length, v_max=v_max, a_max=a_max, j_max=j_max)

    def fn(t):
        s, sd, sdd = prof(t)
        return start + s[:, None] * u, sd[:, None] * u, sdd[:, None] * u

    return _Motion(prof.duration, fn)


def _arc_motion(center, radius, u, w, start_angle, law: Callable, duration: float) -> _Motion:
    """Motion along a circle of ``radius`` in the plane (u, w) through ``center``; law(t) gives the
    arc length s and its derivatives."""

    def fn(t):
        s, sd, sdd = law(t)
        th = start_angle + s / radius
        c, sn = np.cos(th)[:, None], np.sin(th)[:, None]
        radial = c * u + sn * w  # unit vector from the centre
        tangent = -sn * u + c * w
        p = center + radius * radial
        pd = sd[:, None] * tangent
        pdd = sdd[:, None] * tangent - (sd**2 / radius)[:, None] * radial
        return p, pd, pdd

    return _Motion(duration, fn)


def _sequence(motions: Sequence[_Motion]) -> _Motion:
    """The motions one after the other; each must start where (and as) the previous ends."""
    ends = np.cumsum([m.duration for m in motions])
    starts = np.concatenate(([0.0], ends[:-1]))

    def fn(t):
        t = np.asarray(t, dtype=float)
        k = np.clip(np.searchsorted(ends, t, side="left"), 0, len(motions) - 1)
        p, pd, pdd = (np.empty((t.size, 3)) for _ in range(3))
        for i, m in enumerate(motions):  # a loop over the pieces, vectorised within each
            sel = k == i
            if np.any(sel):
                p[sel], pd[sel], pdd[sel] = m(t[sel] - starts[i])
        return p, pd, pdd

    return _Motion(float(ends[-1]), fn)


# --------------------------------------------------------------------------------------------
# Sampling and the refusals
# --------------------------------------------------------------------------------------------


MIN_SAMPLES = 100
"""The fewest instants a motion is sampled at: eq. 48 normalises by max_t |τ_r|, which a coarser
sampling misses (and a gate on two samples would say nothing)."""


def _times(duration: float, dt: float | None, samples: int | None, max_samples: int | None = None,
           first: int | None = None) -> np.ndarray:
    """The sampling instants over [0, duration]: n of them, or only the first ``first`` of those
    n (the same values, never the others: a window of a long motion costs the window only)."""
    if (dt is None) == (samples is None):
        raise InputError("give exactly one of dt (s) or samples (count) to sample a motion")
    if samples is not None:
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < MIN_SAMPLES:
            raise InputError(f"samples: expected an integer >= {MIN_SAMPLES}, got {samples!r}")
        n = int(samples)
        what = f"samples = {n}:"
    else:
        dt = _positive(dt, "dt")
        n_float = duration / dt  # may be inf (a tiny dt): then the count is "more than 1.8e308"
        if n_float + 1 < MIN_SAMPLES:
            raise InputError(f"dt = {dt:g} s gives {int(n_float) + 1} samples over {duration:.4g} s; expected at least "
                             f"{MIN_SAMPLES} (dt <= {duration / (MIN_SAMPLES - 1):.3g} s)")
        count = f"{n_float + 1:.3g}" if math.isfinite(n_float) else "more than 1.8e308"
        n = max(int(math.ceil(n_float - 1e-9)), 1) + 1 if n_float < 1e15 else None
        what = f"dt = {dt:g} s gives {count} samples over {duration:.4g} s;"
        if n is None:
            raise InputError(f"{what} at most {max_samples if max_samples is not None else 1e15:.3g} fit in this "
                             "machine's memory; use a larger dt or fewer samples")
    kept = n if first is None else max(1, min(int(first), n))
    if max_samples is not None and kept > max_samples:
        raise InputError(f"{what} at most {max_samples:.3g} fit in this machine's memory; "
                         "use a larger dt or fewer samples")
    if kept < n:  # np.linspace's own values: k * (duration / (n - 1))
        return np.arange(kept) * (duration / (n - 1))
    return np.linspace(0.0, duration, n)


def sample_motion(params: Params, motion: _Motion, *, dt: float | None = None,
                  samples: int | None = None,
                  max_samples: int | None = None, first: int | None = None) -> Trajectory:
    """Sample a platform motion, map it to the actuated joints, and refuse it when it leaves the
    workspace cube or the legs' reach (:class:`ReachError` naming the sample)."""
    from ..paper import kinematics  # the paper's kinematics, docs/model.md section 2

    if max_samples is None:  # at the very least, the trajectory's own ten columns must fit
        max_samples = int(0.5 * available_memory() / (10 * 8))
    if not (math.isfinite(motion.duration) and motion.duration > 0):
        raise InputError(f"the motion lasts {motion.duration!r} s; expected a positive finite duration")
    t = _times(motion.duration, dt, samples, max_samples, first)
    p, pd, pdd = motion(t)
    lo, hi = params.workspace_bounds
    out = (p < lo - _BOUNDS_TOL) | (p > hi + _BOUNDS_TOL)
    if np.any(out):
        k, axis = np.argwhere(out)[0]
        raise ReachError(
            f"sample {k} (t = {t[k]:.4g} s): platform position p_{'xyz'[axis]} = {p[k, axis]:.4f} m "
            f"leaves the workspace cube [{lo[axis]:.4f}, {hi[axis]:.4f}] m"
        )
    qa = kinematics.actuated_from_platform(params, p)
    kinematics.check_reach(params, qa)
    # J_x = J_q = I (eqs 17-19): the actuated rates are the platform's.
    return Trajectory(t, np.asarray(qa, dtype=float), pd, pdd)


# --------------------------------------------------------------------------------------------
# The generators
# --------------------------------------------------------------------------------------------


def harmonic(params: Params, amplitude: float | Sequence[float], *,
             frequency: float | Sequence[float] | None = None,
             peak_speed: float | Sequence[float] | None = None,
             phase: float | Sequence[float] = 0.0, center: Sequence[float] | None = None,
             duration: float, dt: float | None = None, samples: int | None = None,
                  max_samples: int | None = None, first: int | None = None) -> Trajectory:
    r"""Each slider harmonic at its own frequency (the paper's first simulation, Figs 8, 9):

    .. math:: p_i(t) = c_i + A_i \sin(\omega_i t + \varphi_i), \qquad \omega_i = 2\pi f_i

    with the exact derivatives. Give either ``frequency`` f_i (Hz) or ``peak_speed`` V_i (m/s),
    in which case omega_i = V_i / A_i. ``amplitude`` m, ``phase`` rad, ``duration`` s.
    """
    A = _vec3(amplitude, "amplitude")
    if np.any(A <= 0):
        raise InputError(f"amplitude: expected positive values (m), got {A.tolist()}")
    if (frequency is None) == (peak_speed is None):
        raise InputError("harmonic: give exactly one of frequency (Hz) or peak_speed (m/s)")
    if frequency is not None:
        omega = 2 * np.pi * _vec3(frequency, "frequency")
    else:
        omega = _vec3(peak_speed, "peak_speed") / A
    if np.any(omega <= 0):
        raise InputError("harmonic: frequencies / peak speeds must be positive")
    phi = _vec3(phase, "phase")
    c = _point(params, center, "center")

    def fn(t):
        arg = omega * t[:, None] + phi
        return c + A * np.sin(arg), A * omega * np.cos(arg), -A * omega**2 * np.sin(arg)

    return sample_motion(params, _Motion(_positive(duration, "duration"), fn), dt=dt, samples=samples,
                         max_samples=max_samples, first=first)


def line(params: Params, end: Sequence[float], *, start: Sequence[float] | None = None,
         v_max: float, a_max: float, j_max: float, dt: float | None = None,
         samples: int | None = None,
                  max_samples: int | None = None, first: int | None = None) -> Trajectory:
    """A rest-to-rest straight line from ``start`` (default home) to ``end`` (m, {0}) with the
    trapezoidal-jerk profile of :func:`scurve`: |pd| <= v_max, |pdd| <= a_max, acceleration
    continuous (the paper's line, Fig 10)."""
    p0, p1 = _point(params, start, "start"), _point(params, end, "end")
    m = _line_motion(p0, p1, _positive(v_max, "v_max"), _positive(a_max, "a_max"), _positive(j_max, "j_max"))
    return sample_motion(params, m, dt=dt, samples=samples, max_samples=max_samples, first=first)


def circle(params: Params, *, radius: float, v_max: float, a_max: float, j_max: float | None = None,
           laps: float = 1.0, center: Sequence[float] | None = None, start_angle: float = 0.0,
           approach: bool = True, dt: float | None = None, samples: int | None = None,
                  max_samples: int | None = None, first: int | None = None) -> Trajectory:
    """Home to a point of a horizontal circle, then rest-to-rest along ``laps`` turns of it (the
    paper's circle, Fig 11).

    Both moves use :func:`scurve` with the same bounds; ``j_max`` None gives triangular
    acceleration profiles (j_max = a_max^2 / v_max). On the circle v_max and a_max bound the path
    speed and the tangential acceleration. ``center`` (default home) m in {0}; ``start_angle`` rad
    from u of :func:`horizontal_basis`. ``approach`` False starts on the circle.
    """
    r = _positive(radius, "radius")
    v, a = _positive(v_max, "v_max"), _positive(a_max, "a_max")
    j = a * a / v if j_max is None else _positive(j_max, "j_max")
    c = _point(params, center, "center")
    u, w, _ = horizontal_basis(params)
    prof = scurve(2 * np.pi * r * _positive(laps, "laps"), v_max=v, a_max=a, j_max=j)
    arc = _arc_motion(c, r, u, w, float(start_angle), prof, prof.duration)
    pieces = [arc]
    if approach:
        home = np.array(params.workspace_center, dtype=float)
        on_circle = c + r * (np.cos(start_angle) * u + np.sin(start_angle) * w)
        if np.linalg.norm(on_circle - home) > 1e-12:
            pieces.insert(0, _line_motion(home, on_circle, v, a, j))
    return sample_motion(params, _sequence(pieces), dt=dt, samples=samples, max_samples=max_samples, first=first)


def constant_speed_circle(params: Params, *, radius: float, speed: float, laps: float = 1.0,
                          center: Sequence[float] | None = None, start_angle: float = 0.0,
                          dt: float | None = None, samples: int | None = None,
                  max_samples: int | None = None, first: int | None = None) -> Trajectory:
    """A horizontal circle run at constant ``speed`` (m/s) from the first sample, no ramps (the
    paper's fast circle, Figs 12, 13): s(t) = speed t, normal acceleration speed^2 / radius."""
    r, v = _positive(radius, "radius"), _positive(speed, "speed")
    c = _point(params, center, "center")
    u, w, _ = horizontal_basis(params)
    duration = 2 * np.pi * r * _positive(laps, "laps") / v

    def law(t):
        return v * t, np.full_like(t, v), np.zeros_like(t)

    return sample_motion(params, _arc_motion(c, r, u, w, float(start_angle), law, duration),
                         dt=dt, samples=samples, max_samples=max_samples, first=first)
