r"""Inverse dynamics of I.Ca.Ro. by screw theory and virtual work: eqs (40)-(50) of the paper.

The paper's model, numpy only (importing this module never imports Pinocchio):

.. math:: \tau = M(q_a)\,\ddot q_a + V(q_a, \dot q_a) + G(q_a)      (47)

τ_i is the force motor i exerts on slider i along +a_i (docs/model.md section 4), in newtons. Every body
of the parameter set counts, the U-joint crosses included (they only translate with D_i); to
reproduce the paper's model, which neglects them, pass ``params.without("cross")``.

Simplified models: ``"no_coriolis"`` drops V (τ ≈ M q̈_a + G, the simplification the paper draws from
eq. 47's split, unnumbered); ``"diagonal_mass"`` replaces M by M' = diag(M_11, M_22, M_33) (eq. 50),
τ_M' = M' q̈_a (eq. 49), and keeps V and G.

Two evaluations of the same sum
-------------------------------
:func:`inverse_dynamics_by_bodies` is eq. (46) word for word: the wrench of every one of the 13
bodies (eq. 40), its twist Jacobian J_{j,i} in {0} (eqs 28-37, :mod:`icaro.paper.screws`), and the
generic virtual-work sum τ = -Σ J_{j,i}ᵀ F_{j,i} of :mod:`icaro.paper.virtual_work`.

:func:`inverse_dynamics`, the one to call, evaluates the same sum factorised. Every body of leg i
moves with the leg's joint rates q̇_{j,i} = (q̇_1, q̇_2, q̇_3), and these are linear in q̇_a
(eqs 23, 24): q̇_{j,i} = T_i q̇_a with rows T_i = (a_iᵀ; (a_i × s_{3,i})ᵀ / q_{3,i}; s_{3,i}ᵀ). So
J_{j,i} = J^{leg}_{j,i} T_i and eq. (46) becomes τ = Σ_i T_iᵀ Q_i + m_T (q̈_a - g), where Q_i =
-Σ_j J^{leg}_{j,i}ᵀ F_{j,i} is the generalised force of leg i's joints and m_T the mass that only
translates with the platform (the platform and the three crosses). Written in frame {A} of the leg,
whose axes are (a_i, a_i × s_3, -s_3), the leg's Jacobians are sparse and constant but for q_3,
so Q_i takes a closed form (see :func:`_leg_forces`). The tests hold the two evaluations equal to
1e-12; the factorised one is what makes the model cheap enough for a 1 kHz controller.
"""

from __future__ import annotations

import math
import weakref
from typing import Any, Literal, NamedTuple

import numpy as np

from . import virtual_work
from .._arrays import as_motion, as_states, same_shape
from ..errors import InputError
from .kinematics import check_reach
from ..params import Params
from .regressor import STANDARD_NAMES, standard_parameters
from .screws import body_kinematics, body_masses

Variant = Literal["full", "no_coriolis", "diagonal_mass"]
VARIANTS: tuple[str, ...] = ("full", "no_coriolis", "diagonal_mass")
"""The paper's model and its two simplifications (V dropped; M' of eqs 49, 50), the ``variant`` of :func:`inverse_dynamics`."""

CHUNK = 16384
"""Samples per block of the batch evaluation: it bounds the temporaries, about 1 kB per sample of
the block whatever N (tracemalloc peak less the output, reference set: 14 MB for
:func:`inverse_dynamics`, 17 MB for :func:`mass_matrix`), so 1e6 samples need their inputs, their
outputs and one block's temporaries."""

# Leg i's coordinates of a vector x of {0}: x[_PERM[i]] (R_iᵀ x, eq. 5, with R_i a permutation);
# back to {0}: x_leg[_INV[i]].
_PERM = np.array([[0, 1, 2], [1, 2, 0], [2, 0, 1]])
_INV = np.argsort(_PERM, axis=1)
_LEGS = np.arange(3)[:, None]


class Forces(NamedTuple):
    """Actuator forces and their three contributions, N, each of the input's shape.

    ``total = inertia + coriolis + gravity``: τ = τ_M + τ_V + τ_G (eq. 47).
    """

    total: np.ndarray
    inertia: np.ndarray
    coriolis: np.ndarray
    gravity: np.ndarray


