"""Each engine's own closed-loop simulation over the same forces, against the reference.

``icaro.multibody.<engine>.native.native_forward`` runs the engine's own constraint handling at a
fixed step (Pinocchio: ``pin.constraintDynamics``, a proximal KKT solve with Baumgarte
stabilisation, in RK4; MuJoCo: ``mj_RungeKutta`` on its soft equality constraints; Drake: the
discrete SAP plant, compliant constraints, first order in dt). The force function is handed to it
as a state-dependent ``tau(t, q, v)`` (:func:`~icaro.multibody.tree.is_state_dependent`), each
call given a :class:`~.forces.State` in that engine's kinematics. What it gives is compared with the
reference's error-controlled integration on the same output times: the largest distance between
the same link origin in the two, m (:func:`link_deviation`). The solver's settings that explain a
difference come from the engine's ``FACTS.native_forward``.
"""

from __future__ import annotations

import time
from typing import NamedTuple

import numpy as np

from ..multibody import adapter, facts as multibody_facts
from ..multibody.mechanism import Mechanism
from ..multibody.tree import TreeModel
from .forces import ForceFunction, State


class NativeResult(NamedTuple):
    """An engine's native run: t, q, v (K, nv) every ``stride`` native steps (the output grid),
    ``dt`` its step (s), ``steps``, ``seconds`` (wall time), ``settings`` (what the engine does, in
    words), ``error`` (why it failed, or None)."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    dt: float
    steps: int
    seconds: float
    settings: str
    error: str | None


def native_tau(tree: TreeModel, forces: ForceFunction):
    """``forces`` as the native paths' state-dependent ``tau(t, q, v)`` in ``tree``'s kinematics."""
    def tau(t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        return forces(State(t, q, v, tree))

    tau.state_dependent = True  # type: ignore[attr-defined]
    return tau


def settings(engine: str, dt: float) -> str:
    """The engine's native forward path and its step, in words."""
    facts = multibody_facts(engine)
    return f"{facts.native_forward}; step {dt:g} s"


def run_native(tree: TreeModel, q0: np.ndarray, v0: np.ndarray, forces: ForceFunction, t_out: np.ndarray,
               stride: int) -> NativeResult:
    """The engine's native path from (q0, v0) at step (t_out[1] − t_out[0]) / stride over t_out
    (evenly spaced from 0), sampled on t_out. An engine error (its solver failing) is kept in
    ``error``; the force function's bad input propagates (InputError)."""
    from ..errors import InputError

    native = adapter(tree.engine, "native")
    h = float(t_out[1] - t_out[0]) if len(t_out) > 1 else 0.0
    dt = h / stride if h > 0 else 1e-3
    duration = float(t_out[-1])
    text = settings(tree.engine, dt)
    start = time.perf_counter()
    try:
        run = native.native_forward(tree, q0, v0, native_tau(tree, forces), dt, duration)
    except InputError:
        raise
    except Exception as exc:  # the engine's own solver refused or diverged: a finding, reported
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
        return NativeResult(t_out[:0], np.empty((0, len(q0))), np.empty((0, len(q0))), dt, 0,
                            time.perf_counter() - start, text, f"{type(exc).__name__}: {first}")
    seconds = time.perf_counter() - start
    idx = np.arange(0, run.q.shape[0], stride)[:len(t_out)]
    return NativeResult(run.t[idx], run.q[idx], run.v[idx], dt, run.q.shape[0] - 1, seconds, text, None)


def link_deviation(tree: TreeModel, mechanism: Mechanism, q_a: np.ndarray, q_b: np.ndarray) -> np.ndarray:
    """Per sample, the largest distance (m) between the same link origin at q_a[k] and at q_b[k],
    both placed by ``tree`` (the reference's kinematics), over every link but the root; (K,)."""
    d = mechanism.description
    links = [ln for ln in d.links if ln != d.root]
    K = min(len(q_a), len(q_b))
    out = np.empty(K)
    for k in range(K):
        a = tree.frame_positions(q_a[k], links)
        b = tree.frame_positions(q_b[k], links)
        out[k] = float(np.max(np.linalg.norm(a - b, axis=1))) if links else 0.0
    return out


__all__ = ["NativeResult", "link_deviation", "native_tau", "run_native", "settings"]
