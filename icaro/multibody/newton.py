"""Newton's method on the passive joints of the tree: the iteration every engine closes its loops
with, on that engine's own residual and Jacobian (neither comes from here).

With the actuated coordinates held, the passive ones q_P are moved by
:math:`\\delta q_P = -(\\partial r / \\partial q_P)^{-1} r(q)` until the engine's measure of the
weld error is below the tolerance; an unconverged q is never returned.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from ..errors import ClosureError

Evaluation = tuple[np.ndarray, float, Callable[[], np.ndarray]]
"""What an engine's ``evaluate(q)`` returns: the residual r (12,), its weld error (max |r| or the
engine's own measure, rad / m) and a callable giving ∂r/∂q (12, nq) at q, called only for a step."""


def close_by_newton(q0: np.ndarray, passive: object, evaluate: Callable[[np.ndarray], Evaluation], *,
                    tolerance: float, max_iterations: int, index: int) -> tuple[np.ndarray, float]:
    """(q, weld error) from ``q0`` by Newton steps on the ``passive`` coordinates.

    Raises:
        ClosureError: naming the sample ``index``, when ∂r/∂q_P is singular or the weld error is not
            below ``tolerance`` within ``max_iterations`` evaluations.
    """
    q = np.array(q0, dtype=float)
    err = math.inf
    for _ in range(max_iterations):
        r, err, jacobian = evaluate(q)
        if err < tolerance:
            return q, err
        try:
            q[passive] -= np.linalg.solve(jacobian()[:, passive], r)
        except np.linalg.LinAlgError:
            raise ClosureError(f"sample {index}: the closure Jacobian is singular (residual {err:.3g})") from None
        if not np.all(np.isfinite(q)):
            break
    raise ClosureError(f"sample {index}: Newton did not close the loops in {max_iterations} iterations "
                       f"(residual {err:.3g}, tolerance {tolerance:g})")