class _LegConstants(NamedTuple):
    """Constants of the closed form of one leg's joint forces, from the parameter set (SI units).

    The eight inertial ones are linear in the standard inertial parameters π (:func:`inertial_constants`),
    so that τ, written with them, is linear in π: the identification regressor is its derivative."""

    m_a: float   # slider + link 1 + link 2: every body of the leg moves with q̇_1 along a_i
    m2: float    # link 2
    m2c2y: float  # link 2's first moments m_2 c_{2y}, m_2 c_{2z} in {B} (c_2: its centre of mass)
    m2c2z: float
    J: float     # I_xx of links 1 and 2 about the origins of {A} and {B}: K(q_3) = J - 2 m_2 c_{2z} q_3 + m_2 q_3²
    mc_y: float  # first moments m1 r1y + m2 c2y and m1 r1z of the links about the axis
    mc_z: float
    m_T: float   # platform + 3 crosses: they only translate with p
    e_r: float   # e / √2: D_i = p + e_i in leg coordinates is p_leg - e_r (0, 1, 1)
    c: float
    q3_lo: float
    q3_hi: float


INERTIAL_CONSTANTS: tuple[str, ...] = ("m_a", "m2", "m2c2y", "m2c2z", "J", "mc_y", "mc_z", "m_T")
"""The fields of the leg constants that carry the bodies' inertia, each linear in π (:func:`inertial_constants`)."""


def inertial_constants(pi: Any) -> dict[str, Any]:
    r"""The inertial constants of the closed form, linear in the standard parameters π.

    ``pi`` is indexable by the 50 entries of :data:`icaro.paper.regressor.STANDARD_NAMES` (five
    bodies of ten, (m, m c, I_O) each, in :data:`icaro.params.BODY_NAMES` order): floats, or the
    symbols of a trace (:mod:`icaro.codegen.trace`), which is why it does plain arithmetic only.

    - m_a = m_slider + m_1 + m_2, m_2, (m_2 c_{2y}, m_2 c_{2z}) of link 2 in {B};
    - J = I_{O,xx} of link 1 + I_{O,xx} of link 2 (about the origins of {A} and {B}, along a_i), so
      that link 2's parallel-axis term about a_i at the stroke q_3 is in K = J - 2 m_2 c_{2z} q_3 + m_2 q_3²;
    - mc_y = m_1 c_{1y} + m_2 c_{2y}, mc_z = m_1 c_{1z};
    - m_T = m_platform + 3 m_cross (the mass that only translates with p).
    """
    j = STANDARD_NAMES.index  # the entry of π by its name, <parameter>_<body>
    return {
        "m_a": pi[j("m_slider")] + pi[j("m_link1")] + pi[j("m_link2")],
        "m2": pi[j("m_link2")],
        "m2c2y": pi[j("my_link2")],
        "m2c2z": pi[j("mz_link2")],
        "J": pi[j("Ixx_link1")] + pi[j("Ixx_link2")],
        "mc_y": pi[j("my_link1")] + pi[j("my_link2")],
        "mc_z": pi[j("mz_link1")],
        "m_T": pi[j("m_platform")] + 3.0 * pi[j("m_cross")],
    }


_CONSTANTS: "weakref.WeakKeyDictionary[Params, tuple[_LegConstants, tuple[float, float, float]]]" = (
    weakref.WeakKeyDictionary()
)


def _constants(params: Params) -> tuple[_LegConstants, tuple[float, float, float]]:
    """The leg constants and gravity of a parameter set, computed once per (immutable) set."""
    try:
        return _CONSTANTS[params]
    except KeyError:
        out = _CONSTANTS[params] = (_leg_constants(params), tuple(float(x) for x in params.gravity))
        return out


def _leg_constants(params: Params, inertial: dict[str, Any] | None = None) -> _LegConstants:
    """The leg constants of a parameter set; ``inertial`` replaces those of :func:`inertial_constants`
    (a trace passes symbols there)."""
    if inertial is None:
        inertial = {name: float(x) for name, x in inertial_constants(standard_parameters(params)).items()}
    return _LegConstants(
        **inertial,
        e_r=params.e / math.sqrt(2.0),
        c=params.c,
        q3_lo=params.q3_range[0],
        q3_hi=params.q3_range[1],
    )


