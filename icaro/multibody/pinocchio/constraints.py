"""Pinocchio's closed-loop constraints of any robot: the constraint models of its closures, the
share of welded inertia ``pin.constraintDynamics`` needs, and that solver with its one set of settings.

- :func:`constraint_models`: one ``pin.RigidConstraintModel`` per closure, ``CONTACT_6D`` for a weld,
  ``CONTACT_3D`` for a point contact, with Baumgarte stabilisation (:data:`BAUMGARTE_OMEGA`).
- :func:`share_welded_inertia`: why it exists. A joint whose subtree is massless (a CAD leaf link at
  a weld; I.Ca.Ro.'s legs 2 and 3 end on one) has no inertia, and ``pin.constraintDynamics``, whose
  KKT Cholesky pivots on the tree's joint-space inertia from the leaves up, returns NaN (Pinocchio
  4.1; a test pins this down). Bodies joined by a weld move as one rigid body whose spatial inertia
  is the sum of theirs, so sharing that sum among them changes neither the motion nor the forces on
  the joints, only how the internal weld wrenches split: an exact remedy, not a placeholder mass.
- :class:`ConstraintDynamics`: ``pin.constraintDynamics`` with its buffers and Pinocchio's one set of
  proximal settings (:data:`PROXIMAL_ACCURACY`, :data:`PROXIMAL_MU`, :data:`PROXIMAL_MAX_ITER`),
  written once for every forward path on Pinocchio's constrained dynamics: the engine's native path
  of any robot (:mod:`.native`), I.Ca.Ro.'s simulation (:mod:`icaro.icaro_robot.pinocchio`) and the
  control study's plant (:mod:`icaro.control.plant`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ...errors import ClosureError

BAUMGARTE_OMEGA = 20.0
"""rad/s, natural frequency of the constraint stabilisation: Kp = omega^2, Kd = 2 omega (critical
damping). Far above the robot's motion bandwidth (a few Hz), far below 1/dt of a 1 ms step."""

PROXIMAL_ACCURACY = 1e-12
"""The accuracy :class:`ConstraintDynamics` hands to ``pin.ProximalSettings`` (Pinocchio's stopping test on its proximal
iterates). What the tests hold is the result: the accelerations against a plain KKT solve."""

PROXIMAL_MU = 1e-8
"""The proximal regularisation μ of ``pin.constraintDynamics`` (its KKT matrix is
[[M, J_cᵀ], [J_c, −μ I]]). μ > 0 because redundant rows are normal in a closed chain (a planar loop
closed by a 3d contact or a weld, welds that repeat each other): with μ = 0 the KKT matrix is
singular there and the solve returns NaN or, where round-off leaves a tiny pivot, finite and wrong
accelerations (a tilted planar four-bar: 20 times too large; see the tests). The proximal iterations converge to the exact constrained
acceleration (λ_{k+1} solves the regularised system about λ_k; only the least-norm split of λ among
redundant rows is left unresolved, which the motion does not see) at the rate μ / (σ + μ), σ the
smallest non-zero eigenvalue of J_c M⁻¹ J_cᵀ; 1e-8 keeps that a few iterations on the robots tested
while keeping the pivots of the factorisation far from round-off (see the tests)."""

PROXIMAL_MAX_ITER = 10
"""Most proximal iterations per call. The accelerations have converged after 2 or 3 on the robots
tested (on I.Ca.Ro.'s 12 independent weld rows: 1 or 2); with redundant rows Pinocchio's own stopping test never fires (the split of λ among them is
undetermined), so every call there runs all 10 (a few µs more)."""


def proximal_settings() -> pin.ProximalSettings:
    """``pin.ProximalSettings`` of :data:`PROXIMAL_ACCURACY`, :data:`PROXIMAL_MU` and :data:`PROXIMAL_MAX_ITER`
    (read at each call, so at each :class:`ConstraintDynamics` built: a test patches one)."""
    return pin.ProximalSettings(PROXIMAL_ACCURACY, PROXIMAL_MU, PROXIMAL_MAX_ITER)


