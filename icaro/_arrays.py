"""Shape and finiteness checks shared by the public functions that take states."""

from __future__ import annotations

import math

import numpy as np

from .errors import InputError


def as_states(name: str, x: object) -> tuple[np.ndarray, bool]:
    """``x`` as a float array of shape (N, 3), and whether it was a single state of shape (3,).

    Raises:
        InputError: naming ``name`` when the shape is not (3,) or (N, 3) or a value is not finite.
    """
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"argument '{name}': expected an array of numbers of shape (3,) or (N, 3)") from None
    single = a.ndim == 1
    if not ((single and a.shape == (3,)) or (a.ndim == 2 and a.shape[1] == 3 and a.shape[0] > 0)):
        raise InputError(f"argument '{name}': expected shape (3,) or (N, 3) with N >= 1, got {a.shape}")
    a2 = a.reshape(-1, 3)
    bad = ~np.isfinite(a2).all(axis=1)
    if bad.any():
        raise InputError(f"argument '{name}': non-finite value at sample {int(np.argmax(bad))}")
    return a2, single


def same_shape(names: tuple[str, ...], arrays: tuple[np.ndarray, ...]) -> None:
    """Raise InputError unless every array has the shape of the first."""
    for n, a in zip(names[1:], arrays[1:]):
        if a.shape != arrays[0].shape:
            raise InputError(
                f"argument '{n}': expected the same shape as '{names[0]}' {arrays[0].shape}, got {a.shape}"
            )


def as_motion(qa: object, qda: object, qdda: object, *, names: tuple[str, str, str] = ("qa", "qda", "qdda")
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
    """Three state arguments (positions, velocities, accelerations, or forces: ``names`` says, for
    the messages) as float arrays of shape (N, 3), and whether they were single states.

    Raises:
        InputError: as :func:`as_states`, or the three shapes differ.
    """
    a, single = as_states(names[0], qa)
    ad, _ = as_states(names[1], qda)
    add, _ = as_states(names[2], qdda)
    same_shape(names, (a, ad, add))
    return a, ad, add, single


def as_initial_state(qa0: object, qda0: object, dt: object, duration: object
                     ) -> tuple[np.ndarray, np.ndarray, float, float]:
    """The start of a simulation: one state (qa0 m, qda0 m/s, each shape (3,)), a step dt > 0 s and
    a duration >= 0 s, checked.

    Raises:
        InputError: naming the argument.
    """
    q0, s0 = as_states("qa0", qa0)
    v0, s1 = as_states("qda0", qda0)
    if not (s0 and s1):
        raise InputError("arguments 'qa0', 'qda0': expected one state of shape (3,)")
    return (q0[0], v0[0], *as_time_span(dt, duration))


def as_time_span(dt: object, duration: object, where: str = "arguments 'dt', 'duration'") -> tuple[float, float]:
    """(dt, duration) of a simulation, checked: a step dt > 0 s and a duration >= 0 s, finite numbers
    (a bool is not one).

    Raises:
        InputError: beginning with ``where``.
    """
    ok = all(isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool) for x in (dt, duration))
    if not (ok and math.isfinite(dt) and dt > 0 and math.isfinite(duration) and duration >= 0):
        raise InputError(f"{where}: expected a step dt > 0 and a duration >= 0 (s), got dt = {dt!r}, "
                         f"duration = {duration!r}")
    return float(dt), float(duration)


def as_joint_vector(name: str, value: object, n: int) -> np.ndarray:
    """A vector of ``n`` finite numbers (a tree's joints, in its description's order), checked.

    Raises:
        InputError: naming ``name``.
    """
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected {n} numbers (the joints in URDF order)") from None
    if a.shape != (n,) or not np.all(np.isfinite(a)):
        raise InputError(f"{name}: expected {n} finite numbers (the joints in URDF order), got shape {a.shape}")
    return a


def as_force(name: str, value: object) -> np.ndarray:
    """One actuator force vector (N, shape (3,)), checked; ``name`` says where it came from."""
    f, single = as_states(name, value)
    if not single:
        raise InputError(f"{name}: expected shape (3,), got {np.shape(value)}")
    return f[0]


