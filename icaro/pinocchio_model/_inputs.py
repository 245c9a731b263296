"""Checks of the array arguments of the Pinocchio model: a state is shape (3,), a trajectory (N, 3)."""

from __future__ import annotations

import numpy as np

from ..errors import InputError


def as_samples(name: str, x: object) -> tuple[np.ndarray, bool]:
    """``x`` as a float array of shape (N, 3), and whether it was a single (3,) state.

    Raises:
        InputError: not numbers, a shape other than (3,) or (N, 3) with N >= 1, or a non-finite
            value (the message names the first bad sample).
    """
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"argument {name!r}: expected numbers of shape (3,) or (N, 3), got {type(x).__name__}") from None
    single = a.ndim == 1
    if single:
        a = a[None, :]
    if a.ndim != 2 or a.shape[1] != 3 or a.shape[0] == 0:
        raise InputError(f"argument {name!r}: expected shape (3,) or (N, 3) with N >= 1, got {np.shape(x)}")
    bad = ~np.all(np.isfinite(a), axis=1)
    if bad.any():
        k = int(np.argmax(bad))
        raise InputError(f"argument {name!r}: sample {k} holds a non-finite value {a[k].tolist()}")
    return a, single


def same_shape(named: dict[str, np.ndarray]) -> None:
    """Raise InputError unless every array of ``named`` has the same number of samples."""
    shapes = {n: a.shape for n, a in named.items()}
    if len(set(shapes.values())) > 1:
        desc = ", ".join(f"{n} {s[0]} samples" for n, s in shapes.items())
        raise InputError(f"arguments {', '.join(shapes)}: expected the same shape, got {desc}")
