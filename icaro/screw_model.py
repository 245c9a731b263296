r"""Inverse dynamics of I.Ca.Ro. by screw theory and virtual work: eqs (40)-(50) of the paper.

The paper's model, numpy only (importing this module never imports Pinocchio):

.. math:: \tau = M(q_a)\,\ddot q_a + V(q_a, \dot q_a) + G(q_a)      (47)

τ_i is the force motor i exerts on slider i along +a_i (MODEL.md section 4), in newtons. Every body
of the parameter set counts, the U-joint crosses included (they only translate with D_i); to
reproduce the paper's model, which neglects them, pass ``params.without("cross")``.

Simplified models (eqs 49, 50): ``"no_coriolis"`` drops V; ``"diagonal_mass"`` replaces M by
M' = diag(M_11, M_22, M_33) (and keeps V and G).
"""

from __future__ import annotations

from typing import Literal, NamedTuple

import numpy as np

from . import virtual_work
from ._arrays import as_states, same_shape
from .params import Params
from .screws import body_kinematics, body_masses

Model = Literal["full", "no_coriolis", "diagonal_mass"]
MODELS: tuple[str, ...] = ("full", "no_coriolis", "diagonal_mass")


class Forces(NamedTuple):
    """Actuator forces and their three contributions, N, each of the input's shape.

    ``total = inertia + coriolis + gravity``: τ = τ_M + τ_V + τ_G (eq. 47).
    """

    total: np.ndarray
    inertia: np.ndarray
    coriolis: np.ndarray
    gravity: np.ndarray


def inverse_dynamics(
    params: Params,
    qa: object,
    qda: object,
    qdda: object,
    *,
    model: Model = "full",
) -> Forces:
    r"""Actuator forces for a motion of the actuated joints (eqs 40-47; 49, 50 for the simplified models).

    For every body, the wrench of gravity and inertia about its centre of mass (eq. 40) is split in
    the part proportional to q̈_a, the velocity products and gravity; virtual work (eq. 46),
    τ = -Σ J_{j,i}ᵀ F_{j,i}, maps each part to the actuators:
    τ_M = M q̈_a, τ_V = -Σ Jᵀ F(q̈_a = 0, g = 0), τ_G = -Σ J_vᵀ m g.

    Args:
        params: the parameter set.
        qa: actuated positions q_{1,i}, m, shape (3,) or (N, 3).
        qda: actuated velocities, m/s, same shape.
        qdda: actuated accelerations, m/s², same shape.
        model: "full", "no_coriolis" (V dropped) or "diagonal_mass" (M' = diag M, eq. 50).

    Raises:
        InputError: wrong shapes or non-finite values, naming the argument and the sample.
        ReachError: a state outside the legs' reach or within the singularity margin, naming the
            sample and the leg.
    """
    if model not in MODELS:
        from .errors import InputError

        raise InputError(f"argument 'model': expected one of {', '.join(MODELS)}, got {model!r}")
    a, single = as_states("qa", qa)
    ad, _ = as_states("qda", qda)
    add, _ = as_states("qdda", qdda)
    same_shape(("qa", "qda", "qdda"), (a, ad, add))

    k = body_kinematics(params, a, ad)
    m = body_masses(params)
    M = virtual_work.mass_matrix(k.jacobian, m, k.inertia)
    if model == "diagonal_mass":
        tau_M = np.einsum("nii,ni->ni", M, add)
    else:
        tau_M = np.einsum("nij,nj->ni", M, add)
    if model == "no_coriolis":
        tau_V = np.zeros_like(tau_M)
    else:
        F_V = virtual_work.inertial_wrench(m, k.inertia, k.omega, k.omega_dot_bias, k.accel_bias, np.zeros(3))
        tau_V = virtual_work.generalized_forces(k.jacobian, F_V)
    # Gravity acts on the force half only: τ_G = -Σ J_vᵀ m g.
    tau_G = -np.einsum("nbkj,b,k->nj", k.jacobian[:, :, 3:, :], m, params.gravity)
    out = Forces(tau_M + tau_V + tau_G, tau_M, tau_V, tau_G)
    return Forces(*(x[0] for x in out)) if single else out


def mass_matrix(params: Params, qa: object) -> np.ndarray:
    """M(q_a) of eq. (47), kg, shape (3, 3) or (N, 3, 3): symmetric positive definite."""
    a, single = as_states("qa", qa)
    k = body_kinematics(params, a, np.zeros_like(a))
    M = virtual_work.mass_matrix(k.jacobian, body_masses(params), k.inertia)
    return M[0] if single else M


def kinetic_energy(params: Params, qa: object, qda: object) -> np.ndarray:
    """Kinetic energy of all bodies, J, shape () or (N,): Σ ½ m v_G² + ½ ωᵀ ^0I ω."""
    a, single = as_states("qa", qa)
    ad, _ = as_states("qda", qda)
    same_shape(("qa", "qda"), (a, ad))
    k = body_kinematics(params, a, ad)
    twist = np.einsum("nbkj,nj->nbk", k.jacobian, ad)
    T = virtual_work.kinetic_energy(twist, body_masses(params), k.inertia)
    return T[0] if single else T


def potential_energy(params: Params, qa: object) -> np.ndarray:
    """Gravitational potential energy of all bodies, J, shape () or (N,): -Σ m g·x_G (zero at {0})."""
    a, single = as_states("qa", qa)
    k = body_kinematics(params, a, np.zeros_like(a))
    U = -np.einsum("b,nbk,k->n", body_masses(params), k.com, params.gravity)
    return U[0] if single else U
