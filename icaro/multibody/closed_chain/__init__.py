r"""The closed-chain algebra, written once: every engine calls it with its own primitives.

An engine supplies a :class:`~.tree.TreeModel` of the robot's spanning tree (its own closure
residual r(q), constraint Jacobian J_c, drift γ = J̇_c v, tree inverse dynamics, mass matrix,
bias, potential energy); this module closes the loops and solves the constrained dynamics with
nothing else. Joint vectors are in the description's joint order (nq = nv, one coordinate per joint).

**Structure** (:func:`analyse`, at an assembled configuration). The m closure rows need not be
independent (a planar loop closed by a weld: 6 rows of rank 3). Pivoted QR of J_cᵀ keeps
``rank`` independent rows J_r; the others are redundant. The motors are independent coordinates
by definition; pivoted QR on the passive block of J_r picks the ``rank`` best-conditioned passive
joints as the dependent ones, and the passive joints left over are idle mobilities (a rod spinning
about its own axis): the independent coordinates are the motors then the idle joints, and
mobility = nv − rank = their number. The square block :math:`J_d = J_r[:, \mathrm{dependent}]`
is invertible away from singularities; its condition number measures how close one is.

**Velocities and accelerations** (:func:`complete_velocity`, :func:`complete_acceleration`). With
the coordinates' rates given, :math:`J_r v = 0` and :math:`J_r \dot v + \gamma_r = 0` fix the
dependent ones: :math:`v_d = -J_d^{-1} J_{r,c}\,\dot q_c`,
:math:`\dot v_d = -J_d^{-1}(J_{r,c}\,\ddot q_c + \gamma_r)`; so :math:`v = N \dot q_c` with
:math:`N_c = I`, :math:`N_d = -J_d^{-1} J_{r,c}` (:func:`null_basis`), and :math:`J_c N = 0`.

**Inverse dynamics** (:func:`inverse_dynamics`). The tree's equations with the closure forces,
:math:`\tau_{tree}(q, v, \dot v) = M \dot v + b = S^\top \tau_c + J_c^\top \lambda`, S selecting
the coordinates. Multiplying by :math:`N^\top` (:math:`N^\top J_c^\top = 0`,
:math:`N^\top S^\top = I`) eliminates λ: :math:`\tau_c = N^\top \tau_{tree}`, unique whatever the
redundant rows. The dependent rows give :math:`J_d^\top \lambda_r = \tau_{tree,d}`, hence the
closure's generalised force :math:`J_c^\top\lambda = J_r^\top \lambda_r` (unique); λ itself is not
unique when rows are redundant, and the least-norm one is reported
(:math:`\lambda = (J_c^\top)^+ J_r^\top \lambda_r`). The forces on idle coordinates are what holds
them still (zero when the idle motion is decoupled from the rest).

**Forward dynamics** (:func:`forward_dynamics`), in the independent coordinates:
:math:`\dot v = N \ddot q_c + \dot v_0` (:math:`\dot v_0` the acceleration with
:math:`\ddot q_c = 0`) in the tree's equations, times :math:`N^\top`:
:math:`(N^\top M N)\,\ddot q_c = \tau_c - N^\top (b + M \dot v_0)`. :math:`N^\top M N` is the
mechanism's mass matrix; it needs no invertible tree M (massless leaves are fine).

**Assembly** (:func:`assemble`): damped Gauss–Newton (Levenberg–Marquardt) on every free joint,
projected onto the joint limits, from a given start, with deterministic restarts; and, sample by
sample along a motion (:func:`close`), Newton on the dependent joints with the coordinates held,
from the previous sample (continuation). Both use J_c as the residual's Jacobian: exact for the
position rows, first-order exact for the orientation rows (:mod:`.tree`), so Newton still
converges quadratically onto r = 0.

The algorithms, one module each: :mod:`.structure` (the structure and the blocks of J_c),
:mod:`.assembly` (assembly, Newton), :mod:`.continuation` (a motion closed sample by sample),
:mod:`.dynamics` (inverse and forward dynamics, simulation, energy); this package re-exports them.
"""

from __future__ import annotations

from .assembly import ASSEMBLY_TOLERANCE, assemble, close, close_or_none
from .continuation import ClosedMotion, close_motion
from .dynamics import (ClosedSimulation, CoordinateForce, Inverse, StateDynamics, energy_balance, forward_dynamics,
                       inverse_dynamics, kinetic_energy, project_to_coordinates, simulate, state_dynamics)
from .structure import (RANK_TOLERANCE, SINGULAR_CONDITION, Structure, analyse, complete_acceleration, complete_velocity,
                        null_basis)

__all__ = ["ASSEMBLY_TOLERANCE", "ClosedMotion", "ClosedSimulation", "CoordinateForce", "Inverse", "RANK_TOLERANCE", "SINGULAR_CONDITION", "StateDynamics", "Structure", "analyse", "assemble", "close", "close_motion", "close_or_none", "complete_acceleration", "complete_velocity", "energy_balance", "forward_dynamics", "inverse_dynamics", "kinetic_energy", "null_basis", "project_to_coordinates", "simulate", "state_dynamics"]
