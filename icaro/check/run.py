r"""``icaro check``'s computation: any robot, along a motion, in every engine, and their agreement.

For each engine (each with its own :class:`~icaro.multibody.tree.TreeModel` of the tree, closing
the loops with its own primitives from the reference engine's assembled home):

1. the motion closed sample by sample (:func:`~icaro.multibody.closed_chain.close_motion`, which
   refuses a sample past :data:`~icaro.multibody.closed_chain.SINGULAR_CONDITION` naming it);
2. the constrained inverse dynamics: τ on every independent coordinate, J_cᵀλ, λ of least norm
   (:func:`~icaro.multibody.closed_chain.inverse_dynamics`), timed (µs per sample: closing plus
   inverse dynamics);
3. the round trip: the forward dynamics in the coordinates driven by those τ gives back q̈_c,
   :math:`\max |\ddot q_c^{fd} - \ddot q_c| / \max |\ddot q_c|` (exact maths: round-off);
4. the energy balance along the motion (:func:`~icaro.multibody.closed_chain.energy_balance`, a
   trapezoid rule: of order dt², reported, not gated);
5. the engine's native closed-loop forward path over the first :data:`NATIVE_DURATION` s, driven by
   the inverse-dynamics forces (a cubic spline of τ_c in t, on the coordinates), its deviation
   from the motion: the largest distance between the same link origin in the two (m); a native path
   the engine's facts say is reported, not gated (``FACTS.native_forward_gated``: MuJoCo's soft welds,
   Drake's SAP) that fails or diverges is a note, not an engine failure;
6. the engine's native inverse dynamics as a finding: eq. 48 of its coordinate components against ours.

Agreement (the gate): eq. 48 per coordinate of each engine against the reference, every pair
(:func:`coordinate_error`); the gate passes when every pair, the round trips and a ``--model``
agree within ``tolerance`` (:data:`DEFAULT_TOLERANCE`) and no engine failed along the motion (an
engine other than the reference that raises is recorded, named, and fails the gate; the
reference's errors, such as a sample near a singularity, are the run's: exit 2).
"""

from __future__ import annotations

import itertools
import time
from typing import Callable, NamedTuple, Sequence

import numpy as np

from ..agreement import eq48_error_coordinates
from .._user_code import call as call_user
from .._user_code import load_function
from .. import multibody
from ..errors import ClosureError, InputError, SingularityError
from ..multibody import EngineError, adapter
from ..multibody import closed_chain as cc
from ..multibody.description import Inertial, RobotDescription
from ..multibody.mechanism import Mechanism, tree_model
from ..multibody.registry import choose_engines
from ..multibody.tree import TreeModel
from .motions import Motion, amplitude_hint, check_limits

DEFAULT_TOLERANCE = 1e-9
r"""Relative (eq. 48) tolerance of the engines' agreement, the round trips and a ``--model``. The
engines compute the same exact equations with different algorithms (each its own kinematics, RNEA,
closure Jacobian and drift); their forces differ by round-off amplified by the condition number
of the closure (below 1e3 on the test robots): some 1e-13 to 1e-11, so 1e-9 (issue 19's figure)
leaves two orders of margin while a 1 % heavier link (1e-3 and more) fails it by far. The round
trips go through the mechanism's mass matrix NᵀMN as well and carry its condition number: on a
robot with light rods spinning about their axes (the Delta of ``robots/``) the margin is smaller
(robots/README.md gives the measured round trips)."""

NATIVE_DURATION = 0.5
"""s: the native forward path runs over the first half second of the motion."""

NATIVE_STEP = 1e-3
"""s: the largest step of the native forward path (the motion's sample interval divided evenly)."""

ModelFunction = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
"""``f(q_c, qd_c, qdd_c) -> τ_c``, arrays (N, n_c) in the mechanism's coordinate order."""


