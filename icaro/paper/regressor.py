r"""The paper's model as a linear regression on the inertial parameters: τ = Y(q_a, q̇_a, q̈_a) π.

Numpy only. Every term of eq. (46), τ = -Σ_{j,i} J_{j,i}ᵀ F_{j,i}, is linear in the standard
inertial parameters of the bodies. Per body type of the parameter set (:data:`icaro.params.BODY_NAMES`;
the three legs share theirs) the ten standard parameters are, in Pinocchio's order,

.. math:: \pi_b = (m,\; m c_x,\; m c_y,\; m c_z,\; I_{xx},\; I_{xy},\; I_{yy},\; I_{xz},\; I_{yz},\; I_{zz})

with c the centre of mass and I the inertia *about the origin of the body's frame* (not the
centre of mass), both along that frame's axes ({S}, {A}, {B}, {C}, {1}: :data:`icaro.params.BODY_FRAMES`):
I_O = I_G + m (|c|² 1 - c cᵀ). Units: kg, kg m, kg m². π stacks the five bodies, 50 entries
(:data:`STANDARD_NAMES`: ``m_slider``, ``mx_slider``, ..., ``Izz_platform``; a leg body's entry is
the parameter of *one* leg's body).

Derivation. For a body with frame origin O, orientation ^0R, angular velocity ω, angular
acceleration ω̇ and origin acceleration a_O (all from the screw kinematics of eqs 28-39), the
Newton-Euler wrench of eq. (40) moved to O and written in the body frame (subscript b) is

.. math:: f_b = m\,(a_b - g_b) + [\dot\omega_b]_\times\, mc + [\omega_b]_\times^2\, mc

.. math:: n_b = I_O \dot\omega_b + \omega_b \times I_O \omega_b + mc \times (a_b - g_b)

(the wrench the body needs, inertia less gravity: F_{j,i} of eq. 46 is its opposite), and the body
adds J_Oᵀ (^0R n_b; ^0R f_b) to τ, J_O being the twist Jacobian (ω; v_O) of eq. (28) at the frame's
origin; the wrench is in the (m; f) layout of :mod:`icaro.paper.virtual_work`, which pairs with a
twist (ω; v) by the plain dot product. The kinematics of the origins are those :func:`icaro.paper.screws.body_kinematics`
gives for bodies whose centres of mass sit at their frames' origins (the parameter set with every
``com`` set to zero), so the regressor reuses the paper model's screws and Jacobians unchanged.

Splitting the accelerations as in eq. (47) gives Y = Y_M + Y_V + Y_G: Y_M from J q̈_a (ω = 0, no
gravity), Y_V from the velocity products (ω = J_ω q̇_a, ω̇ and a_O the J̇ q̇_a terms of eq. 39),
Y_G from gravity alone (a_O - g = -g).
"""

from __future__ import annotations

from dataclasses import replace
from typing import NamedTuple

import numpy as np

from .._arrays import as_motion
from ..errors import InputError, ParamsError
from ..params import BODY_NAMES, Body, Params
from .kinematics import body_poses, check_reach
from .screws import BODIES, body_kinematics

PARAMETERS_PER_BODY: tuple[str, ...] = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
"""The ten standard parameters of a body, Pinocchio's order (``Inertia.toDynamicParameters``)."""

STANDARD_NAMES: tuple[str, ...] = tuple(f"{p}_{b}" for b in BODY_NAMES for p in PARAMETERS_PER_BODY)
"""Names of the 50 entries of π: ``m_slider``, ``mx_slider``, ..., ``Izz_platform``."""

N_STANDARD = len(STANDARD_NAMES)

CHUNK = 1024
"""Samples per block: the per-body temporaries are (3, n, 13, 6, 10) floats, about 20 MB a block."""

_BODY_TYPE = np.array([BODY_NAMES.index(name) for name, _ in BODIES])  # body type of each of the 13 bodies


class Regressor(NamedTuple):
    """Y and its three parts (eq. 47), each of shape (3, 50) or (N, 3, 50); τ = Y π in N."""

    total: np.ndarray
    inertia: np.ndarray
    coriolis: np.ndarray
    gravity: np.ndarray


def body_parameters(body: Body) -> np.ndarray:
    r"""π_b of one body, shape (10,): (m, m c, I_O) with I_O = I_G + m (|c|² 1 - c cᵀ) (module doc)."""
    m, c = float(body.mass), np.asarray(body.com, dtype=float)
    I = body.inertia + m * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
    return np.array([m, *(m * c), I[0, 0], I[0, 1], I[1, 1], I[0, 2], I[1, 2], I[2, 2]])


def standard_parameters(params: Params) -> np.ndarray:
    """π of a parameter set, shape (50,), ordered as :data:`STANDARD_NAMES` (kg, kg m, kg m²)."""
    return np.concatenate([body_parameters(params.body(name)) for name in BODY_NAMES])


