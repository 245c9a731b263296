r"""The error-controlled integration of a closed chain through the shared algebra, in one engine.

The state is :math:`y = (q_c, \dot q_c, W)`: the independent coordinates (the mechanism's motors
then idle joints), their rates, and the work W of the applied forces. At every evaluation of
:math:`\dot y` the dependent joints are closed by Newton from the last closed configuration
(:func:`~icaro.multibody.closed_chain.close`, to
:data:`~icaro.multibody.closed_chain.ASSEMBLY_TOLERANCE`: the loops never drift open), the force
function is called on the full state, and
:func:`~icaro.multibody.closed_chain.state_dynamics` gives
:math:`(N^\top M N)\,\ddot q_c = N^\top(\tau - b - M\dot v_0)`; :math:`\dot W = \tau^\top v`, the
power of the applied forces (gravity's is in the potential energy U; the closure forces do no work,
:math:`v^\top J_c^\top\lambda = 0`). So :math:`T + U - W` is constant along the exact motion, and
its drift measures the integration alone, to the tolerances asked for.

The integrator is SciPy's (``scipy.integrate``): ``DOP853`` (Dormand–Prince 8(5,3), explicit,
error-controlled, efficient at the tight tolerances a cross-check needs) by default, ``Radau``
(implicit Runge–Kutta of order 5, L-stable) with ``stiff`` (stiff springs); a well-kept,
documented implementation of both, rather than one of icaro's own. It is driven step by step
(``OdeSolver.step``) so that the steps are counted and timed, the outputs sampled on a fixed grid
from each step's dense output, the events located, and a failure mid-run keeps the steps before it.

Events (the run stops there, the reason naming the time): a joint leaves its limits (the
smallest margin ``min(q − lower, upper − q)`` crosses −:data:`~icaro.multibody.mechanism.LIMIT_SLACK`),
the closure's condition number ‖J_d‖₁‖J_d⁻¹‖₁ crosses ``max_condition`` (a singular passage), or
Newton cannot close the loops. The crossing time is found by Brent's method on the step's dense
output (to 1e-12 s).
"""

from __future__ import annotations

import math
import time
from typing import Callable, NamedTuple

import numpy as np
import scipy.integrate
import scipy.optimize

from ..errors import ClosureError, InputError
from ..multibody import closed_chain as cc
from ..multibody.closed_chain.structure import _dependent_inverses
from ..multibody.mechanism import LIMIT_SLACK, Mechanism
from ..multibody.tree import TreeModel
from .forces import ForceFunction, State

METHODS = {False: "DOP853", True: "Radau"}
"""The SciPy method: explicit by default, implicit with ``stiff``."""

DEFAULT_RTOL = 1e-9
DEFAULT_ATOL = 1e-11
"""Relative and absolute tolerances of the integrator's local error (per component of y: rad, m,
rad/s, m/s, J)."""

EVENT_TIME_TOLERANCE = 1e-12
"""s: the bracket within which an event's time is located."""

ENERGY_FLOOR_LENGTH = 1e-9
"""m: the energy scale of a motion is at least the work of lifting the whole robot by this height
(:meth:`Integration.energy_scale`), so that a robot at rest is not judged on round-off."""

SMOOTH_RESIDUAL = 1e-14
"""m, rad: above this max |r| after :func:`~icaro.multibody.closed_chain.close` (which stops below
1e-12), each evaluation takes one more Newton step (quadratic: to round-off), so that the closed
q_d is a function of q_c to some 1e-14 whatever Newton started from: the integrator's error
estimate then sees the motion, not where the previous evaluation left Newton."""

MAX_STEPS = 20000
"""Accepted steps after which a run stops (its step size collapsed: a stiff or ill-conditioned
system, e.g. light bodies spinning idle about their axes; some 100 s of wall time at the test
robots' few ms per step)."""