def _leg_forces(k: _LegConstants, p_leg, v_leg, a_leg, g_leg, mass: bool = True) -> tuple[Any, ...]:
    r"""Leg i's share of τ_M, τ_V, τ_G, in leg coordinates, by virtual work on its joints.

    Arguments are the leg coordinates (x, y, z components, i.e. R_iᵀ x of eq. 5) of the platform
    position ``p_leg``, velocity ``v_leg`` = q̇_a, acceleration ``a_leg`` = q̈_a and gravity
    ``g_leg``, as tuples of floats (one sample) or arrays (a batch): the same arithmetic serves both.

    With D = p_leg - e/√2 (0, 1, 1), q_3 = |D_⊥| and s_3 = (0, s_y, s_z) (eqs 8, 9), the joint
    rates are q̇_1 = v_x, q̇_2 = (a × s_3)·v / q_3, q̇_3 = s_3·v (eqs 23, 24) and, at q̈_a = 0,
    q̈_2 = -2 q̇_3 q̇_2 / q_3, q̈_3 = q_3 q̇_2² (eq. 39). In {A} (axes a, a × s_3, -s_3) the leg's
    kinetic energy is

    .. math:: T = \tfrac12 m_a \dot q_1^2 + \tfrac12 K(q_3) \dot q_2^2 - m_2 c_{2y} \dot q_2 \dot q_3
              + \tfrac12 m_2 \dot q_3^2, \quad K = J - 2 m_2 c_{2z} q_3 + m_2 q_3^2

    (K: moment of inertia of links 1 and 2 about a_i, J their I_xx about the origins of {A} and {B};
    c_2 link 2's centre of mass in {B}, r_2 = c_2 - q_3 e_z its offset from {A}'s origin). The
    joint forces -Σ_j J^{leg}_jᵀ F_j of the wrenches of eq. (40) are then

    - Q_1 = m_a q̈_1 - m_a g_x
    - Q_2 = K q̈_2 - m_2 c_{2y} q̈_3 + K' q̇_2 q̇_3 + (m_1 r_{1y} + m_2 c_{2y}) g·s_3
      + (m_1 r_{1z} + m_2 (c_{2z} - q_3)) g·(a × s_3)
    - Q_3 = m_2 q̈_3 - m_2 c_{2y} q̈_2 - ½ K' q̇_2² - m_2 g·s_3,   K' = 2 (m_2 q_3 - m_2 c_{2z}),

    and the leg adds T_iᵀ Q_i = a Q_1 + (a × s_3) Q_2 / q_3 + s_3 Q_3 to τ (eq. 46). Every term
    carries exactly one inertial constant of :func:`inertial_constants`: τ is linear in π.
    Only I_xx of links 1 and 2 enters: ω = q̇_2 a_i, and the rest of ω × Iω is a moment across a_i
    that the joints carry.

    Plain arithmetic and ``** 0.5`` only (no branch, no numpy call): the same code runs on floats,
    on arrays and on the symbols of :mod:`icaro.codegen.trace`, which turns it into C.

    Returns:
        (τ_M, τ_V, τ_G, q_3, (M_yy, M_zz, M_yz)): the first three as (x, y, z) tuples in leg
        coordinates; q_3 for the reach check; and the leg's share of the mass matrix in leg
        coordinates (its xx entry is m_a, the others zero), or None when ``mass`` is false.
    """
    m_a, m2, m2c, m2cz, J, mc_y, mc_z, _m_T, e_r, _c, _q3_lo, _q3_hi = k
    p_x, p_y, p_z = p_leg
    Dy, Dz = p_y - e_r, p_z - e_r
    q3 = (Dy * Dy + Dz * Dz) ** 0.5
    inv_q3 = 1.0 / q3
    sy, sz = Dy * inv_q3, Dz * inv_q3           # s_3; a × s_3 = (0, -sz, sy)

    v_x, v_y, v_z = v_leg
    q2d = (sy * v_z - sz * v_y) * inv_q3
    q3d = sy * v_y + sz * v_z
    a_x, a_y, a_z = a_leg
    q2dd = (sy * a_z - sz * a_y) * inv_q3       # the parts proportional to q̈_a
    q3dd = sy * a_y + sz * a_z
    b2 = -2.0 * q3d * q2d * inv_q3              # the velocity products (J̇ q̇)
    b3 = q3 * q2d * q2d

    m2r2z = m2cz - m2 * q3                      # m_2 (c_2z - q_3): link 2's first moment along -s_3 in {A}
    K = J - (m2cz + m2r2z) * q3                 # J - 2 m_2 c_2z q_3 + m_2 q_3²
    dK = -2.0 * m2r2z

    g_x, g_y, g_z = g_leg
    g_s = sy * g_y + sz * g_z                   # g·s_3
    g_w = sy * g_z - sz * g_y                   # g·(a × s_3)

    # Joint forces (Q_1, Q_2 / q_3, Q_3) of each contribution, then T_iᵀ Q = (Q_1, s_y Q_3 - s_z Q_2 / q_3,
    # s_z Q_3 + s_y Q_2 / q_3) in leg coordinates (written out: this also runs on floats, once per leg).
    Q2 = (K * q2dd - m2c * q3dd) * inv_q3
    Q3 = m2 * q3dd - m2c * q2dd
    tau_M = (m_a * a_x, sy * Q3 - sz * Q2, sz * Q3 + sy * Q2)
    Q2 = (K * b2 - m2c * b3 + dK * q2d * q3d) * inv_q3
    Q3 = m2 * b3 - m2c * b2 - 0.5 * dK * q2d * q2d
    tau_V = (0.0, sy * Q3 - sz * Q2, sz * Q3 + sy * Q2)
    Q2 = (mc_y * g_s + (mc_z + m2r2z) * g_w) * inv_q3
    Q3 = -m2 * g_s
    tau_G = (-m_a * g_x, sy * Q3 - sz * Q2, sz * Q3 + sy * Q2)
    if not mass:
        return tau_M, tau_V, tau_G, q3, None
    # T_iᵀ diag-block(m_a, [[K, -m2c], [-m2c, m2]]) T_i in the (y, z) plane of leg coordinates.
    Kq = K * inv_q3 * inv_q3
    cq = m2c * inv_q3
    M_yy = Kq * sz * sz + m2 * sy * sy + 2.0 * cq * sy * sz
    M_zz = Kq * sy * sy + m2 * sz * sz - 2.0 * cq * sy * sz
    M_yz = (m2 - Kq) * sy * sz - cq * (sy * sy - sz * sz)
    return tau_M, tau_V, tau_G, q3, (M_yy, M_zz, M_yz)


