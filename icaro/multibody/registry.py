"""The multibody engines icaro knows: one record of static facts each, and the one rule that picks
the engines of a run. Imports no engine and nothing heavy (the standard library alone), so that the
command line's help, its error messages and the reports read these facts where an engine is not
installed.

Adding an engine: its subpackage ``icaro.multibody.<name>`` (:data:`~icaro.multibody.tree.ENGINE_MODULE`:
``tree`` with ``load_model``, ``load_tree`` and ``FACTS``, the facts that depend on its code's settings;
``native``) and one :class:`EngineInfo` line in :data:`REGISTRY`.

The rule (:func:`choose_engines`), the same for ``icaro validate``, ``check``, ``bench``, ``control``
and ``identify``:

1. the reference engine (:data:`REFERENCE_ENGINE`, the first of :data:`REGISTRY`) always runs,
   first: the forces the others are compared with are its; it must be installed;
2. engines named (``--engines a,b``) must be known and installed: one that is not is an error
   naming the pip extra that installs it, never silently left out of what was asked;
3. none named: every installed engine runs, in :data:`REGISTRY` order; each that is not installed
   is named in a note (what the run leaves out, and the extra that adds it).
"""

from __future__ import annotations

import importlib.util
from importlib import resources
from typing import NamedTuple, Sequence

from ..errors import IcaroError


class EngineError(IcaroError, ValueError):
    """An engine that icaro does not know, or whose package is not installed."""


class EngineInfo(NamedTuple):
    """The static facts about one engine (readable without importing it).

    Attributes:
        name: the engine's name and subpackage, ``icaro.multibody.<name>`` (``--engines``).
        display: the name reports print.
        package: the Python package it imports (``importlib.util.find_spec`` tells whether it is installed).
        distribution: the PyPI distribution that provides ``package`` (its version is recorded with timings).
        extra: the pip extra of icaro that installs it (``pip install 'icaro[<extra>]'``).
        native_inverse_api: the engine's own inverse-dynamics call (``native.native_inverse_dynamics``).
        native_inverse_wrong: what the engine's own inverse dynamics gets wrong on a closed chain, in words.
        native_closures: how the engine's own forward path holds the loops, in a few words.
        native_forward_gated: (whether the engine's own closed-loop forward path is exact enough to
            gate, why): a compliant or regularised constraint solver is reported, not gated.
        native_forward_brief: the native forward path's nature in a few words (the lists of engines a
            report runs but does not gate).
        held_force: whether the engine's own simulation holds each step's generalised force over the
            step (the motors' work over step k is then exactly τ_k · Δq_k), rather than varying it
            within the step (RK4).
    """

    name: str
    display: str
    package: str
    distribution: str
    extra: str
    native_inverse_api: str
    native_inverse_wrong: str
    native_closures: str
    native_forward_gated: tuple[bool, str]
    native_forward_brief: str
    held_force: bool


REGISTRY: tuple[EngineInfo, ...] = (
    EngineInfo(
        name="pinocchio", display="Pinocchio", package="pinocchio", distribution="pin", extra="validation",
        native_inverse_api="pin.rnea", native_closures="rigid constraints (proximal KKT solve)",
        native_inverse_wrong=("pin.rnea on the spanning tree: the generalised forces that move the tree along "
                              "(q, v, a) with the loops cut, i.e. without the closure forces J_c^T lambda; Pinocchio "
                              "has no closed-chain inverse dynamics of its own, so on a closed chain these are not "
                              "the motor forces"),
        native_forward_gated=(True, "an exact KKT solve (the proximal iterations converge to the constrained "
                                    "acceleration: within 1e-11 relative of a plain KKT solve in the tests); the "
                                    "Baumgarte terms vanish on a closed state, so the run differs from the "
                                    "closed-chain motion by RK4's error and a residual the stabilisation keeps small"),
        native_forward_brief="exact KKT solve, RK4",
        held_force=False),
    EngineInfo(
        name="mujoco", display="MuJoCo", package="mujoco", distribution="mujoco", extra="mujoco",
        native_inverse_api="mj_inverse", native_closures="soft welds",
        native_inverse_wrong=("mj_inverse with the equality constraints on, at the exact closed-chain state: its soft "
                              "constraints carry (almost) no force when the motion already satisfies them, so "
                              "qfrc_inverse is the tree's own M a + b, not the closed chain's actuator forces (on "
                              "I.Ca.Ro. at the start of the harmonic case: 104 N per slider instead of 239 N, 0.56 "
                              "relative)."),
        native_forward_gated=(False, "MuJoCo's equality constraints are soft (a stiff spring-damper with a "
                                     "0.5 ms time constant): the loops open by micrometres, so its trajectory is "
                                     "reported, not gated."),
        native_forward_brief="stiff soft welds",
        held_force=True),
    EngineInfo(
        name="drake", display="Drake", package="pydrake", distribution="drake", extra="drake",
        native_inverse_api="CalcInverseDynamics", native_closures="compliant SAP welds",
        native_inverse_wrong=("CalcInverseDynamics on the spanning tree (gravity through "
                              "CalcForceElementsContribution): the tree's generalised forces for the closed-chain "
                              "motion; it ignores the closures, so no load passes across them and each chain carries "
                              "only its own bodies"),
        native_forward_gated=(False, "SAP's weld and ball constraints are compliant by construction (a stiff, "
                                     "near-rigid regularisation solved implicitly once per step): the loops yield a "
                                     "little and the answer is first order in dt; reported, not gated"),
        native_forward_brief="discrete SAP, compliant welds, first order",
        held_force=True),
)
"""Every engine icaro knows, in the order runs and reports list them; the first is the reference."""