class Integration(NamedTuple):
    """A simulated motion, K samples on the output grid (a run stopped by an event ends before it).

    Attributes:
        t: (K,) s. q, v, a: (K, nv) joint positions, velocities, accelerations, description order.
        tau: (K, nv) the applied generalised forces. jt_lambda: (K, nv) the closures' generalised
            force J_cᵀλ (M v̇ + b = τ + J_cᵀλ). lam: (K, m) λ of least norm per closure row.
        residual: (K,) max |r| of the closure (m, rad). condition: (K,) ‖J_d‖₁‖J_d⁻¹‖₁.
        kinetic, potential, work: (K,) T = ½vᵀMv, U (the engine's), W (the applied forces' work), J.
        steps: accepted integration steps; evaluations: evaluations of ẏ; seconds: wall time of
            the integration (the steps, not the output's post-processing).
        stop: why the run stopped before the end (naming the time), or None.
        method, rtol, atol: the integrator's settings.
        energy_floor: J, the smallest energy scale: the robot's mass times |g| times
            :data:`ENERGY_FLOOR_LENGTH` (lifting it that high), 1e-300 without gravity or mass.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    jt_lambda: np.ndarray
    lam: np.ndarray
    residual: np.ndarray
    condition: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    work: np.ndarray
    steps: int
    evaluations: int
    seconds: float
    stop: str | None
    method: str
    rtol: float
    atol: float
    energy_floor: float = 1e-300

    @property
    def energy(self) -> np.ndarray:
        """T + U, J."""
        return self.kinetic + self.potential

    def energy_scale(self) -> float:
        """The energy scale of the motion, J (:func:`energy_scale`)."""
        return energy_scale(self.kinetic, self.potential, self.work, self.energy_floor)

    def energy_balance(self) -> float:
        """max_t |T + U − (T₀ + U₀) − W| / :meth:`energy_scale` (exact: 0; :func:`energy_balance`)."""
        return energy_balance(self.kinetic, self.potential, self.work, self.energy_floor)


def energy_scale(kinetic: np.ndarray, potential: np.ndarray, work: np.ndarray, floor: float) -> float:
    """The energy scale of a motion, J: the largest of max T, max |U − U₀|, max |W| and ``floor`` (a
    robot that stays still has round-off for its energies)."""
    return max(float(np.max(kinetic)), float(np.max(np.abs(potential - potential[0]))), float(np.max(np.abs(work))),
               floor)


def energy_balance(kinetic: np.ndarray, potential: np.ndarray, work: np.ndarray, floor: float) -> float:
    """max_t |T + U − (T₀ + U₀) − W| / :func:`energy_scale`: the energy the integration made or lost, relative."""
    e = kinetic + potential - kinetic[0] - potential[0] - work
    return float(np.max(np.abs(e))) / energy_scale(kinetic, potential, work, floor)


class _Evaluation(NamedTuple):
    q: np.ndarray
    J: np.ndarray
    residual: float
    dyn: cc.StateDynamics
    tau: np.ndarray


class _System:
    """ẏ of the closed chain in one engine (module docstring), with the last evaluation kept."""

    def __init__(self, tree: TreeModel, mechanism: Mechanism, q0: np.ndarray, forces: ForceFunction) -> None:
        self.tree, self.s, self.forces = tree, mechanism.structure, forces
        self.q = np.array(q0, dtype=float)
        self.n = self.s.mobility
        self.evaluations = 0
        self._last: tuple[float, bytes, _Evaluation] | None = None

    def evaluate(self, t: float, y: np.ndarray) -> _Evaluation:
        key = y.tobytes()
        if self._last is not None and self._last[0] == t and self._last[1] == key:
            return self._last[2]
        n = self.n
        where = f" (t = {t:.9g} s)"
        q, J, res = cc.close(self.tree, self.s, self.q, y[:n], where=where)
        if self.s.rank and res > SMOOTH_RESIDUAL:  # one more Newton step: q_d smooth in q_c, whatever the start
            step = np.linalg.solve(self.s.dependent_block(J), self.tree.residual(q)[self.s.independent_rows])
            q = q.copy()
            q[self.s.dependent] -= step
            r, J = self.tree.closure(q)
            res = float(np.max(np.abs(r)))
        self.q = q
        # the forces see the velocities completed from the coordinates' rates
        v = cc.complete_velocity(J, self.s, y[n:2 * n]) if self.s.rank else y[n:2 * n].copy()
        tau = self.forces(State(t, q, v, self.tree))
        dyn = cc.state_dynamics(self.tree, self.s, q, J, y[n:2 * n], tau, where=where)
        self.evaluations += 1
        ev = _Evaluation(q, J, res, dyn, tau)
        self._last = (t, key, ev)
        return ev

    def __call__(self, t: float, y: np.ndarray) -> np.ndarray:
        ev = self.evaluate(t, y)
        n = self.n
        out = np.empty(2 * n + 1)
        out[:n] = y[n:2 * n]
        out[n:2 * n] = ev.dyn.qdd_c
        out[2 * n] = float(ev.tau @ ev.dyn.v)
        return out


def _limit_margin(q: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[float, int]:
    """(smallest margin + LIMIT_SLACK, the joint) over the joints with limits (inf, -1 without any)."""
    margin = np.minimum(np.where(np.isnan(lo), np.inf, q - lo), np.where(np.isnan(hi), np.inf, hi - q))
    k = int(np.argmin(margin)) if margin.size else -1
    return (float(margin[k]) + LIMIT_SLACK, k) if k >= 0 else (math.inf, -1)


def integrate(tree: TreeModel, mechanism: Mechanism, q0: np.ndarray, qd_c0: np.ndarray, forces: ForceFunction,
              t_out: np.ndarray, *, rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL, stiff: bool = False,
              limits: bool = True, max_condition: float = cc.SINGULAR_CONDITION, max_steps: int = MAX_STEPS,
              progress: Callable[[str], None] | None = None) -> Integration:
    """Integrate the closed chain from the assembled ``q0`` (nv,) with coordinate rates ``qd_c0``
    (n_c,) over ``t_out`` (K,, increasing, from 0), sampled there (module docstring).

    ``forces``: a checked force function (:func:`.forces.checked`): its bad input propagates as
    :class:`~icaro.errors.InputError`. ``limits``: stop when a joint leaves its limits;
    ``max_steps``: stop after that many accepted steps (:data:`MAX_STEPS`).

    Raises:
        InputError: a force function's bad result; ClosureError: the initial state does not close.
    """
    s = mechanism.structure
    n = s.mobility
    t_out = np.asarray(t_out, dtype=float)
    system = _System(tree, mechanism, q0, forces)
    lo, hi = mechanism.limits()
    y0 = np.concatenate([np.asarray(q0, float)[s.coordinates], np.asarray(qd_c0, float), [0.0]])
    t_end = float(t_out[-1])
    Y = np.empty((len(t_out), 2 * n + 1))
    Y[0] = y0
    filled = 1
    stop = None
    method = METHODS[bool(stiff)]
    start = time.perf_counter()
    ev0 = system.evaluate(0.0, y0)  # the initial state closes, and the force function answers, before anything
    if ev0.dyn.condition > max_condition:
        raise ClosureError(f"the initial state is near a singularity (condition number {ev0.dyn.condition:.3g} > "
                           f"{max_condition:.3g})")

    def margins(t: float, y: np.ndarray) -> tuple[float, float]:
        ev = system.evaluate(t, y)
        lim = _limit_margin(ev.q, lo, hi)[0] if limits else math.inf
        return lim, math.log(max_condition) - math.log(ev.dyn.condition)

    steps = 0
    if t_end > 0:
        solver_class = getattr(scipy.integrate, method)
        solver = solver_class(system, 0.0, y0, t_end, rtol=rtol, atol=atol)
        previous = margins(0.0, y0)
        last_report = start
        while solver.status == "running":
            t_old = solver.t
            q_old = system.q.copy()
            try:
                message = solver.step()
            except ClosureError as exc:
                stop = f"the loops do not close at t ≈ {t_old:.9g} s (after the last accepted step): {exc}"
                break
            if solver.status == "failed":
                stop = f"the integrator failed at t = {solver.t:.9g} s: {message}"
                break
            steps += 1
            sol = solver.dense_output()
            t_new = solver.t
            try:
                now = margins(t_new, solver.y)
            except ClosureError as exc:
                stop = f"the loops do not close at t = {t_new:.9g} s: {exc}"
                now = None
            crossed = None
            if now is not None:
                for i, what in ((0, "limit"), (1, "singular")):
                    if previous[i] >= 0 > now[i]:
                        system.q = q_old.copy()
                        g = (lambda tt, i=i: margins(tt, sol(tt))[i])
                        try:
                            tc = scipy.optimize.brentq(g, t_old, t_new, xtol=EVENT_TIME_TOLERANCE)
                        except (ValueError, ClosureError):
                            tc = t_new
                        if crossed is None or tc < crossed[0]:
                            crossed = (tc, what)
                previous = now
            t_stop = t_new if crossed is None and stop is None else (crossed[0] if crossed else t_old)
            while filled < len(t_out) and t_out[filled] <= t_stop + 1e-14 * max(1.0, t_end):
                Y[filled] = sol(t_out[filled]) if t_out[filled] < t_new else solver.y
                filled += 1
            if crossed is not None:
                tc, what = crossed
                ev = system.evaluate(tc, sol(tc))
                if what == "limit":
                    _, k = _limit_margin(ev.q, lo, hi)
                    stop = (f"joint {mechanism.joint_names[k]} leaves its limits [{lo[k]:.6g}, {hi[k]:.6g}] at "
                            f"t = {tc:.9g} s (q = {ev.q[k]:.9g})")
                elif ev.dyn.condition > max_condition:
                    stop = (f"the closure becomes singular at t = {tc:.9g} s (condition number "
                            f"{ev.dyn.condition:.3g} > {max_condition:.3g})")
                else:  # the condition number jumped within the step: the loops closed on another branch
                    reached = math.exp(math.log(max_condition) - now[1])
                    stop = (f"the closure's condition number jumps past {max_condition:.3g} at t = {tc:.9g} s "
                            f"({ev.dyn.condition:.3g} just before, {reached:.3g} at t = {t_new:.9g} s): the loops "
                            "close on another assembly branch there (a singular passage the step went through)")
            if stop is None and steps >= max_steps and solver.status == "running":
                stop = (f"{steps} steps taken, t = {t_new:.9g} s reached of {t_end:g} s (last step "
                        f"{solver.step_size:.3g} s): the step size collapsed (a stiff or ill-conditioned system, "
                        "e.g. light bodies spinning idle); try --stiff or a looser --rtol")
            if stop is not None:
                break
            if progress and time.perf_counter() - last_report > 5:
                last_report = time.perf_counter()
                progress(f"{tree.engine}: t = {t_new:.4g} of {t_end:.4g} s, {steps} steps")
    seconds = time.perf_counter() - start
    return _sampled(tree, mechanism, system, forces, t_out[:filled], Y[:filled], steps, seconds, stop, method,
                    rtol, atol, q0)


def _sampled(tree: TreeModel, mechanism: Mechanism, system: _System, forces: ForceFunction, t: np.ndarray,
             Y: np.ndarray, steps: int, seconds: float, stop: str | None, method: str, rtol: float, atol: float,
             q0: np.ndarray) -> Integration:
    """Every output sample closed (Newton from the previous sample), its dynamics, its energies, and
    the closure forces by the shared elimination (:func:`~icaro.multibody.closed_chain.inverse_dynamics`
    on M v̇ + b − τ: J_cᵀλ = J_rᵀλ_r, λ of least norm)."""
    s = mechanism.structure
    n, K, nv = s.mobility, len(t), s.nv
    Q, V, A, F = (np.empty((K, nv)) for _ in range(4))
    R, C, T, U = (np.empty(K) for _ in range(4))
    jac = np.empty((K, s.rows, nv))
    system.q = np.array(q0, dtype=float)
    system._last = None
    evaluations = system.evaluations
    for k in range(K):
        ev = system.evaluate(float(t[k]), Y[k])
        Q[k], V[k], A[k], F[k], R[k], C[k] = ev.q, ev.dyn.v, ev.dyn.a, ev.tau, ev.residual, ev.dyn.condition
        jac[k] = ev.J
        T[k] = cc.kinetic_energy(tree, ev.q, ev.dyn.v)
        U[k] = tree.potential_energy(ev.q)
    tt = np.array([tree.inverse_dynamics(Q[k], V[k], A[k]) for k in range(K)]).reshape(K, nv) - F
    inv = _dependent_inverses(jac, s, times=t)  # every sample's J_d⁻¹ in one batched call
    motion = cc.ClosedMotion(Q, V, A, R, C, jac, inv, tt)
    inverse = cc.inverse_dynamics(tree, s, motion)
    d = mechanism.description
    floor = sum(d.link_masses.values()) * float(np.linalg.norm(d.gravity)) * ENERGY_FLOOR_LENGTH
    return Integration(t, Q, V, A, F, inverse.jt_lambda, inverse.lam, R, C, T, U, Y[:, 2 * n].copy(), steps,
                       evaluations, seconds, stop, method, rtol, atol, max(floor, 1e-300))


def check_tolerances(rtol: float, atol: float) -> None:
    """Raise InputError for tolerances the integrator cannot honour."""
    if not (math.isfinite(rtol) and 1e-14 <= rtol < 1):
        raise InputError(f"--rtol: {rtol!r}; expected a relative tolerance in [1e-14, 1)")
    if not (math.isfinite(atol) and 0 < atol < 1):
        raise InputError(f"--atol: {atol!r}; expected an absolute tolerance in (0, 1)")


__all__ = ["DEFAULT_ATOL", "DEFAULT_RTOL", "Integration", "METHODS", "check_tolerances", "energy_balance",
           "energy_scale", "integrate"]