def _check_variant(variant: object) -> None:
    if not isinstance(variant, str) or variant not in VARIANTS:
        raise InputError(f"argument 'variant': expected one of {', '.join(VARIANTS)}, got {variant!r}")


def _is_one_state(qa: object) -> bool:
    """Whether ``qa`` looks like one state of shape (3,) (the scalar path); ragged input is not."""
    try:
        return np.shape(qa) == (3,)
    except ValueError:
        return False


def inverse_dynamics(
    params: Params,
    qa: object,
    qda: object,
    qdda: object,
    *,
    variant: Variant = "full",
) -> Forces:
    r"""Actuator forces for a motion of the actuated joints (eqs 40-47; 49, 50 for M').

    τ = M q̈_a + V + G (eq. 47) with τ_M = M q̈_a, τ_V the velocity products and τ_G gravity,
    evaluated by the factorised virtual-work sum of the module docstring, in blocks of
    :data:`CHUNK` samples (a single state takes a scalar path of the same arithmetic).

    Args:
        params: the parameter set.
        qa: actuated positions q_{1,i}, m, shape (3,) or (N, 3).
        qda: actuated velocities, m/s, same shape.
        qdda: actuated accelerations, m/s², same shape.
        variant: "full"; "no_coriolis" (τ_V dropped: τ ≈ M q̈_a + G, after eq. 47);
            "diagonal_mass" (τ_M' = M' q̈_a, M' = diag M, eqs 49, 50).

    Returns:
        :class:`Forces`, N, each field of the input's shape.

    Raises:
        InputError: wrong shapes or non-finite values, naming the argument and the sample.
        ReachError: a state outside the legs' reach or within the singularity margin, naming the
            sample and the leg.
    """
    _check_variant(variant)
    k, gravity = _constants(params)
    if _is_one_state(qa):
        return _inverse_dynamics_one(params, k, gravity, qa, qda, qdda, variant)
    qa, qda, qdda, single = as_motion(qa, qda, qdda)
    out = np.empty((4,) + qa.shape)
    for start in range(0, qa.shape[0], CHUNK):
        sl = slice(start, start + CHUNK)
        out[:, sl] = _inverse_dynamics_block(params, k, gravity, qa[sl], qda[sl], qdda[sl], variant, start)
    forces = Forces(*out)
    return Forces(*(x[0] for x in forces)) if single else forces