def share_welded_inertia(model: pin.Model, welds: list[tuple[int, int]]) -> pin.Model:
    r"""A copy of ``model`` with the spatial inertia of every set of welded bodies shared equally among them.

    Bodies joined by 6d welds (directly or through other welds) move as one rigid body once the loops
    are closed: its spatial inertia is the sum of theirs, and how that sum is split among them changes
    neither the closed-chain motion nor the forces on the joints, only how the internal weld wrenches
    split (an exact remedy, not a placeholder mass). A weld (a, b) relates the two joint frames by
    :math:`{}^{j_a}M_{j_b} = {}^{j_a}M_a\,({}^{j_b}M_b)^{-1}` (the frames a and b coincide), which
    carries inertias between them. Sets welded to the ground (joint 0) do not move and are left alone.
    """
    shared = pin.Model(model)
    neighbours: dict[int, list[tuple[int, pin.SE3]]] = {}
    for fa, fb in welds:
        A, B = model.frames[fa], model.frames[fb]
        if A.parentJoint == B.parentJoint:
            continue
        a_M_b = A.placement * B.placement.inverse()
        neighbours.setdefault(A.parentJoint, []).append((B.parentJoint, a_M_b))
        neighbours.setdefault(B.parentJoint, []).append((A.parentJoint, a_M_b.inverse()))
    seen: set[int] = set()
    for start in sorted(neighbours):
        if start in seen:
            continue
        placement = {start: pin.SE3.Identity()}  # ^{start}M_j for every member j, breadth first
        queue = [start]
        while queue:
            j = queue.pop(0)
            for k, j_M_k in neighbours[j]:
                if k not in placement:
                    placement[k] = placement[j] * j_M_k
                    queue.append(k)
        seen.update(placement)
        if 0 in placement:
            continue
        total = sum((placement[j].act(model.inertias[j]).toDynamicParameters() for j in placement),
                    np.zeros(10))
        share = pin.Inertia.FromDynamicParameters(total / len(placement))
        for j, s_M_j in placement.items():
            shared.inertias[j] = s_M_j.actInv(share)
    return shared


def constraint_models(model: pin.Model, closures: list[tuple[int, int, bool, str]]
                      ) -> pin.StdVec_RigidConstraintModel:
    """One ``pin.RigidConstraintModel`` per closure (frame id a, frame id b, weld?, name): ``CONTACT_6D``
    for a weld, ``CONTACT_3D`` for a point contact, placed at the two frames (LOCAL), with the
    Baumgarte gains Kp = ω², Kd = 2ω of :data:`BAUMGARTE_OMEGA`."""
    gains = pin.BaumgarteCorrectorParameters(BAUMGARTE_OMEGA**2, 2.0 * BAUMGARTE_OMEGA)
    cmodels = pin.StdVec_RigidConstraintModel()
    for fa, fb, weld, name in closures:
        A, B = model.frames[fa], model.frames[fb]
        kind = pin.ContactType.CONTACT_6D if weld else pin.ContactType.CONTACT_3D
        cm = pin.RigidConstraintModel(kind, model, A.parentJoint, A.placement, B.parentJoint, B.placement,
                                      pin.ReferenceFrame.LOCAL)
        cm.name = name
        cm.setBaumgarteCorrectorParameters(gains)
        cmodels.append(cm)
    return cmodels


class ConstraintDynamics:
    """``pin.constraintDynamics`` of a tree with its closures' constraint models (:func:`constraint_models`)
    under the proximal settings (:func:`proximal_settings`), with its working buffers
    made once (``initConstraintDynamics``).

    The buffers carry nothing from one call to the next (each call's v̇ is a function of its
    arguments alone), so one instance serves any sequence of calls.
    """

    def __init__(self, model: pin.Model, cmodels: pin.StdVec_RigidConstraintModel,
                 source: str) -> None:
        self.model, self.cmodels, self.settings, self.source = model, cmodels, proximal_settings(), source
        self.data = model.createData()
        self.cdatas = pin.StdVec_RigidConstraintData()
        for cm in cmodels:
            self.cdatas.append(cm.createData())
        pin.initConstraintDynamics(model, self.data, cmodels, self.cdatas)

    def __call__(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, where: str) -> np.ndarray:
        """v̇ (nv,) at (q, v) under the generalised forces τ (nv,), all in Pinocchio's order.

        Raises:
            ClosureError: a non-finite v̇ (a tree Pinocchio cannot factorise), naming ``where``.
        """
        a = pin.constraintDynamics(self.model, self.data, q, v, tau, self.cmodels, self.cdatas, self.settings)
        if not np.all(np.isfinite(a)):
            raise ClosureError(f"{self.source}: {where}: pin.constraintDynamics returned non-finite accelerations")
        return np.array(a)
