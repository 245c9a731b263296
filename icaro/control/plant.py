r"""The robot stand-in and the digital control loop around it.

The plant is the independent Pinocchio model of I.Ca.Ro. (:mod:`icaro.icaro_robot.pinocchio`) on its own
parameter set: the 15-joint spanning tree closed by the two 6D welds, whose constrained forward
dynamics ``pin.constraintDynamics`` gives

.. math:: M(q)\,\dot v + b(q, v) = S^\top \tau_a + J_c^\top \lambda, \qquad
          J_c \dot v + \gamma = -K_d J_c v - K_p\,r(q)

(the welds' Baumgarte stabilisation of :mod:`icaro.multibody.pinocchio.constraints`, which keeps the tree on
the closed loops). Nothing here evaluates the paper's model: the plant knows only the engine's
:class:`~icaro.icaro_robot.pinocchio.RobotModel` (``build_model``), its assembly
(``joint_state``) and its solver settings, and integrates (q, v) of the tree itself with classic
RK4, because the engine's ``simulate`` calls the force law at every RK4 stage (a continuous-time
controller), whereas a digital controller holds its output between samples.

The loop (:func:`closed_loop`), as on the real robot:

- the controller runs at the instants t_k = k T (T = t[1] − t[0]; :mod:`.study` makes it at most
  1 / rate, shorter by less than 0.1 %) on the *measured* actuated state
  (:class:`Sensor`: optional encoder quantisation and Gaussian noise from a seeded generator); its
  computation is taken as instantaneous (τ_k acts from t_k on);
- the motors apply τ_k clipped at ±``max_force`` of the plant's parameter set (the physical
  actuators' limit) and hold it over [t_k, t_{k+1}) (zero-order hold); every clipped sample is
  counted;
- the plant integrates each hold interval with ``substeps`` RK4 steps of h = T / substeps (the
  force is constant within a step, so RK4 sees a smooth right-hand side);
- at every t_k the plant's platform position (Pinocchio's ``platform`` frame) and the weld residual
  max |log₆(ᵃM_b)| (rad / m) are recorded, and every joint of the tree is checked against its
  limits (the workspace cube, the legs' strokes): a run that leaves them stops there and says so.
"""

from __future__ import annotations

import math
import time
import zlib
from dataclasses import dataclass
from typing import Callable, NamedTuple

import numpy as np
import pinocchio as pin

from .._arrays import MAX_MAGNITUDE
from .._rk4 import rk4_step
from ..errors import IcaroError, InputError
from ..params import Params
from ..icaro_robot.pinocchio import NAME as PINOCCHIO, build_model, joint_state
from ..multibody.pinocchio.constraints import ConstraintDynamics
from ..multibody.registry import ENGINES, REFERENCE_ENGINE
from .interface import Controller, Reference

LIMIT_SLACK = 1e-9
"""m / rad: rounding slack on the joint limits."""


MIN_RESOLUTION_M = 1e-12
"""m, the finest encoder resolution a :class:`Sensor` takes (0 aside, which means exact): float64
positions of order 1 m resolve 2e-16 m, so a finer count is no quantisation, and q / r must stay a
finite count (1e-320 made it infinite)."""