def _batch_leg_forces(params: Params, k: _LegConstants, gravity, qa, qda, qdda, *, mass: bool, offset: int = 0):
    """:func:`_leg_forces` of every leg of a block of samples (arrays (n, 3 legs) per component),
    then the reach check of the block (sample indices counted from ``offset``)."""
    def comps(x):
        return x[..., 0], x[..., 1], x[..., 2]

    # Leg coordinates: leg i's components of a vector of {0} are x[_PERM[i]]; the legs run side by side.
    with np.errstate(divide="ignore", invalid="ignore"):  # q_3 = 0 is reported just below
        out = _leg_forces(k, comps((qa - k.c)[:, _PERM]), comps(qda[:, _PERM]), comps(qdda[:, _PERM]),
                          comps(np.asarray(gravity)[_PERM]), mass=mass)
    q3 = out[3]
    if not ((q3 >= k.q3_lo) & (q3 <= k.q3_hi)).all():
        check_reach(params, qa, first_sample=offset)
    return out


def _to_base(x_leg) -> np.ndarray:
    """Σ_i R_i x_i: leg-coordinate vectors (x, y, z components, each (n, 3 legs)) summed in {0}, (n, 3)."""
    stacked = np.stack(np.broadcast_arrays(*x_leg), axis=-1)  # (n, leg, 3)
    return stacked[:, _LEGS, _INV].sum(axis=1)


def _inverse_dynamics_block(params, k, gravity, qa, qda, qdda, variant, offset) -> np.ndarray:
    """τ_total, τ_M, τ_V, τ_G of a block of samples, shape (4, n, 3)."""
    diagonal = variant == "diagonal_mass"
    tau_M, tau_V, tau_G, _, M_leg = _batch_leg_forces(params, k, gravity, qa, qda, qdda, mass=diagonal, offset=offset)
    out = np.empty((4,) + qa.shape)
    if diagonal:
        M_yy, M_zz, _ = M_leg
        out[1] = (_to_base((k.m_a, M_yy, M_zz)) + k.m_T) * qdda
    else:
        out[1] = _to_base(tau_M) + k.m_T * qdda
    out[2] = 0.0 if variant == "no_coriolis" else _to_base(tau_V)
    out[3] = _to_base(tau_G) - k.m_T * np.asarray(gravity)
    out[0] = out[1] + out[2] + out[3]
    return out


def _inverse_dynamics_one(params, k, gravity, qa, qda, qdda, variant) -> Forces:
    """The scalar path for one state (a control loop's call): :func:`one_state_forces` on floats."""
    try:
        q, v, acc = (x.tolist() if type(x) is np.ndarray else [float(y) for y in x] for x in (qa, qda, qdda))
        ok = len(v) == len(acc) == 3 and math.isfinite(sum(q) + sum(v) + sum(acc))
    except (TypeError, ValueError):
        ok = False
    if not ok:
        as_motion(qa, qda, qdda)  # raises the error the batch path gives
    try:
        M, V, G, q3 = one_state_forces(k, gravity, q, v, acc, variant)
    except ZeroDivisionError:  # q_3 = 0: D_i on the leg's axis
        q3 = (0.0, 0.0, 0.0)
    if not all(k.q3_lo <= x <= k.q3_hi for x in q3):
        check_reach(params, np.array(q))
    out = np.array([M[0] + V[0] + G[0], M[1] + V[1] + G[1], M[2] + V[2] + G[2], *M, *V, *G])
    return Forces(out[0:3], out[3:6], out[6:9], out[9:12])