class EngineResult(NamedTuple):
    """One engine along the motion (module docstring); None where a figure was not computed (the
    reason in ``notes``)."""

    name: str
    motion: cc.ClosedMotion
    inverse: cc.Inverse
    round_trip: float
    energy_residual: float | None
    native_forward_deviation_m: float | None
    native_max_error: float | None
    us_per_sample: float
    notes: tuple[str, ...]
    native_regularisation: float | None = None
    """:func:`regularisation_bound` at the first sample: what the native paths' model changes of the
    closed chain's mass matrix (relative), None if the engine does not say."""


class CheckResult(NamedTuple):
    """Everything ``icaro check`` reports (module docstring).

    Attributes:
        mechanism, motion: the robot and the motion of its coordinates.
        reference: the reference engine's name; engines: name -> :class:`EngineResult`.
        errors: name -> eq. 48 per sample and coordinate against the reference, (N, n_c).
        agreement: "a/b" -> max eq. 48 of b against a, every pair.
        model_name, model_tau, model_error: a ``--model``'s forces and its eq. 48 against the
            reference, or None.
        tolerance, passed: the gate.
        notes: skipped engines and other remarks, one line each.
        failures: engine -> why it failed along the motion (an exception other than bad input in an
            engine other than the reference): the gate fails.
    """

    mechanism: Mechanism
    motion: Motion
    reference: str
    engines: dict[str, EngineResult]
    errors: dict[str, np.ndarray]
    agreement: dict[str, float]
    model_name: str | None
    model_tau: np.ndarray | None
    model_error: np.ndarray | None
    tolerance: float
    passed: bool
    notes: tuple[str, ...]
    failures: dict[str, str]

    @property
    def reference_result(self) -> EngineResult:
        return self.engines[self.reference]

    def idle_force_max(self) -> float:
        """max |τ| over the idle coordinates (N or N m; 0 without idle mobilities)."""
        n_m = len(self.mechanism.structure.motors)
        tau = self.reference_result.inverse.tau[:, n_m:]
        return float(np.max(np.abs(tau))) if tau.size else 0.0

    def motor_force_max(self) -> float:
        n_m = len(self.mechanism.structure.motors)
        return float(np.max(np.abs(self.reference_result.inverse.tau[:, :n_m])))


def perturbed(description: RobotDescription, link: str, factor: float) -> RobotDescription:
    """``description`` with link ``link``'s mass and inertia multiplied by ``factor`` (a test aid:
    one engine given a different robot must fail the gate).

    Raises:
        InputError: an unknown link, or one without an ``<inertial>``.
    """
    body = description.bodies.get(link)
    if body is None or body.inertial is None:
        raise InputError(f"--perturb-engine: link {link!r} is not a link with an <inertial> of {description.source}")
    i = body.inertial
    return description.with_inertial(link, Inertial(i.mass * factor, i.origin,
                                                    tuple(factor * x for x in i.inertia)))  # type: ignore[arg-type]


def coordinate_error(mechanism: Mechanism, tau_ref: np.ndarray, tau: np.ndarray) -> np.ndarray:
    r"""Eq. 48 per sample and coordinate, (N, n_c): on a motor,
    :math:`|\tau_{r,i} - \tau_i| / \max_t |\tau_{r,i}|`; on an idle coordinate (whose force is zero
    when its motion is decoupled) the same difference over the largest motor force,
    :math:`\max_{t, j \in motors} |\tau_{r,j}|`, since its own scale may be round-off."""
    n_m = len(mechanism.structure.motors)
    err = np.empty_like(tau_ref)
    err[:, :n_m] = eq48_error_coordinates(tau_ref[:, :n_m], tau[:, :n_m])
    if tau_ref.shape[1] > n_m:
        scale = float(np.max(np.abs(tau_ref[:, :n_m])))
        err[:, n_m:] = np.abs(tau_ref[:, n_m:] - tau[:, n_m:]) / (scale if scale > 0 else np.nan)
    return err


