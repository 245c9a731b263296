r"""The paper's model traced symbolically: one CasADi SX graph per generated C function.

Nothing here restates the model. The single-state arithmetic of :mod:`icaro.paper` is written
with plain operators and no branch on the state (:func:`icaro.paper.dynamics.one_state_forces`,
:func:`icaro.paper.forward.one_state_bias_and_mass`, :func:`icaro.paper.forward.one_state_accelerations`,
and below them :func:`icaro.paper.dynamics._leg_forces`, eqs 40-47, 49, 50); those functions are
called here on CasADi ``SX`` symbols instead of floats, which records their operations as an
expression graph (``x ** 0.5`` becomes a square root; values shared by Python variables stay
shared nodes, so the graph is already the common-subexpression form of the code). A change to the
model therefore changes the traced graphs and the C that :mod:`icaro.codegen.emit` writes from them.

The identification regressor is not traced separately: the leg constants are linear in the
standard inertial parameters π (:func:`icaro.paper.dynamics.inertial_constants`), so the model
traced with π as symbols is τ(q_a, q̇_a, q̈_a; π) = Y π, and Y = ∂τ/∂π (CasADi's exact symbolic
Jacobian). That Y does not depend on π is checked on the graph (:class:`~icaro.errors.IcaroError`
otherwise, which would mean the model lost its linearity).

Every traced function also returns the three legs' q_3 (m), for the reach check the emitted C
makes before it writes any output.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from ..errors import IcaroError
from ..paper.dynamics import VARIANTS, _constants, _leg_constants, inertial_constants, one_state_forces
from ..paper.forward import one_state_accelerations, one_state_bias_and_mass
from ..paper.regressor import N_STANDARD
from ..params import Params

ARGUMENTS: dict[str, tuple[str, str]] = {
    "qa": ("slider positions q_a (q_{1,i}), m", "3"),
    "qda": ("slider velocities, m/s", "3"),
    "qdda": ("slider accelerations, m/s^2", "3"),
    "tau": ("motor forces (motor i on slider i along +a_i), N", "3"),
}
"""The inputs of the generated functions: what they are and their length (all in frame {0})."""


@dataclass(frozen=True)
class Traced:
    """One generated function: its graph and what the header says of it.

    Attributes:
        name: the C name without the prefix (``inverse_dynamics``, ``mass_matrix``, ...).
        inputs: names of the input arrays, keys of :data:`ARGUMENTS`.
        output: name of the output array.
        size: length of the output array (doubles).
        layout: the output's layout and units, for the header.
        doc: one line saying what the function computes (with the paper's equations).
        function: the CasADi function (inputs) -> (output, q_3 of the three legs).
    """

    name: str
    inputs: tuple[str, ...]
    output: str
    size: int
    layout: str
    doc: str
    function: ca.Function


def _symbols(names: tuple[str, ...]) -> dict[str, ca.SX]:
    return {n: ca.SX.sym(n, 3) for n in names}


def _scalars(x: ca.SX) -> list[ca.SX]:
    return [x[j] for j in range(x.shape[0])]


def _function(name: str, syms: dict[str, ca.SX], output: list, q3: tuple) -> ca.Function:
    """(inputs) -> (output, q_3): the graph with its repeated subexpressions merged (``ca.cse``:
    the legs recompute q_a - c where they share an axis; the trace keeps each Python operation)."""
    n = len(output)
    both = ca.cse(ca.vertcat(*output, *q3))
    # live_variables off: every node keeps its own work slot, so the emitter names each value once.
    return ca.Function(name, list(syms.values()), [both[:n], both[n:]],
                       list(syms), ["out", "q3"], {"live_variables": False})


def trace(params: Params) -> tuple[Traced, ...]:
    """Every function of the generated library for ``params``, in the order of the header.

    - ``inverse_dynamics[_no_coriolis|_diagonal_mass]``: τ (eq. 47; V dropped; M' of eqs 49, 50);
    - ``inverse_dynamics_parts[...]``: τ and its parts τ_M, τ_V, τ_G;
    - ``mass_matrix``: M(q_a); ``bias``: V + G; ``gravity``: G;
    - ``forward_dynamics[...]``: q̈_a = M⁻¹ (τ − V − G) (eq. 47 solved, same variants);
    - ``regressor``: Y of τ = Y π (3 x 50, row-major).
    """
    k, gravity = _constants(params)
    g = list(gravity)
    out: list[Traced] = []
    for variant in VARIANTS:
        suffix = "" if variant == "full" else f"_{variant}"
        what = {"full": "eq. 47", "no_coriolis": "V dropped: M q''_a + G, after eq. 47",
                "diagonal_mass": "M' = diag M, eqs 49, 50"}[variant]
        s = _symbols(("qa", "qda", "qdda"))
        M, V, G, q3 = one_state_forces(k, g, _scalars(s["qa"]), _scalars(s["qda"]), _scalars(s["qdda"]), variant)
        total = [M[j] + V[j] + G[j] for j in range(3)]
        out.append(Traced(f"inverse_dynamics{suffix}", tuple(s), "tau", 3, "tau[3], N",
                          f"inverse dynamics, total motor forces tau = tau_M + tau_V + tau_G ({what})",
                          _function(f"inverse_dynamics{suffix}", s, total, q3)))
        out.append(Traced(f"inverse_dynamics_parts{suffix}", tuple(s), "forces", 12,
                          "forces[12] = (tau[3], tau_M[3], tau_V[3], tau_G[3]), N",
                          f"inverse dynamics and its inertia, Coriolis/centripetal and gravity parts ({what})",
                          _function(f"inverse_dynamics_parts{suffix}", s, total + M + V + G, q3)))
    zero = [0.0, 0.0, 0.0]
    s = _symbols(("qa",))
    _, M, q3 = one_state_bias_and_mass(k, g, _scalars(s["qa"]), zero)
    out.append(Traced("mass_matrix", ("qa",), "M", 9, "M[9] = M(q_a) row-major 3 x 3 (symmetric), kg",
                      "mass matrix M(q_a) of eq. 47", _function("mass_matrix", s, [x for row in M for x in row], q3)))
    s = _symbols(("qa", "qda"))
    bias, _, q3 = one_state_bias_and_mass(k, g, _scalars(s["qa"]), _scalars(s["qda"]))
    out.append(Traced("bias", ("qa", "qda"), "vg", 3, "vg[3] = V + G, N",
                      "velocity products and gravity V(q_a, q'_a) + G(q_a) of eq. 47",
                      _function("bias", s, bias, q3)))
    s = _symbols(("qa",))
    _, _, G, q3 = one_state_forces(k, g, _scalars(s["qa"]), zero, zero)
    out.append(Traced("gravity", ("qa",), "g", 3, "g[3] = G, N", "gravity forces G(q_a) of eq. 47",
                      _function("gravity", s, G, q3)))
    for variant in VARIANTS:
        suffix = "" if variant == "full" else f"_{variant}"
        what = {"full": "M^-1 (tau - V - G)", "no_coriolis": "M^-1 (tau - G)",
                "diagonal_mass": "M'^-1 (tau - V - G), M' = diag M"}[variant]
        s = _symbols(("qa", "qda", "tau"))
        qdda, q3 = one_state_accelerations(k, g, _scalars(s["qa"]), _scalars(s["qda"]), _scalars(s["tau"]), variant)
        out.append(Traced(f"forward_dynamics{suffix}", tuple(s), "qdda", 3, "qdda[3], m/s^2",
                          f"forward dynamics, eq. 47 solved for the accelerations: q''_a = {what}",
                          _function(f"forward_dynamics{suffix}", s, qdda, q3)))
    out.append(_regressor(params, g))
    return tuple(out)


def _regressor(params: Params, g: list[float]) -> Traced:
    """Y = ∂τ/∂π of the model traced with symbolic π (module docstring), row-major (3, 50)."""
    pi = ca.SX.sym("pi", N_STANDARD)
    k = _leg_constants(params, inertial_constants(_scalars(pi)))
    s = _symbols(("qa", "qda", "qdda"))
    M, V, G, q3 = one_state_forces(k, g, _scalars(s["qa"]), _scalars(s["qda"]), _scalars(s["qdda"]))
    tau = ca.vertcat(*(M[j] + V[j] + G[j] for j in range(3)))
    Y = ca.densify(ca.jacobian(tau, pi))
    if ca.depends_on(Y, pi):
        raise IcaroError("codegen: the traced forces are not linear in the standard parameters")
    rows = [Y[r, j] for r in range(3) for j in range(N_STANDARD)]
    return Traced("regressor", tuple(s), "Y", 3 * N_STANDARD,
                  f"Y[{3 * N_STANDARD}] = Y row-major 3 x {N_STANDARD} (columns: icaro.paper.regressor.STANDARD_NAMES), "
                  "N per kg, kg m, kg m^2",
                  "identification regressor Y(q_a, q'_a, q''_a) of tau = Y pi (full model)",
                  _function("regressor", s, rows, q3))