def one_state_forces(k: _LegConstants, gravity, q, v, acc, variant: Variant = "full") -> tuple[list, list, list, tuple]:
    """τ_M, τ_V, τ_G of one state (eq. 47) and the three legs' q_3, unchecked: :func:`_leg_forces` per leg.

    ``q``, ``v``, ``acc`` (m, m/s, m/s²) and ``gravity`` (m/s²) are sequences of three scalars in {0}:
    floats (the single-sample path), or the symbols of :mod:`icaro.codegen.trace`. Returns three
    lists of three (N, in {0}) and the tuple (q_{3,1}, q_{3,2}, q_{3,3}) (m) for the caller's reach
    check (:func:`icaro.paper.kinematics.check_reach`); plain arithmetic only, no branch on the state.
    """
    diagonal = variant == "diagonal_mass"
    c = k.c
    M, V, G = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    q3s = []
    for i0, i1, i2 in _PERM_TUPLES:
        a_leg = (acc[i0], acc[i1], acc[i2])
        tau_M, tau_V, tau_G, q3, M_leg = _leg_forces(
            k, (q[i0] - c, q[i1] - c, q[i2] - c), (v[i0], v[i1], v[i2]), a_leg, (gravity[i0], gravity[i1], gravity[i2]),
            mass=diagonal)
        q3s.append(q3)
        if diagonal:
            tau_M = (k.m_a * a_leg[0], M_leg[0] * a_leg[1], M_leg[1] * a_leg[2])
        # Back to {0}: component j of leg coordinates is component perm[j] of {0}.
        M[i0] += tau_M[0]; M[i1] += tau_M[1]; M[i2] += tau_M[2]  # noqa: E702
        V[i0] += tau_V[0]; V[i1] += tau_V[1]; V[i2] += tau_V[2]  # noqa: E702
        G[i0] += tau_G[0]; G[i1] += tau_G[1]; G[i2] += tau_G[2]  # noqa: E702
    m_T = k.m_T
    M = [M[0] + m_T * acc[0], M[1] + m_T * acc[1], M[2] + m_T * acc[2]]
    if variant == "no_coriolis":
        V = [0.0, 0.0, 0.0]
    G = [G[0] - m_T * gravity[0], G[1] - m_T * gravity[1], G[2] - m_T * gravity[2]]
    return M, V, G, tuple(q3s)


_PERM_TUPLES = tuple(tuple(int(x) for x in row) for row in _PERM)


def mass_matrix(params: Params, qa: object) -> np.ndarray:
    """M(q_a) of eq. (47), kg, shape (3, 3) or (N, 3, 3): symmetric positive definite.

    M = m_T I + Σ_i R_i (T_iᵀ M^{leg}_i T_i) R_iᵀ, the factorised form of Σ J_{j,i}ᵀ Λ_{j,i} J_{j,i}
    (module docstring). Evaluated in blocks of :data:`CHUNK` samples, like :func:`inverse_dynamics`,
    so the temporaries stay small whatever N.
    """
    qa, single = as_states("qa", qa)
    k, gravity = _constants(params)
    M = np.empty((qa.shape[0], 3, 3))
    for start in range(0, qa.shape[0], CHUNK):
        sl = slice(start, start + CHUNK)
        M[sl] = _mass_matrix_block(params, k, gravity, qa[sl], start)
    return M[0] if single else M


def _mass_matrix_block(params: Params, k: _LegConstants, gravity, qa: np.ndarray, offset: int) -> np.ndarray:
    zero = np.zeros_like(qa)
    *_, M_leg = _batch_leg_forces(params, k, gravity, qa, zero, zero, mass=True, offset=offset)
    return _mass_in_base(k, M_leg)


def bias_and_mass_matrix(params: Params, qa: np.ndarray, qda: np.ndarray, *,
                         variant: Variant = "full") -> tuple[np.ndarray, np.ndarray]:
    """(V + G, M) of eq. (47) at checked states (N, 3), from one pass of the leg kinematics: what
    the forward dynamics q̈_a = M⁻¹(τ − V − G) needs. V is dropped for ``"no_coriolis"``;
    M is the full matrix whatever the variant. N and kg, shapes (N, 3) and (N, 3, 3).
    """
    _check_variant(variant)
    k, gravity = _constants(params)
    bias, M = np.empty(qa.shape), np.empty(qa.shape + (3,))
    for start in range(0, qa.shape[0], CHUNK):
        sl = slice(start, start + CHUNK)
        _, tau_V, tau_G, _, M_leg = _batch_leg_forces(params, k, gravity, qa[sl], qda[sl], np.zeros_like(qa[sl]),
                                                      mass=True, offset=start)
        bias[sl] = _to_base(tau_G) - k.m_T * np.asarray(gravity)
        if variant != "no_coriolis":
            bias[sl] += _to_base(tau_V)
        M[sl] = _mass_in_base(k, M_leg)
    return bias, M