@dataclass(frozen=True)
class Sensor:
    """What the controller reads: the plant's slider positions and velocities, optionally degraded.

    q_meas = r round((q + n_q) / r), q̇_meas = q̇ + n_q̇, with n_q ~ N(0, σ_q²), n_q̇ ~ N(0, σ_q̇²) drawn
    per sample and per slider from a generator seeded by (``seed``, the run's key; the study's key
    is the reference motion's), so a run is reproducible and every controller of a case sees the
    same noise.

    Attributes:
        position_resolution_m: r, m per encoder count (0: exact positions).
        position_noise_m: σ_q, m.
        velocity_noise_m_s: σ_q̇, m/s.
        seed: the generator's seed.
    """

    position_resolution_m: float = 0.0
    position_noise_m: float = 0.0
    velocity_noise_m_s: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("position_resolution_m", "position_noise_m", "velocity_noise_m_s"):
            value = getattr(self, name)
            if isinstance(value, bool) or not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise InputError(f"sensor: '{name}' expected a non-negative finite number, got {value!r}")
        r = self.position_resolution_m
        if r != 0 and not MIN_RESOLUTION_M <= r <= MAX_MAGNITUDE:  # q / r must be a finite count
            raise InputError(f"sensor: 'position_resolution_m' (--encoder-resolution) expected 0 or a resolution in "
                             f"[{MIN_RESOLUTION_M:g}, {MAX_MAGNITUDE:g}] m, got {r!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise InputError(f"sensor: 'seed' expected a non-negative integer, got {self.seed!r}")

    @property
    def ideal(self) -> bool:
        """True when the controller reads the plant's state exactly."""
        return self.position_resolution_m == 0 and self.position_noise_m == 0 and self.velocity_noise_m_s == 0

    def generator(self, key: str) -> np.random.Generator:
        """The noise generator of the run ``key`` (e.g. a hash of the reference): the same for the same key."""
        return np.random.default_rng(np.random.SeedSequence([self.seed, zlib.crc32(key.encode("utf-8"))]))

    def read(self, rng: np.random.Generator, qa: np.ndarray, qda: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q_meas, q̇_meas), m and m/s, shape (3,) each (copies, never the plant's own arrays)."""
        if self.ideal:
            return qa.copy(), qda.copy()
        q = qa + rng.normal(0.0, self.position_noise_m, 3) if self.position_noise_m else qa.copy()
        if self.position_resolution_m:
            r = self.position_resolution_m
            q = r * np.round(q / r)
        qd = qda + rng.normal(0.0, self.velocity_noise_m_s, 3) if self.velocity_noise_m_s else qda.copy()
        return q, qd


def limit_violation(q: np.ndarray, v: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                    name: Callable[[int], str]) -> str | None:
    """None when every joint of q lies within [lower, upper] (the limits less/plus
    :data:`LIMIT_SLACK`) and (q, v) is finite; else which joint (``name(j)``), where, and its range."""
    # NaN compares false: a non-finite q fails this test too; v is checked through its sum.
    if (q >= lower).all() and (q <= upper).all() and math.isfinite(v.sum()):
        return None
    if not np.all(np.isfinite(q)) or not np.all(np.isfinite(v)):
        return "the plant's state is not finite"
    j = int(np.flatnonzero((q < lower) | (q > upper))[0])
    return (f"joint {name(j)} at {q[j]:.6g} is outside its range "
            f"[{lower[j] + LIMIT_SLACK:.6g}, {upper[j] - LIMIT_SLACK:.6g}] (workspace cube or stroke)")


class PinocchioPlant:
    """The closed-loop tree of the Pinocchio model: state (q, v) of its 15 joints, RK4 integration
    under actuator forces held constant, and the observations of the loop (module docstring)."""

    engine = PINOCCHIO
    """The engine whose plant this is (:func:`make_plant` builds it for that engine)."""
    description = ("icaro.icaro_robot.pinocchio: constrained forward dynamics (pin.constraintDynamics, 6D welds, "
                   "Baumgarte), RK4 on the tree's (q, v)")
    """What the plant is, in words (the control study's summary)."""

    def __init__(self, params: Params) -> None:
        self.params = params
        self.robot = build_model(params)
        self.model = self.robot.model
        # Pinocchio's constrained forward dynamics, its one set of proximal settings (.loader)
        self.solve = ConstraintDynamics(self.model, self.robot.constraint_models, params.source)
        self.data = self.solve.data
        self.A = np.asarray(self.robot.actuated)
        self.tau = np.zeros(self.model.nv)
        self.platform_frame = self.model.getFrameId("platform")
        self.lower = np.asarray(self.model.lowerPositionLimit) - LIMIT_SLACK
        self.upper = np.asarray(self.model.upperPositionLimit) + LIMIT_SLACK
        self.q = np.zeros(self.model.nq)
        self.v = np.zeros(self.model.nv)

    def assemble(self, qa: np.ndarray, qda: np.ndarray) -> None:
        """Put the tree on the closed loops at slider positions ``qa`` (m) and velocities ``qda``
        (m/s): the shared closure on Pinocchio's tree (``joint_state``: Newton from I.Ca.Ro.'s
        geometric guess, v from the null basis of J_c)."""
        st = joint_state(self.params, qa, qda)
        self.q, self.v = np.array(st.q, dtype=float), np.array(st.v, dtype=float)

    @property
    def qa(self) -> np.ndarray:
        """Slider positions, m, shape (3,) (a copy)."""
        return self.q[self.A]

    @property
    def qda(self) -> np.ndarray:
        """Slider velocities, m/s, shape (3,) (a copy)."""
        return self.v[self.A]

    def _acceleration(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """v̇ at (q, v) under the held forces ``self.tau`` (t unused: they do not vary within a hold)."""
        return self.solve(q, v, self.tau, "the plant")

    def integrate(self, tau_a: np.ndarray, h: float, steps: int) -> None:
        """Advance (q, v) by ``steps`` classic RK4 steps of ``h`` s (:func:`icaro._rk4.rk4_step`) under
        the actuator forces ``tau_a`` (N, shape (3,)) held constant. Every joint is one-dof and
        Euclidean (nq == nv), so q + h v is Pinocchio's ``integrate``."""
        self.tau[self.A] = tau_a
        q, v = self.q, self.v
        for _ in range(steps):
            q, v, _ = rk4_step(self._acceleration, 0.0, q, v, h)
        self.q, self.v = q, v

    def observe(self) -> tuple[np.ndarray, float]:
        """(platform position p, m in {0}, from the ``platform`` frame; weld residual
        max |log₆(ᵃM_b)| over the closures, rad / m)."""
        pin.framesForwardKinematics(self.model, self.data, self.q)
        oMf = self.data.oMf
        residual = 0.0
        for fa, fb in self.robot.closure_frames:
            residual = max(residual, float(np.abs(pin.log6(oMf[fa].actInv(oMf[fb])).vector).max()))
        return oMf[self.platform_frame].translation.copy(), residual

    def limit_violation(self) -> str | None:
        """None when every joint lies within its limits, else which joint, where, and its range."""
        # every joint is one-dof: joint j + 1 of the pin.Model holds q[j]
        return limit_violation(self.q, self.v, self.lower, self.upper, lambda j: self.model.names[j + 1])


class EnginePlant:
    r"""The same robot stand-in in any engine, through the engine interface only: the engine's tree
    (:func:`icaro.multibody.mechanism.tree_model`) and the shared closed-chain algebra
    (:mod:`icaro.multibody.closed_chain`). The state is the sliders' (q_a, q̇_a) with the tree closed
    on them; RK4 on (q_a, q̇_a) with the mechanism's forward dynamics
    :math:`(N^\top M N)\,\ddot q_a = \tau_a - N^\top(b + M \dot v_0)`, the passive joints closed by
    Newton at every stage (the loops cannot drift open, so no Baumgarte term is needed). Same calls
    as :class:`PinocchioPlant`.
    """

    def __init__(self, params: Params, engine: str) -> None:
        from ..icaro_robot import closure

        self.params = params
        self.engine = engine
        self.description = plant_description(engine)
        self.tree, self.structure = closure.tree_and_structure(params, engine)
        self._robot = closure
        d = self.tree.description
        self.lower = np.array([j.lower for j in d.joints]) - LIMIT_SLACK
        self.upper = np.array([j.upper for j in d.joints]) + LIMIT_SLACK
        self.names = d.joint_names
        self.q = np.zeros(d.nv)
        self.v = np.zeros(d.nv)

    def assemble(self, qa: np.ndarray, qda: np.ndarray) -> None:
        """The tree closed at ``qa`` (m), ``qda`` (m/s), Newton from I.Ca.Ro.'s geometric guess."""
        from ..multibody.closed_chain import close, complete_velocity

        qa = np.asarray(qa, float)
        q, J, _ = close(self.tree, self.structure, self._robot.geometric_guess(self.params, qa[None])[0], qa)
        self.q, self.v = q, complete_velocity(J, self.structure, np.asarray(qda, float))

    @property
    def qa(self) -> np.ndarray:
        return self.q[self.structure.coordinates]

    @property
    def qda(self) -> np.ndarray:
        return self.v[self.structure.coordinates]

    def integrate(self, tau_a: np.ndarray, h: float, steps: int) -> None:
        """Advance by ``steps`` classic RK4 steps of ``h`` s on (q_a, q̇_a) under ``tau_a`` (N) held:
        :func:`icaro.multibody.closed_chain.simulate`, which closes the passive joints at every stage."""
        from ..multibody.closed_chain import simulate

        tau = np.array(tau_a, dtype=float)
        run = simulate(self.tree, self.structure, self.q, self.qda, lambda *_: tau, h, steps * h)
        self.q, self.v = run.q[-1], run.v[-1]

    def observe(self) -> tuple[np.ndarray, float]:
        """(platform position p, m in {0}, the engine's ``platform`` frame; max |r| of the closures)."""
        r = self.tree.residual(self.q)  # r alone: the Jacobian of closure() is not needed here
        return self.tree.frame_positions(self.q, ["platform"])[0], float(np.max(np.abs(r)))

    def limit_violation(self) -> str | None:
        """None when every joint lies within its limits, else which joint, where, and its range."""
        return limit_violation(self.q, self.v, self.lower, self.upper, lambda j: self.names[j])


PLANT_ENGINES = ENGINES
"""Engines a plant can be built on: :class:`PinocchioPlant`'s (Pinocchio's own constrained forward
dynamics, the reference engine: the study's default) is that class, the others :class:`EnginePlant`."""


def plant_description(engine: str) -> str:
    """What the plant of ``engine`` is, in words (:func:`make_plant`; the control study's summary)."""
    if engine == PinocchioPlant.engine:
        return PinocchioPlant.description
    return (f"icaro.multibody.{engine}: the engine's tree through the shared closed-chain "
            "algebra (forward dynamics N^T M N), RK4 on the sliders, passive joints closed at every stage")


def make_plant(params: Params, engine: str = REFERENCE_ENGINE) -> PinocchioPlant | EnginePlant:
    """The plant of ``engine`` on ``params`` (see :data:`PLANT_ENGINES`)."""
    if engine == PinocchioPlant.engine:
        return PinocchioPlant(params)
    if engine not in PLANT_ENGINES:
        raise InputError(f"plant engine {engine!r}: expected one of {', '.join(PLANT_ENGINES)}")
    return EnginePlant(params, engine)


class LoopResult(NamedTuple):
    """One closed-loop run, sampled at the controller's instants (K samples; SI units).

    Attributes:
        t: s, (K,).
        qa_ref, qda_ref: the reference, m and m/s, (K, 3).
        qa, qda: the plant's sliders, m and m/s, (K, 3).
        qa_meas, qda_meas: what the controller read, (K, 3).
        tau_cmd: the controller's output, N, (K, 3).
        tau: the force the motors applied (tau_cmd clipped at ±max_force), N, (K, 3).
        p_ref: the reference platform position, m in {0}, (K, 3).
        p: the plant's platform position (Pinocchio's ``platform`` frame), m in {0}, (K, 3).
        residual: the weld residual, rad / m, (K,).
        compute_us: the controller's wall time per call, µs, (K,).
        max_force: N, the clipping level (the plant's ``limits.max_force``).
        plant_step_s: h, s.
        failure: None, or why the run stopped early (the arrays then end at the last good sample).
    """

    t: np.ndarray
    qa_ref: np.ndarray
    qda_ref: np.ndarray
    qa: np.ndarray
    qda: np.ndarray
    qa_meas: np.ndarray
    qda_meas: np.ndarray
    tau_cmd: np.ndarray
    tau: np.ndarray
    p_ref: np.ndarray
    p: np.ndarray
    residual: np.ndarray
    compute_us: np.ndarray
    max_force: float
    plant_step_s: float
    failure: str | None

    @property
    def error(self) -> np.ndarray:
        """e = q_ref − q_a, m, (K, 3): the tracking error of the sliders (the plant's true state)."""
        return self.qa_ref - self.qa

    @property
    def saturated(self) -> np.ndarray:
        """(K, 3) bool: the controller asked for more than the motors give."""
        return np.abs(self.tau_cmd) > self.max_force


def closed_loop(plant: PinocchioPlant | EnginePlant, controller: Controller, t: np.ndarray, qa_ref: np.ndarray,
                qda_ref: np.ndarray, qdda_ref: np.ndarray, p_ref: np.ndarray, *, substeps: int = 1,
                sensor: Sensor | None = None, noise_key: str = "", observe: bool = True) -> LoopResult:
    """Run ``controller`` on ``plant`` along a reference sampled at the controller's instants.

    The plant starts assembled at the reference's first state (q_ref(0), q̇_ref(0)); then, at each
    t_k: observe, read through ``sensor``, command, clip, hold over [t_k, t_{k+1}) with ``substeps``
    RK4 steps (module docstring).

    Args:
        plant: the robot stand-in (its parameter set is the plant's; the controller has its own).
        t: s, (K,), uniformly spaced: the controller's instants, T = t[1] − t[0].
        qa_ref, qda_ref, qdda_ref: m, m/s, m/s², (K, 3).
        p_ref: the reference platform position, m in {0}, (K, 3) (for the platform error only).
        substeps: RK4 steps per control period (h = T / substeps).
        sensor: the measurement model (default: exact).
        noise_key: names the run's noise stream (:meth:`Sensor.generator`).
        observe: record the platform position and the weld residual (False: left NaN, for a run
            whose tracking errors only are wanted).

    Raises:
        InputError: bad shapes or spacing, ``substeps`` < 1, a non-finite command.
        IcaroError: the engine cannot assemble the first state.
    """
    t = np.asarray(t, dtype=float)
    K = t.size
    for name, a in (("qa_ref", qa_ref), ("qda_ref", qda_ref), ("qdda_ref", qdda_ref), ("p_ref", p_ref)):
        if np.shape(a) != (K, 3):
            raise InputError(f"argument '{name}': expected shape ({K}, 3), got {np.shape(a)}")
    if K < 2:
        raise InputError(f"argument 't': expected at least 2 instants, got {K}")
    T = float(t[1] - t[0])
    if not (T > 0 and np.allclose(np.diff(t), T, rtol=1e-9, atol=0)):
        raise InputError("argument 't': expected uniformly spaced, increasing instants")
    if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
        raise InputError(f"argument 'substeps': expected an integer >= 1, got {substeps!r}")
    sensor = sensor or Sensor()
    rng = sensor.generator(noise_key)
    h = T / substeps
    max_force = float(plant.params.max_force)

    plant.assemble(qa_ref[0], qda_ref[0])
    out = {k: np.full((K, 3), np.nan) for k in ("qa", "qda", "qa_meas", "qda_meas", "tau_cmd", "tau", "p")}
    residual = np.full(K, np.nan)
    compute_us = np.full(K, np.nan)
    failure = None
    done = 0
    clock = time.perf_counter
    for k in range(K):
        why = plant.limit_violation()
        if why is not None:
            failure = f"t = {t[k]:.4f} s: {why}"
            break
        qa, qda = plant.qa, plant.qda
        if observe:
            out["p"][k], residual[k] = plant.observe()
        qm, qdm = sensor.read(rng, qa, qda)
        ref = Reference(qa_ref[k], qda_ref[k], qdda_ref[k])
        try:
            start = clock()
            cmd = controller(float(t[k]), qm, qdm, ref)
            compute_us[k] = (clock() - start) * 1e6
        except IcaroError as exc:  # the paper's model refuses the measured state (out of its reach)
            failure = f"t = {t[k]:.4f} s: controller {controller.name}: {exc}"
            break
        cmd = np.asarray(cmd, dtype=float)
        if cmd.shape != (3,) or not np.all(np.isfinite(cmd)):
            raise InputError(f"controller {controller.name} at t = {t[k]:.4f} s: expected 3 finite forces (N), "
                             f"got {cmd!r}")
        applied = np.clip(cmd, -max_force, max_force)
        out["qa"][k], out["qda"][k], out["qa_meas"][k], out["qda_meas"][k] = qa, qda, qm, qdm
        out["tau_cmd"][k], out["tau"][k] = cmd, applied
        done = k + 1
        if k + 1 < K:
            plant.integrate(applied, h, substeps)
    n = done
    return LoopResult(
        t=t[:n], qa_ref=np.asarray(qa_ref)[:n], qda_ref=np.asarray(qda_ref)[:n],
        qa=out["qa"][:n], qda=out["qda"][:n], qa_meas=out["qa_meas"][:n], qda_meas=out["qda_meas"][:n],
        tau_cmd=out["tau_cmd"][:n], tau=out["tau"][:n], p_ref=np.asarray(p_ref)[:n], p=out["p"][:n],
        residual=residual[:n], compute_us=compute_us[:n], max_force=max_force, plant_step_s=h, failure=failure)


__all__ = ["EnginePlant", "LoopResult", "PLANT_ENGINES", "PinocchioPlant", "Sensor", "closed_loop", "make_plant",
           "plant_description"]
