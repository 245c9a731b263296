"""icaro.multibody.tree: the engine-module contract ENGINE_MODULE holds for every installed engine,
each name in the one module the contract gives it (the adapter ``tree``, the native checks
``native``) and in no other."""

from __future__ import annotations

import importlib
import re

import pytest

from icaro import multibody
from icaro.multibody.tree import ENGINE_MODULE, EngineFacts


def _contract() -> dict[str, list[str]]:
    """{module: [names]} as ENGINE_MODULE lists them: each paragraph opening with ``module`` is
    followed by an indented block of ``name: type`` or ``name(args) -> ...`` lines."""
    out: dict[str, list[str]] = {}
    module = None
    for line in ENGINE_MODULE.splitlines():
        opening = re.match(r"``(\w+)``", line)
        if opening:
            module = opening.group(1)
            out[module] = []
        elif line.startswith("    ") and line.strip() and module is not None:
            out[module].append(re.match(r"\s+(\w+)", line).group(1))
    return out


def test_the_contract_names_both_modules():
    assert _contract() == {"tree": ["FACTS", "load_model", "load_tree"],
                           "native": ["native_forward", "native_inverse_dynamics", "native_mass_matrix"]}


@pytest.mark.parametrize("engine", multibody.ENGINES)
def test_every_engine_provides_each_name_in_its_one_module(engine):
    if not multibody.is_available(engine):
        pytest.skip(f"{engine} is not installed")
    contract = _contract()
    modules = {m: importlib.import_module(f"icaro.multibody.{engine}.{m}") for m in contract}
    for name, module in modules.items():
        for attr in contract[name]:
            assert hasattr(module, attr), f"icaro.multibody.{engine}.{name} lacks {attr}"
            assert attr in module.__all__, f"icaro.multibody.{engine}.{name}.__all__ lacks {attr}"
            for other, elsewhere in modules.items():
                if other != name:
                    assert not hasattr(elsewhere, attr), f"{attr} is in icaro.multibody.{engine}.{other} too"
    assert isinstance(modules["tree"].FACTS, EngineFacts)
    assert multibody.facts(engine) is modules["tree"].FACTS
    for attr in contract["native"] + ["load_tree"]:
        assert callable(getattr(modules["native" if attr.startswith("native") else "tree"], attr))


@pytest.mark.parametrize("engine", multibody.ENGINES)
def test_every_native_forward_refuses_a_bad_step_or_state_in_one_line(engine):
    """native_forward checks its arguments the same way in every engine (icaro._arrays), before any
    work: dt = 0 was a ZeroDivisionError in one of them."""
    if not multibody.is_available(engine):
        pytest.skip(f"{engine} is not installed")
    from pathlib import Path

    import numpy as np

    from icaro.errors import InputError
    from icaro.multibody.mechanism import load_mechanism, tree_model

    m = load_mechanism(Path(__file__).resolve().parents[1] / "robots" / "four_bar.urdf")
    native = importlib.import_module(f"icaro.multibody.{engine}.native")
    tree = tree_model(m, engine)
    zero = np.zeros(m.nv)
    for dt, duration in ((0.0, 0.1), (-1e-3, 0.1), (1e-3, float("nan")), (True, 0.1)):
        with pytest.raises(InputError, match=r"^arguments 'dt', 'duration': expected a step dt > 0"):
            native.native_forward(tree, m.home, zero, lambda t: zero, dt, duration)
    with pytest.raises(InputError, match=rf"^v0: expected {m.nv} finite numbers"):
        native.native_forward(tree, m.home, zero[:-1], lambda t: zero, 1e-3, 0.1)


@pytest.mark.parametrize("engine", multibody.ENGINES)
def test_every_native_forward_refuses_a_wrong_force_naming_the_step_and_its_time(engine):
    """tau_of_t's answer is an argument too: the wrong number of forces, or a non-finite one, is an
    InputError naming the step and the time it was asked at, in every engine."""
    if not multibody.is_available(engine):
        pytest.skip(f"{engine} is not installed")
    from pathlib import Path

    import numpy as np

    from icaro.errors import InputError
    from icaro.multibody.mechanism import load_mechanism, tree_model

    m = load_mechanism(Path(__file__).resolve().parents[1] / "robots" / "four_bar.urdf")
    native = importlib.import_module(f"icaro.multibody.{engine}.native")
    tree, zero = tree_model(m, engine), np.zeros(m.nv)
    with pytest.raises(InputError, match=r"^tau_of_t at step 0 \(t = [0-9.e-]+ s\): expected"):
        native.native_forward(tree, m.home, zero, lambda t: zero[:-1], 1e-3, 0.01)
    with pytest.raises(InputError, match=r"^tau_of_t at step \d+ \(t = [0-9.e-]+ s\): expected") as bad:
        native.native_forward(tree, m.home, zero, lambda t: zero + (np.nan if t > 2.9e-3 else 0.0), 1e-3, 0.01)
    k, t = re.match(r"tau_of_t at step (\d+) \(t = ([0-9.e-]+) s\)", str(bad.value)).groups()
    # the first time asked past 2.9 ms, within its step (a stage's time, or the step's midpoint or start)
    assert 2.9e-3 < float(t) <= 3.5e-3 and int(k) * 1e-3 <= float(t) <= (int(k) + 1) * 1e-3


@pytest.mark.parametrize("engine", multibody.ENGINES)
def test_every_engine_refuses_an_unknown_link_in_frame_positions_as_a_bad_input(engine):
    """A frame a caller asks for is an argument: an unknown one is an InputError with the same one
    line in every engine (it was a DescriptionError in two of them), a known one is answered."""
    if not multibody.is_available(engine):
        pytest.skip(f"{engine} is not installed")
    from pathlib import Path

    import numpy as np

    from icaro.errors import InputError
    from icaro.multibody.mechanism import load_mechanism, tree_model

    m = load_mechanism(Path(__file__).resolve().parents[1] / "robots" / "four_bar.urdf")
    tree = tree_model(m, engine)
    links = m.description.links
    expected = rf"^frame 'nowhere': not a link of {re.escape(m.description.source)} \(its links: " \
               rf"{re.escape(', '.join(links))}\)$"
    for frames in (["nowhere"], [links[-1], "nowhere"]):
        with pytest.raises(InputError, match=expected):
            tree.frame_positions(m.home, frames)
    p = tree.frame_positions(m.home, list(links))
    assert p.shape == (len(links), 3) and np.all(np.isfinite(p))
