"""Repeated timings as every benchmark of icaro records and prints them: the median, min and max of
the runs (:func:`timing_stats`), and the ``min – max`` cell of a results table (:func:`range_cell`).
The machine the times were measured on is :mod:`icaro._machine`'s."""

from __future__ import annotations

import statistics


def timing_stats(samples: list[float]) -> dict[str, float]:
    """Median, min and max of repeated timings."""
    return {"median": statistics.median(samples), "min": min(samples), "max": max(samples)}


def range_cell(r: dict, key: str) -> str:
    """``"min – max"`` of the figure ``key`` of a benchmark's results (its ``<key>_range``), for a table."""
    lo, hi = r[key + "_range"]
    return f"{lo:.3g} – {hi:.3g}"


__all__ = ["range_cell", "timing_stats"]
