r"""One step of the classical fourth-order Runge–Kutta method on a second-order system, written once
for every simulation of icaro (the paper's model, the closed-chain algebra, Pinocchio's own paths,
the control plant).

The state is (q, v) with :math:`\dot q = v`, :math:`\dot v = a(t, q, v)`; q lives in a Euclidean
space (each joint one coordinate, nq = nv), so a configuration moves by q + h v. One step of h:

.. math::
    v_1 &= v, & a_1 &= a(t, q, v_1),\\
    v_2 &= v + \tfrac h2 a_1, & a_2 &= a(t + \tfrac h2,\ q + \tfrac h2 v_1,\ v_2),\\
    v_3 &= v + \tfrac h2 a_2, & a_3 &= a(t + \tfrac h2,\ q + \tfrac h2 v_2,\ v_3),\\
    v_4 &= v + h\,a_3, & a_4 &= a(t + h,\ q + h\,v_3,\ v_4),

.. math::
    q^+ = q + \tfrac h6 (v_1 + 2 v_2 + 2 v_3 + v_4), \qquad
    v^+ = v + \tfrac h6 (a_1 + 2 a_2 + 2 a_3 + a_4).

Fourth order: the error of one step is O(h⁵), that of a run over a fixed time O(h⁴) when a is smooth.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

Acceleration = Callable[[float, np.ndarray, np.ndarray], np.ndarray]
"""``a(t, q, v) -> v̇``: s, the configuration, its rate -> the rate's rate, the shape of v."""


def rk4_step(a: Acceleration, t: float, q: np.ndarray, v: np.ndarray, h: float,
             a1: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One classical RK4 step of ``h`` from (q, v) at ``t`` (module docstring): (q⁺, v⁺, a₁).

    ``a`` is called for the stages in order, once each: a₁ (unless the caller passes it, computed
    already at (t, q, v), e.g. with the outputs it records at the sample), a₂, a₃, a₄. a₁ is
    returned either way (the sample's acceleration). New arrays; q, v and a₁ are not modified.
    """
    half = 0.5 * h
    if a1 is None:
        a1 = a(t, q, v)
    v2 = v + half * a1
    a2 = a(t + half, q + half * v, v2)
    v3 = v + half * a2
    a3 = a(t + half, q + half * v2, v3)
    v4 = v + h * a3
    a4 = a(t + h, q + h * v3, v4)
    sixth = h / 6.0
    return q + sixth * (v + 2.0 * v2 + 2.0 * v3 + v4), v + sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4), a1


__all__ = ["Acceleration", "rk4_step"]
