"""Repeated timings as every benchmark of icaro records and prints them: the median, min and max of
the runs (:func:`timing_stats`), kept in a benchmark's results as ``<key>`` and ``<key>_range``
(:func:`put_timing`), and the ``min – max`` cell of a results table (:func:`range_cell`).
The machine the times were measured on is :mod:`icaro._machine`'s."""

from __future__ import annotations

import statistics


def timing_stats(samples: list[float]) -> dict[str, float]:
    """Median, min and max of repeated timings."""
    return {"median": statistics.median(samples), "min": min(samples), "max": max(samples)}


def put_timing(out: dict, key: str, stats: dict[str, float]) -> None:
    """Keep :func:`timing_stats`' ``stats`` in a benchmark's results ``out``: ``out[key]`` the median,
    ``out[key + "_range"]`` [min, max] (what :func:`range_cell` reads)."""
    out[key], out[key + "_range"] = stats["median"], [stats["min"], stats["max"]]


def range_cell(r: dict, key: str) -> str:
    """``"min – max"`` of the figure ``key`` of a benchmark's results (its ``<key>_range``), for a table."""
    lo, hi = r[key + "_range"]
    return f"{lo:.3g} – {hi:.3g}"


__all__ = ["put_timing", "range_cell", "timing_stats"]
