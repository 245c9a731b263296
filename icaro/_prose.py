"""Words the documents' sentences share (the studies' ``prose`` modules): a list in words, the
machine a run's times were measured on. The numbers by :mod:`icaro._numbers`."""

from __future__ import annotations

from typing import Any, Iterable

from ._numbers import sig


def and_list(xs: Iterable[str]) -> str:
    """a, b and c."""
    xs = list(xs)
    return xs[0] if len(xs) == 1 else ", ".join(xs[:-1]) + " and " + xs[-1]


def measured_on(m: dict[str, Any] | None) -> str:
    """The machine a run's times were measured on (``machine`` of its summary, :mod:`icaro._machine`):
    "on a 2-core <cpu> at a load average of 0.5 to 1.2"."""
    if not m:
        return "on a machine the summary does not describe"
    cpu = m.get("cpu_model") or m.get("processor") or "processor"
    load = [x for x in m.get("load_average", []) if x is not None]
    text = f"on a {m.get('cpus', '?')}-core {cpu}"
    if load:
        a, b = sig(min(load)), sig(max(load))
        text += f" at a load average of {a}" + ("" if a == b else f" to {b}")
    return text


__all__ = ["and_list", "measured_on"]