def _native_forward(native, tree, mechanism: Mechanism, motion: Motion, closed: cc.ClosedMotion,
                    tau_c: np.ndarray, duration: float) -> tuple[float | None, str | None]:
    """(largest link-origin deviation in m, or None, and the reason when None)."""
    from scipy.interpolate import CubicSpline

    if not motion.timed:
        return None, "native forward path skipped: the random states carry no time"
    t = motion.t
    within = np.flatnonzero(t <= t[0] + duration + 1e-12)
    if within.size < 4:
        return None, f"native forward path skipped: fewer than 4 samples in the first {duration:g} s"
    h = float(t[1] - t[0])
    if not np.allclose(np.diff(t[within]), h, rtol=1e-9, atol=0):
        return None, "native forward path skipped: the samples are not evenly spaced"
    sub = int(np.ceil(h / NATIVE_STEP - 1e-9))
    dt = h / sub
    s = mechanism.structure
    spline = CubicSpline(t[within] - t[0], tau_c[within], axis=0)
    full = np.zeros(s.nv)

    def tau_of_t(x: float) -> np.ndarray:
        full[s.coordinates] = spline(min(x, t[within[-1]] - t[0]))
        return full.copy()

    span = float(t[within[-1]] - t[0])
    run = native.native_forward(tree, closed.q[0], closed.v[0], tau_of_t, dt, span)
    links = [ln for ln in mechanism.description.links if ln != mechanism.description.root]
    worst = 0.0
    for j, k in enumerate(within):
        step = j * sub
        if step >= run.q.shape[0]:
            break
        a = tree.frame_positions(run.q[step], links)
        b = tree.frame_positions(closed.q[k], links)
        worst = max(worst, float(np.max(np.linalg.norm(a - b, axis=1))))
    return worst, None


def engine_regularisation(engine: str) -> str:
    """Engine ``engine``'s ``FACTS.regularisation`` (what it needs on massless bodies), "" if it says none."""
    try:
        return multibody.facts(engine).regularisation
    except (EngineError, ImportError, AttributeError):
        return ""


def regularisation_bound(tree: TreeModel, structure: cc.Structure, q: np.ndarray, M_native: np.ndarray) -> float:
    r"""How much an engine's native model changes the closed chain's inertia at an assembled q:
    :math:`\rho = \max |\lambda|` over the generalised eigenvalues of
    :math:`N^\top (M_{native} - M) N\, x = \lambda\, N^\top M N\, x` (M the tree's exact mass
    matrix, N the null basis of J_c at q). Exact remedies (inertia shared across a weld) give round-off;
    a placeholder mass gives its relative weight in the mechanism's inertia. To first order the native
    path's accelerations are then off by at most ρ relative to the closed chain's, in the norm of
    :math:`N^\top M N` (the energy norm): the number that bounds what the regularisation leaves there."""
    _, J = tree.closure(q)
    N = cc.null_basis(J, structure)
    M = tree.mass_matrix(q)
    Mc, dMc = N.T @ M @ N, N.T @ (np.asarray(M_native, dtype=float) - M) @ N
    Mc, dMc = 0.5 * (Mc + Mc.T), 0.5 * (dMc + dMc.T)
    try:
        import scipy.linalg

        lam = scipy.linalg.eigh(dMc, Mc, eigvals_only=True)
    except (np.linalg.LinAlgError, ValueError):
        lam = np.linalg.eigvals(np.linalg.lstsq(Mc, dMc, rcond=None)[0])
    return float(np.max(np.abs(lam))) if lam.size else 0.0