def _mass_in_base(k: _LegConstants, M_leg_terms) -> np.ndarray:
    """M in {0}, (n, 3, 3), from the legs' (M_yy, M_zz, M_yz) in leg coordinates (each (n, 3 legs))."""
    M_yy, M_zz, M_yz = M_leg_terms
    n = np.shape(M_yy)[0]
    M_leg = np.zeros((n, 3, 3, 3))
    M_leg[..., 0, 0] = k.m_a
    M_leg[..., 1, 1], M_leg[..., 2, 2] = M_yy, M_zz
    M_leg[..., 1, 2] = M_leg[..., 2, 1] = M_yz
    # Row/column r of {0} is row/column _INV[i, r] of leg i's coordinates.
    return M_leg[:, _LEGS[:, :, None], _INV[:, :, None], _INV[:, None, :]].sum(axis=1) + k.m_T * np.eye(3)


def inverse_dynamics_by_bodies(
    params: Params,
    qa: object,
    qda: object,
    qdda: object,
    *,
    variant: Variant = "full",
) -> Forces:
    r"""The same forces by eq. (46) written out over the 13 bodies (the reference evaluation).

    For every body the wrench of eq. (40) is split in the part proportional to q̈_a, the
    velocity products and gravity, and the generic virtual-work sum of :mod:`icaro.paper.virtual_work`
    maps each part to the actuators: τ_M = M q̈_a with M = Σ Jᵀ Λ J, τ_V = -Σ Jᵀ F(q̈_a = 0, g = 0),
    τ_G = -Σ J_vᵀ m g. Same arguments, units and errors as :func:`inverse_dynamics`; some 40 times
    slower (20 000 random states: 0.79 s against 21 ms).
    """
    _check_variant(variant)
    qa, qda, qdda, single = as_motion(qa, qda, qdda)
    kin = body_kinematics(params, qa, qda)
    m = body_masses(params)
    M = virtual_work.mass_matrix(kin.jacobian, m, kin.inertia)
    if variant == "diagonal_mass":
        tau_M = np.einsum("nii,ni->ni", M, qdda)
    else:
        tau_M = np.einsum("nij,nj->ni", M, qdda)
    if variant == "no_coriolis":
        tau_V = np.zeros_like(tau_M)
    else:
        F_V = virtual_work.inertial_wrench(m, kin.inertia, kin.omega, kin.omega_dot_bias, kin.accel_bias, np.zeros(3))
        tau_V = virtual_work.generalized_forces(kin.jacobian, F_V)
    # Gravity acts on the force half only: τ_G = -Σ J_vᵀ m g.
    tau_G = -np.einsum("nbkj,b,k->nj", kin.jacobian[:, :, 3:, :], m, params.gravity)
    out = Forces(tau_M + tau_V + tau_G, tau_M, tau_V, tau_G)
    return Forces(*(x[0] for x in out)) if single else out


def kinetic_energy(params: Params, qa: object, qda: object) -> np.ndarray:
    """Kinetic energy of all bodies, J, shape () or (N,): Σ ½ m v_G² + ½ ωᵀ ^0I ω (from eq. 28's twists)."""
    qa, single = as_states("qa", qa)
    qda, _ = as_states("qda", qda)
    same_shape(("qa", "qda"), (qa, qda))
    kin = body_kinematics(params, qa, qda)
    twist = np.einsum("nbkj,nj->nbk", kin.jacobian, qda)
    energy = virtual_work.kinetic_energy(twist, body_masses(params), kin.inertia)
    return energy[0] if single else energy


def potential_energy(params: Params, qa: object) -> np.ndarray:
    """Gravitational potential energy of all bodies, J, shape () or (N,): -Σ m g·x_G (zero at {0})."""
    qa, single = as_states("qa", qa)
    kin = body_kinematics(params, qa, np.zeros_like(qa))
    U = -np.einsum("b,nbk,k->n", body_masses(params), kin.com, params.gravity)
    return U[0] if single else U