def as_partial_motion(qa: object, qda: object | None = None, qdda: object | None = None
                      ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None, bool]:
    """Like :func:`as_motion`, with velocities and accelerations optional (accelerations need
    velocities): what a closed joint state is asked for.

    Raises:
        InputError: as :func:`as_states`, the shapes differ, or ``qdda`` comes without ``qda``.
    """
    arrays = {"qa": as_states("qa", qa)}
    if qda is not None:
        arrays["qda"] = as_states("qda", qda)
    if qdda is not None:
        if qda is None:
            raise InputError("argument 'qdda': needs qda as well")
        arrays["qdda"] = as_states("qdda", qdda)
    same_shape(tuple(arrays), tuple(a for a, _ in arrays.values()))
    get = {k: a for k, (a, _) in arrays.items()}
    return get["qa"], get.get("qda"), get.get("qdda"), arrays["qa"][1]


MAX_MAGNITUDE = 1e9
"""The largest magnitude of a number read from an input file (SI units): a robot of this family
has metres, kilograms, seconds and newtons of order 1; bounding every input at 1e9 keeps every
derived quantity (forces, norms, gains, sample counts) far from overflow."""


def real_number(value: object, *, limit: float = MAX_MAGNITUDE) -> float:
    """``value`` as a float: an int or a float (not a bool, a string, a date), finite, of magnitude
    at most ``limit``.

    Raises:
        ValueError: saying what is wrong (the caller names the key).
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"expected a number, got {shown(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise ValueError(f"expected a number of magnitude at most {limit:g}, got an integer of "
                         f"{len(str(abs(int(value))))} digits") from None
    if not math.isfinite(x):
        raise ValueError(f"expected a finite number, got {value!r}")
    if abs(x) > limit:
        raise ValueError(f"expected a number of magnitude at most {limit:g}, got {x:g}")
    return x


def real_array(value: object, shape: tuple[int, ...], *, limit: float = MAX_MAGNITUDE) -> np.ndarray:
    """``value`` (nested lists, or a numeric array) as a float array of ``shape``, every entry as
    :func:`real_number` wants it.

    Raises:
        ValueError: saying what is wrong.
    """
    want = "x".join(map(str, shape))
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in "iuf":
            raise ValueError(f"expected a {want} array of numbers, got an array of {value.dtype}")
        value = value.tolist()

    def walk(x: object, depth: int) -> object:
        if depth == len(shape):
            if isinstance(x, (float, np.floating)) and not math.isfinite(x):
                raise ValueError(f"expected finite numbers, got {shown(value)}")
            return real_number(x, limit=limit)
        if not isinstance(x, (list, tuple)) or len(x) != shape[depth]:
            raise ValueError(f"expected shape {want}, got {_shape_of(value, len(shape))}")
        return [walk(v, depth + 1) for v in x]

    return np.array(walk(value, 0), dtype=float).reshape(shape)


def _shape_of(value: object, depth: int) -> str:
    """The shape of nested lists as far as ``depth`` levels (the first element's at each level)."""
    dims = []
    while isinstance(value, (list, tuple)) and len(dims) < depth + 1:
        dims.append(len(value))
        value = value[0] if value else None
    return "x".join(map(str, dims)) if dims else "a scalar"


def shown(value: object) -> str:
    """``value`` for a message, never its whole repr: a YAML alias bomb (``&a [*a, *a, ...]`` nine
    levels deep) would print billions of items."""
    if isinstance(value, (str, float, bool)) or value is None:
        text = repr(value)
    elif isinstance(value, int):
        text = repr(value) if value.bit_length() < 200 else f"an integer of {value.bit_length()} bits"
    elif isinstance(value, (list, dict)):
        text = f"a {'list' if isinstance(value, list) else 'mapping'} of {len(value)} items"
    else:
        text = type(value).__name__
    return text if len(text) <= 80 else text[:77] + "..."