def timed_inverse_dynamics(tree: TreeModel, mechanism: Mechanism, motion: Motion,
                           max_condition: float = cc.SINGULAR_CONDITION) -> tuple[cc.ClosedMotion, cc.Inverse, float]:
    """(closed motion, constrained inverse dynamics, seconds): every sample of ``motion`` closed by
    continuation from home in ``tree``, then the inverse dynamics: the step :func:`run_engine` times
    (and ``icaro bench`` with it)."""
    t0 = time.perf_counter()
    closed = cc.close_motion(tree, mechanism.structure, mechanism.home, motion.q_c, motion.qd_c, motion.qdd_c,
                             times=motion.t, singular_condition=max_condition, tree_forces=True)
    inverse = cc.inverse_dynamics(tree, mechanism.structure, closed)
    return closed, inverse, time.perf_counter() - t0


def run_engine(engine: str, mechanism: Mechanism, motion: Motion, *, description: RobotDescription | None = None,
               native_duration: float = NATIVE_DURATION, check_joint_limits: bool = False,
               max_condition: float = cc.SINGULAR_CONDITION) -> EngineResult:
    """One engine along ``motion`` (module docstring, steps 1-6). ``description``: the robot this
    engine models (default the mechanism's; :func:`perturbed` for the test aid); ``max_condition``:
    a sample whose closure's condition number exceeds it is refused (ClosureError naming it)."""
    native = adapter(engine, "native")  # the engine's own checks
    tree = tree_model(description or mechanism.description, engine)
    s = mechanism.structure
    notes = []
    try:
        closed, inverse, seconds = timed_inverse_dynamics(tree, mechanism, motion, max_condition)
    except SingularityError as exc:
        raise SingularityError(f"{exc}{amplitude_hint(motion)}") from None
    if check_joint_limits:
        check_limits(mechanism, motion, closed.q)
    qdd_fd = cc.forward_dynamics(tree, s, closed.q, closed.v, inverse.tau, jacobian=closed.jacobian,
                                 dependent_inverse=closed.dependent_inverse)
    scale = float(np.max(np.abs(motion.qdd_c)))
    round_trip = float(np.max(np.abs(qdd_fd - motion.qdd_c))) / (scale if scale > 0 else 1.0)
    energy = None
    if motion.timed:
        full = np.zeros_like(closed.v)
        full[:, s.coordinates] = inverse.tau
        energy = cc.energy_balance(tree, motion.t, closed.q, closed.v, full)
    else:
        notes.append("energy balance skipped: the random states carry no time")
    if native_duration <= 0:
        deviation, why = None, "native forward path skipped (--native-duration 0)"
    else:
        try:
            deviation, why = _native_forward(native, tree, mechanism, motion, closed, inverse.tau, native_duration)
        except ClosureError as exc:  # a reported (not gated) path that fails is a finding, not an engine failure
            if multibody.facts(engine).native_forward_gated[0]:
                raise
            deviation, why = None, f"native forward path failed (reported, not gated): {str(exc).splitlines()[0]}"
        if deviation is not None and not np.isfinite(deviation):
            deviation, why = None, "native forward path diverged (non-finite state; reported, not gated)"
    if why:
        notes.append(why)
    tau_native = np.array([native.native_inverse_dynamics(tree, q, v, a)[s.coordinates]
                           for q, v, a in zip(closed.q, closed.v, closed.a)])
    native_err = float(np.max(coordinate_error(mechanism, inverse.tau, tau_native)))
    bound = None
    if hasattr(native, "native_mass_matrix"):
        bound = regularisation_bound(tree, s, closed.q[0], native.native_mass_matrix(tree, closed.q[0]))
    return EngineResult(engine, closed, inverse, round_trip, energy, deviation, native_err,
                        1e6 * seconds / len(motion.t), tuple(notes), bound)


def load_model(spec: str) -> ModelFunction:
    """The function named ``package.module:function`` (:func:`icaro._user_code.load_function`).

    Raises:
        InputError: not of that form, the module cannot be imported (or raises while imported),
            or the name is not a callable.
    """
    return load_function(spec, "--model")


