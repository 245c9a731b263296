"""Shared fixtures: the reference parameter set and random states spread over the workspace cube."""

from __future__ import annotations

import numpy as np
import pytest

import icaro
from icaro.kinematics import actuated_from_platform


@pytest.fixture(scope="session")
def params() -> icaro.Params:
    return icaro.load_params()


def random_states(params: icaro.Params, n: int, seed: int = 0, *, speed: float = 0.6, accel: float = 3.0):
    """n random (qa, qda, qdda) with p uniform in the workspace cube; m, m/s, m/s^2."""
    rng = np.random.default_rng(seed)
    lo, hi = params.workspace_bounds
    p = rng.uniform(lo, hi, size=(n, 3))
    qa = actuated_from_platform(params, p)
    qda = rng.uniform(-speed, speed, size=(n, 3))
    qdda = rng.uniform(-accel, accel, size=(n, 3))
    return qa, qda, qdda


@pytest.fixture(scope="session")
def states(params):
    return random_states(params, 200, seed=1)
