"""What the digital loop and a controller agree on: the reference at an instant and the call.

Kept apart from :mod:`.controllers` so that the plant (:mod:`.plant`), which must not use the
paper's model, imports these types without importing the model the controllers are built on.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np


class Reference(NamedTuple):
    """The reference at one instant: slider positions q_ref (m), velocities (m/s), accelerations
    (m/s²), each shape (3,), in the order of q_a."""

    qa: np.ndarray
    qda: np.ndarray
    qdda: np.ndarray


@runtime_checkable
class Controller(Protocol):
    """What the loop needs from a controller: a ``name`` and the call (see :mod:`icaro.control.controllers`)."""

    name: str

    def __call__(self, t: float, qa: np.ndarray, qda: np.ndarray, ref: Reference) -> np.ndarray:
        ...


__all__ = ["Controller", "Reference"]