def run_check(mechanism: Mechanism, motion: Motion, *, engines: Sequence[str] | None = None,
              tolerance: float = DEFAULT_TOLERANCE, model: str | None = None,
              perturb: tuple[str, str, float] | None = None, native_duration: float = NATIVE_DURATION,
              max_condition: float = cc.SINGULAR_CONDITION,
              progress: Callable[[str], None] | None = None) -> CheckResult:
    """Run ``motion`` in every engine and a ``--model`` and gate their agreement (module docstring).

    Args:
        engines: engine names (default every one that can run), chosen by
            :func:`~icaro.multibody.registry.choose_engines` (its rule: the reference always runs,
            a named engine must run, one left out is noted).
        perturb: (engine, link, factor): that engine models the robot with the link's inertia
            scaled (a test aid: the gate must fail).
        max_condition: the condition number past which a sample counts as near a singularity and is
            refused (default :data:`~icaro.multibody.closed_chain.SINGULAR_CONDITION`).

    Raises:
        IcaroError: bad input (a model that is not importable, a perturbation naming an unknown
            link), a motion that leaves the joint limits once closed or passes near a singularity.
    """
    reference, run, notes = choose_engines(engines)
    notes = list(notes)
    model_tau = None
    if model is not None:  # the user's function first: its errors are bad input, before the engines run
        model_tau = np.asarray(call_user(load_model(model), "--model", model, motion.q_c.copy(), motion.qd_c.copy(),
                                         motion.qdd_c.copy()), dtype=float)
        if model_tau.shape != motion.q_c.shape:
            raise InputError(f"--model {model}: returned shape {model_tau.shape}, expected {motion.q_c.shape} "
                             f"(samples, coordinates {', '.join(mechanism.coordinate_names)})")
    descriptions = {e: mechanism.description for e in run}
    if perturb is not None:
        e, link, factor = perturb
        if e not in run:
            raise InputError(f"--perturb-engine: engine {e!r} is not among the engines run ({', '.join(run)})")
        descriptions[e] = perturbed(mechanism.description, link, factor)
        notes.append(f"test aid: {e} models link {link!r} with its inertia times {factor:g}")
    results, failures = {}, {}
    for e in run:
        if progress:
            progress(f"{e}: {len(motion.t)} samples")
        try:
            results[e] = run_engine(e, mechanism, motion, description=descriptions[e],
                                    native_duration=native_duration, check_joint_limits=e == reference,
                                    max_condition=max_condition)
        except Exception as exc:  # the reference's errors are the run's; another engine's fail the gate
            if e == reference:
                raise
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
            failures[e] = f"{type(exc).__name__}: {first}"
            notes.append(f"{e}: failed along the motion ({failures[e]})")
    ref_tau = results[reference].inverse.tau
    errors = {e: coordinate_error(mechanism, ref_tau, r.inverse.tau) for e, r in results.items() if e != reference}
    agreement = {f"{a}/{b}": float(np.max(errors[b] if a == reference else  # the pairs with the reference: errors
                                          coordinate_error(mechanism, results[a].inverse.tau, results[b].inverse.tau)))
                 for a, b in itertools.combinations(results, 2)}
    model_error = None if model_tau is None else coordinate_error(mechanism, ref_tau, model_tau)
    checks = list(agreement.values()) + [r.round_trip for r in results.values()]
    if model_error is not None:
        checks.append(float(np.max(model_error)))
    passed = not failures and bool(all(np.isfinite(c) and c <= tolerance for c in checks))
    return CheckResult(mechanism, motion, reference, results, errors, agreement, model, model_tau, model_error,
                       tolerance, passed, tuple(notes), failures)


__all__ = ["CheckResult", "DEFAULT_TOLERANCE", "EngineResult", "NATIVE_DURATION", "ModelFunction", "choose_engines",
           "coordinate_error", "engine_regularisation", "load_model", "perturbed", "regularisation_bound",
           "run_check", "run_engine"]