def body_from_parameters(name: str, pi_b: object) -> Body:
    r"""The :class:`Body` of π_b = (m, m c, I_O): c = mc / m, I_G = I_O - m (|c|² 1 - c cᵀ).

    Raises:
        InputError: ``pi_b`` is not 10 finite numbers.
        ParamsError: when π_b is not physical for that body: a negative mass, a first moment
            without mass, or an I_G that is not a valid inertia (the parameter set's own checks).
    """
    x = np.asarray(pi_b, dtype=float)
    if x.shape != (10,) or not np.all(np.isfinite(x)):
        raise InputError(f"argument 'pi_b' of body {name!r}: expected 10 finite numbers")
    m, mc = float(x[0]), x[1:4]
    if m < 0:
        raise ParamsError(f"body {name!r}: mass {m:g} kg is negative")
    if m == 0:
        if np.any(mc != 0):
            raise ParamsError(f"body {name!r}: first moment {mc.tolist()} kg m without mass")
        c = np.zeros(3)
    else:
        c = mc / m
    Ixx, Ixy, Iyy, Ixz, Iyz, Izz = x[4:]
    I_O = np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
    I_G = I_O - m * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
    return Body(name=name, mass=m, com=c, inertia=I_G)


def params_from_standard(params: Params, pi: object, *, source: str | None = None) -> Params:
    """``params`` (geometry, gravity, limits) with the bodies of π (shape (50,)), validated again.

    Raises:
        InputError: ``pi`` is not of shape (50,).
        ParamsError: π describes a body that is not physical (see :func:`body_from_parameters`).
    """
    x = np.asarray(pi, dtype=float)
    if x.shape != (N_STANDARD,):
        raise InputError(f"argument 'pi': expected shape ({N_STANDARD},), got {x.shape}")
    bodies = {name: body_from_parameters(name, x[10 * k:10 * k + 10]) for k, name in enumerate(BODY_NAMES)}
    return replace(params, bodies=bodies, source=source or f"{params.source} (bodies from π)")


def _frames_only(params: Params) -> Params:
    """The set with every centre of mass at its frame's origin: its body kinematics are the origins'."""
    bodies = {name: Body(name=name, mass=b.mass, com=np.zeros(3), inertia=b.inertia)
              for name, b in params.bodies.items()}
    return replace(params, bodies=bodies, source=f"{params.source} (frame origins)")


