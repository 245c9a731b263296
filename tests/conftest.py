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


@pytest.fixture(scope="session", autouse=True)
def _codegen_cache(tmp_path_factory):
    """The generated C libraries the tests compile go to a temporary cache, not the user's."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("ICARO_CACHE_DIR", str(tmp_path_factory.mktemp("icaro-cache")))
        yield
