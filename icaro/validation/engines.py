r"""The multibody engines in a validation run: which ones, and their inverse dynamics along a case.

Every engine of :data:`icaro.multibody.ENGINES` that is installed (or those asked for) computes the
closed-chain inverse dynamics of the case's motion, with its own kinematics and dynamics; each is
compared with the paper's model by eq. (48),

.. math:: \varepsilon_i(t) = \frac{|\tau_{e,i}(t) - \tau_{m,i}(t)|}{\max_t |\tau_{e,i}(t)|},

(τ_e the engine's forces as the reference, τ_m the paper model's), and with every other engine by
the same formula (τ of the engine listed first in :data:`~icaro.multibody.ENGINES` as the
reference). The engine's *native* closed-chain answer (``native_inverse_dynamics``, e.g. MuJoCo's
``mj_inverse`` at the sliders, Drake's ``CalcInverseDynamics``) is compared with the paper model
the same way: a finding, not gated (None when the engine has none).

The reference engine (:data:`~icaro.multibody.REFERENCE_ENGINE`, Pinocchio) always runs: the
case's ``tau_multibody`` column and the 1 % gate are its.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .. import icaro_robot
from ..multibody import REFERENCE_ENGINE
from ..multibody.registry import choose_engines
from ..params import Params
from . import metrics

AGREEMENT_TOLERANCE = 1e-9
"""Every pair of engines, and each engine against the paper model on identical parameters, agrees
to this (relative, eq. 48); round-off is about 1e-13. Held by the tests, reported by the run."""


def resolve_engines(names: Sequence[str] | None) -> tuple[str, ...]:
    """The engines of a run, the reference first (:func:`icaro.multibody.registry.choose_engines`,
    whose rule every command follows: the reference always runs, a named engine must run, none
    named: every engine that can).

    Raises:
        EngineError: a name icaro does not know, or an engine whose package is not installed (the
            message names the pip extra).
    """
    return choose_engines(names).engines


@dataclass
class EngineRun:
    """One engine's inverse dynamics along one case (forces N, shape (N, 3)).

    Attributes:
        name: the engine.
        tau: its closed-chain inverse dynamics.
        native: its native API's answer, or None.
        eps: eq. 48 of the paper model against ``tau``, (N, 3).
        native_eps: eq. 48 of the paper model against ``native``, or None.
        seconds: wall time of ``inverse_dynamics`` on the case.
    """

    name: str
    tau: np.ndarray
    native: np.ndarray | None
    eps: np.ndarray
    native_eps: np.ndarray | None
    seconds: float

    def summary(self) -> dict:
        """This engine's entry of a case's ``"engines"`` in summary.json."""
        n = self.tau.shape[0]
        return {
            "max_error": np.max(self.eps, axis=0).tolist(),
            "native_max_error": None if self.native_eps is None else np.max(self.native_eps, axis=0).tolist(),
            "us_per_sample": self.seconds / n * 1e6,
        }


def run_engines(names: Sequence[str], params: Params, qa: np.ndarray, qda: np.ndarray, qdda: np.ndarray,
                tau_paper: np.ndarray, *, reference_tau: np.ndarray | None = None,
                reference_seconds: float | None = None) -> dict[str, EngineRun]:
    """Each engine's inverse dynamics (and its native answer) along a motion, timed.

    Args:
        names: engines (from :func:`resolve_engines`).
        params: the engines' parameter set.
        qa, qda, qdda: the motion, (N, 3), m, m/s, m/s^2.
        tau_paper: the paper model's forces on it, N, (N, 3).
        reference_tau, reference_seconds: the reference engine's forces and time if already computed.
    """
    out = {}
    for name in names:
        eng = icaro_robot.engine(name)
        if name == REFERENCE_ENGINE and reference_tau is not None:
            tau, seconds = reference_tau, float(reference_seconds or 0.0)
        else:
            eng.inverse_dynamics(params, qa[:1], qda[:1], qdda[:1])  # builds and caches the model: not timed
            t0 = time.perf_counter()
            tau = np.asarray(eng.inverse_dynamics(params, qa, qda, qdda), dtype=float)
            seconds = time.perf_counter() - t0
        native = eng.native_inverse_dynamics(params, qa, qda, qdda)
        native = None if native is None else np.asarray(native, dtype=float)
        out[name] = EngineRun(name, tau, native, metrics.eq48_error(tau, tau_paper),
                              None if native is None else metrics.eq48_error(native, tau_paper), seconds)
    return out


def pairwise_agreement(taus: dict[str, np.ndarray]) -> dict[str, float]:
    """{"a/b": max_{t,i} eq. 48 of b against a} for every pair, a listed before b in ``taus``."""
    return {f"{a}/{b}": float(np.max(metrics.eq48_error(taus[a], taus[b])))
            for a, b in itertools.combinations(taus, 2)}


__all__ = ["AGREEMENT_TOLERANCE", "EngineRun", "pairwise_agreement", "resolve_engines", "run_engines"]