def _skew(w: np.ndarray) -> np.ndarray:
    """[w]×, shape (..., 3, 3)."""
    S = np.zeros(w.shape + (3,))
    S[..., 0, 1], S[..., 0, 2] = -w[..., 2], w[..., 1]
    S[..., 1, 0], S[..., 1, 2] = w[..., 2], -w[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -w[..., 1], w[..., 0]
    return S


def _inertia_map(w: np.ndarray) -> np.ndarray:
    """L(w) with I w = L(w) (Ixx, Ixy, Iyy, Ixz, Iyz, Izz), shape (..., 3, 6)."""
    L = np.zeros(w.shape + (6,))
    x, y, z = w[..., 0], w[..., 1], w[..., 2]
    L[..., 0, 0], L[..., 0, 1], L[..., 0, 3] = x, y, z
    L[..., 1, 1], L[..., 1, 2], L[..., 1, 4] = x, y, z
    L[..., 2, 3], L[..., 2, 4], L[..., 2, 5] = x, y, z
    return L


def _wrench_regressor(omega: np.ndarray, omega_dot: np.ndarray, acc: np.ndarray) -> np.ndarray:
    r"""A(ω, ω̇, a) with (n_b; f_b) = A π_b (module doc; (m; f) layout), body-frame inputs (..., 3); shape (..., 6, 10).

    ``acc`` is a_b - g_b, the origin's acceleration less gravity.
    """
    A = np.zeros(omega.shape[:-1] + (6, 10))
    Sw, Swd, Sa = _skew(omega), _skew(omega_dot), _skew(acc)
    # moment about O: I ω̇ + ω × I ω - [a]× mc
    A[..., :3, 4:] = _inertia_map(omega_dot) + Sw @ _inertia_map(omega)
    A[..., :3, 1:4] = -Sa
    # force: m a + ([ω̇]× + [ω]×²) mc
    A[..., 3:, 0] = acc
    A[..., 3:, 1:4] = Swd + Sw @ Sw
    return A


def _rotations(params: Params, qa: np.ndarray) -> np.ndarray:
    """^0R of the 13 bodies of :data:`icaro.paper.screws.BODIES` (from :func:`.kinematics.body_poses`),
    shape (N, 13, 3, 3)."""
    poses = body_poses(params, qa, check=False)
    n = qa.shape[0]
    R = np.empty((n, 13, 3, 3))
    Rl = R[:, :12].reshape(n, 3, 4, 3, 3)
    Rl[:, :, 0], Rl[:, :, 1], Rl[:, :, 2], Rl[:, :, 3] = poses.R_0S, poses.R_0A, poses.R_0B, poses.R_0C
    R[:, 12] = np.eye(3)
    return R


def _block(params: Params, frames: Params, a: np.ndarray, ad: np.ndarray, add: np.ndarray,
           offset: int, check: bool, split: bool) -> np.ndarray:
    """Y_M, Y_V, Y_G of a block of samples, shape (3 parts, n, 3, 50); Y alone, (1, n, 3, 50), if not split."""
    if check:
        check_reach(params, a, first_sample=offset)
    with np.errstate(divide="ignore", invalid="ignore"):
        kin = body_kinematics(frames, a, ad, check=False)
    R = _rotations(params, a)
    Rt = np.swapaxes(R, -1, -2)
    J = kin.jacobian                                   # (n, 13, 6, 3): (ω; v_O) in {0}
    n = a.shape[0]

    J_omega, J_v = J[:, :, :3], J[:, :, 3:]
    wd_M = (J_omega @ add[:, None, :, None])[..., 0]
    a_M = (J_v @ add[:, None, :, None])[..., 0]
    minus_g = np.broadcast_to(-np.asarray(params.gravity), (n, 13, 3))
    if split:
        # The three parts of eq. (47) side by side: (ω, ω̇, a_O - g) in {0}, shape (3 parts, n, 13, 3).
        zero = np.zeros((n, 13, 3))
        w = np.stack([zero, kin.omega, zero])
        wd = np.stack([wd_M, kin.omega_dot_bias, zero])
        acc = np.stack([a_M, kin.accel_bias, minus_g])
    else:
        w = kin.omega[None]
        wd = (wd_M + kin.omega_dot_bias)[None]
        acc = (a_M + kin.accel_bias + minus_g)[None]

    def body_frame(x):                                 # {0} vectors -> body frames: ^0Rᵀ x
        return (Rt @ x[..., None])[..., 0]

    A_b = _wrench_regressor(body_frame(w), body_frame(wd), body_frame(acc))   # (parts, n, 13, 6, 10)
    A_0 = np.concatenate([R @ A_b[..., :3, :], R @ A_b[..., 3:, :]], axis=-2)  # wrench in {0}
    Y13 = np.swapaxes(J, -1, -2) @ A_0                                        # (parts, n, 13, 3, 10)
    out = np.zeros((w.shape[0], n, 3, N_STANDARD))
    for t in range(len(BODY_NAMES)):
        out[:, :, :, 10 * t:10 * t + 10] = Y13[:, :, _BODY_TYPE == t].sum(axis=2)
    return out


def _stacked(params: Params, qa: object, qda: object, qdda: object, check: bool, split: bool
             ) -> tuple[np.ndarray, bool]:
    """:func:`_block` over every sample, block by block: (parts, N, 3, 50), and whether one state was given."""
    a, ad, add, single = as_motion(qa, qda, qdda)
    frames = _frames_only(params)
    out = np.empty((3 if split else 1,) + a.shape + (N_STANDARD,))
    for start in range(0, a.shape[0], CHUNK):
        sl = slice(start, start + CHUNK)
        out[:, sl] = _block(params, frames, a[sl], ad[sl], add[sl], start, check, split)
    return out, single


def regressor(params: Params, qa: object, qda: object, qdda: object, *, check: bool = True) -> Regressor:
    r"""Y(q_a, q̇_a, q̈_a) of τ = Y π (module doc), split as eq. (47): Y = Y_M + Y_V + Y_G.

    Only the geometry and gravity of ``params`` enter (its bodies do not): Y π for any π of
    :func:`standard_parameters` gives :func:`icaro.paper.dynamics.inverse_dynamics` of that set.

    Args:
        params: the parameter set (geometry c, e, q3_range and gravity).
        qa: m, shape (3,) or (N, 3); qda: m/s; qdda: m/s², same shape.
        check: the legs' reach check (an optimiser probing outside the workspace turns it off and
            keeps its own constraints; beyond the reach the result is meaningless or non-finite).

    Returns:
        :class:`Regressor`, each field (3, 50) or (N, 3, 50): N per unit of each standard parameter
        (N/kg, N/(kg m), N/(kg m²)).

    Raises:
        InputError: wrong shapes or non-finite values; ReachError: a state outside the legs' reach.
    """
    out, single = _stacked(params, qa, qda, qdda, check, True)
    res = Regressor(out[0] + out[1] + out[2], out[0], out[1], out[2])
    return Regressor(*(x[0] for x in res)) if single else res


def regressor_total(params: Params, qa: object, qda: object, qdda: object, *, check: bool = True) -> np.ndarray:
    """Y of :func:`regressor` alone, not split in its three parts (less work), (3, 50) or (N, 3, 50)."""
    out, single = _stacked(params, qa, qda, qdda, check, False)
    return out[0, 0] if single else out[0]


__all__ = [
    "N_STANDARD",
    "PARAMETERS_PER_BODY",
    "Regressor",
    "STANDARD_NAMES",
    "body_from_parameters",
    "body_parameters",
    "params_from_standard",
    "regressor",
    "regressor_total",
    "standard_parameters",
]
