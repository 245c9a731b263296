"""Shared fixtures: the reference parameter set and random states spread over the workspace cube
(the helpers themselves are in tests/helpers.py)."""

from __future__ import annotations

import pytest

import icaro
from tests.helpers import random_states


@pytest.fixture(scope="session")
def params() -> icaro.Params:
    return icaro.load_params()


@pytest.fixture(scope="session")
def states(params):
    return random_states(params, 200, seed=1)
