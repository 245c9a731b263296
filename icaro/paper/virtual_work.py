"""The principle of virtual work for any mechanism whose body twists are linear in its coordinates.

Nothing here is specific to I.Ca.Ro.: given, for each body b, its twist Jacobian J_b (twist
(ω; v_G) = J_b q̇, angular part first, v_G the velocity of the centre of mass, all in one inertial
frame), its mass and inertia about the centre of mass in that frame, these functions give the
generalised forces. The same code serves the parallel robot (``icaro.paper.dynamics``) and, in the
tests, serial arms whose Jacobians come from Pinocchio.

Wrenches here are (moment; force), :data:`WRENCH_LAYOUT`, the layout dual to the twist (ω; v_G)
under the plain dot product (the screws of :mod:`icaro.paper.screws` are (f; m) instead).

Shapes: a leading batch shape ``...`` (samples), then B bodies, then the twist axis (6) and the n
coordinates: J has shape (..., B, 6, n), wrenches (..., B, 6), inertias (..., B, 3, 3), masses (B,)
or (..., B).
"""

from __future__ import annotations

import numpy as np

WRENCH_LAYOUT = "(m; f)"
"""A body wrench here is moment then force: F_bᵀ x_b is the power for the twist x_b = (ω; v_G)."""


def inertial_wrench(
    mass: np.ndarray,
    inertia: np.ndarray,
    omega: np.ndarray,
    omega_dot: np.ndarray,
    accel: np.ndarray,
    gravity: np.ndarray,
) -> np.ndarray:
    r"""Resultant of the gravity and inertia forces on each body about its centre of mass (eq. 40).

    .. math:: F_b = \begin{pmatrix} -I_b \dot\omega_b - \omega_b \times (I_b \omega_b) \\
              m_b (g - \dot v_{G,b}) \end{pmatrix}

    Args:
        mass: kg, (B,) or (..., B).
        inertia: ^0I_b about the centre of mass, kg m², (..., B, 3, 3).
        omega, omega_dot: rad/s and rad/s², (..., B, 3).
        accel: centre-of-mass acceleration, m/s², (..., B, 3).
        gravity: m/s², (3,) (pass zeros for the inertia-only part).

    Returns:
        Wrenches (moment; force), N m and N, shape (..., B, 6).
    """
    I_omega = np.einsum("...ij,...j->...i", inertia, omega)
    I_omega_dot = np.einsum("...ij,...j->...i", inertia, omega_dot)
    moment = -I_omega_dot - np.cross(omega, I_omega)
    force = np.asarray(mass)[..., None] * (np.asarray(gravity) - accel)
    return np.concatenate([moment, force], axis=-1)


def generalized_forces(jacobian: np.ndarray, wrench_mf: np.ndarray) -> np.ndarray:
    r"""Actuator forces that balance the bodies' wrenches by virtual work (eqs 42-46).

    With δx_b = J_b δq the virtual displacement of body b, the virtual work of the actuators,
    τᵀδq, and of the wrenches, Σ_b F_bᵀ δx_b, add to zero for every δq:

    .. math:: \tau = -\sum_b J_b^T F_b

    (the wrench is paired with the twist by the plain dot product: moment with ω, force with v_G).

    Args:
        jacobian: (..., B, 6, n).
        wrench_mf: (..., B, 6), layout (m; f), e.g. from :func:`inertial_wrench`.

    Returns:
        τ, (..., n): the generalised forces the actuators exert.
    """
    return -np.einsum("...bkj,...bk->...j", jacobian, wrench_mf)


def mass_matrix(jacobian: np.ndarray, mass: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    r"""The mass matrix of the canonical form (eq. 47), from the bodies' Jacobians.

    .. math:: M = \sum_b m_b J_{v,b}^T J_{v,b} + J_{\omega,b}^T I_b J_{\omega,b}

    so that ½ q̇ᵀ M q̇ is the kinetic energy and -Σ J_bᵀ F_b(q̈) = M q̈ for the inertia wrenches.

    Returns:
        M, (..., n, n), symmetric positive semi-definite.
    """
    J_omega = jacobian[..., :3, :]
    J_v = jacobian[..., 3:, :]
    m = np.asarray(mass)
    return np.einsum("...b,...bki,...bkj->...ij", np.broadcast_to(m, J_v.shape[:-2]), J_v, J_v) + np.einsum(
        "...bki,...bkl,...blj->...ij", J_omega, inertia, J_omega
    )


def kinetic_energy(twist: np.ndarray, mass: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    """T = Σ_b ½ m_b |v_G,b|² + ½ ω_bᵀ I_b ω_b, J, from twists (..., B, 6) (ω; v_G)."""
    omega, v_G = twist[..., :3], twist[..., 3:]
    m = np.asarray(mass)
    return 0.5 * (np.einsum("...b,...bk,...bk->...", np.broadcast_to(m, v_G.shape[:-1]), v_G, v_G)
                  + np.einsum("...bk,...bkl,...bl->...", omega, inertia, omega))