ENGINES: tuple[str, ...] = tuple(e.name for e in REGISTRY)
"""The engines' names, in :data:`REGISTRY` order."""

REFERENCE_ENGINE: str = ENGINES[0]
"""The engine whose forces the others are compared with (rule 1 of the module docstring)."""

_BY_NAME = {e.name: e for e in REGISTRY}

ENGINE_MODULES: tuple[str, ...] = ("tree", "native")
"""The modules every engine subpackage has beside its ``__init__`` (:data:`~icaro.multibody.tree.ENGINE_MODULE`)."""


def info(name: str) -> EngineInfo:
    """The static facts of engine ``name``.

    Raises:
        EngineError: ``name`` is not one of :data:`ENGINES`.
    """
    if not isinstance(name, str) or name not in _BY_NAME:
        raise EngineError(f"unknown engine {name!r}: expected one of {', '.join(ENGINES)}")
    return _BY_NAME[name]


def display_name(name: str) -> str:
    """The name reports print for engine ``name`` (a name icaro does not know is printed as it is:
    a figure file written by another version)."""
    return _BY_NAME[name].display if name in _BY_NAME else name


def is_installed(name: str) -> bool:
    """Whether engine ``name``'s package is installed (a spec lookup: imports nothing).

    Raises:
        EngineError: an unknown name.
    """
    return importlib.util.find_spec(info(name).package) is not None


def why_not_runnable(name: str) -> str | None:
    """Why engine ``name`` cannot run (its package not installed: the extra that installs it; or a
    module of its subpackage missing), None when it can. Imports no engine: the subpackage's files
    are looked for among this package's (``importlib.resources``).

    Raises:
        EngineError: an unknown name.
    """
    e = info(name)
    if not is_installed(name):
        return f"{name}: its package {e.package!r} is not installed (pip install 'icaro[{e.extra}]')"
    folder = resources.files(__package__) / name  # this package's files (a zipped install too), nothing imported
    for module in ("__init__", *ENGINE_MODULES):
        if not (folder / f"{module}.py").is_file():
            return f"{name}: icaro.multibody.{name}{'' if module == '__init__' else '.' + module} is not available"
    return None


def distributions(names: Sequence[str]) -> dict[str, str]:
    """Engine name -> the PyPI distribution that provides it, for ``names`` (:func:`icaro._machine.machine`
    records their versions beside a timing).

    Raises:
        EngineError: an unknown name.
    """
    return {n: info(n).distribution for n in names}


def installed_engines() -> tuple[str, ...]:
    """The engines that can run here (:func:`why_not_runnable` None), in :data:`ENGINES` order."""
    return tuple(n for n in ENGINES if why_not_runnable(n) is None)


def parse_engine_list(text: str, option: str = "--engines") -> tuple[str, ...]:
    """``"pinocchio,mujoco"`` -> ("pinocchio", "mujoco"): names known, none empty, none twice.

    Raises:
        EngineError: an empty or unknown name (the message names ``option``).
    """
    names = tuple(s.strip() for s in text.split(","))
    if any(not n for n in names):  # "" and "a,,b" alike (split always gives one name at least)
        raise EngineError(f"{option}: expected a comma-separated list of {', '.join(ENGINES)}, got {text!r}")
    for n in names:
        if n not in _BY_NAME:
            raise EngineError(f"{option}: unknown engine {n!r}: expected one of {', '.join(ENGINES)}")
    return tuple(dict.fromkeys(names))


class Choice(NamedTuple):
    """The engines of a run (:func:`choose_engines`): the reference, every engine to run (the
    reference first, then :data:`ENGINES` order), notes on the engines left out."""

    reference: str
    engines: tuple[str, ...]
    notes: tuple[str, ...]


def choose_engines(names: Sequence[str] | None, option: str = "--engines") -> Choice:
    """The engines of a run by the rule of the module docstring.

    Args:
        names: the engines asked for (``--engines``, :func:`parse_engine_list`), or None for every
            engine that can run.
        option: the option the names came from, named in the messages.

    Raises:
        EngineError: a name icaro does not know, a named engine (or the reference) that cannot run
            (the message says why: the extra that installs it).
    """
    for n in names or ():
        info(n)
    reasons = {n: why_not_runnable(n) for n in ENGINES}
    if reasons[REFERENCE_ENGINE] is not None:
        raise EngineError(f"{option}: the reference engine cannot run: {reasons[REFERENCE_ENGINE]}")
    if names is not None:
        refused = [reasons[n] for n in ENGINES if n in names and reasons[n] is not None]
        if refused:
            raise EngineError(f"{option}: " + "; ".join(refused))
        wanted = set(names) | {REFERENCE_ENGINE}
        return Choice(REFERENCE_ENGINE, tuple(n for n in ENGINES if n in wanted), ())
    notes = tuple(f"{why}: left out" for n, why in reasons.items() if why is not None)
    return Choice(REFERENCE_ENGINE, tuple(n for n in ENGINES if reasons[n] is None), notes)


__all__ = ["Choice", "ENGINES", "ENGINE_MODULES", "EngineError", "EngineInfo", "REFERENCE_ENGINE", "REGISTRY",
           "choose_engines", "display_name", "distributions", "info", "installed_engines", "is_installed", "parse_engine_list",
           "why_not_runnable"]
