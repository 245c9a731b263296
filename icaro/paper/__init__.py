"""The paper's model of I.Ca.Ro. (Carbonari et al. 2013), numpy only: importing it never imports
Pinocchio or any other multibody engine, so a controller can deploy it with numpy alone.

Modules, imports pointing one way (dynamics -> screws, virtual_work -> kinematics -> params):

- :mod:`.kinematics`: position kinematics, eqs (1)-(11): inverse and forward kinematics, the 15
  joint positions, body poses, the reach check.
- :mod:`.screws`: differential kinematics with screws, eqs (12)-(39): joint and reciprocal
  screws, J_x, J_q, the constraint matrix A, body twist Jacobians and accelerations.
- :mod:`.virtual_work`: the generic virtual-work sum of eqs (40)-(46), for any mechanism.
- :mod:`.dynamics`: inverse dynamics τ = M q̈ + V + G (eq. 47), split into its parts, the
  simplified variants (V dropped; M' = diag M, eqs 49, 50), the mass matrix and the energies.
- :mod:`.forward`: forward dynamics q̈_a = M⁻¹(τ − V − G) (eq. 47 solved for q̈_a) and an RK4
  simulation of the 3-dof model.

Public surface::

    inverse_dynamics(params, qa, qda, qdda, *, variant="full") -> Forces(total, inertia, coriolis, gravity)
    mass_matrix(params, qa) -> M
    forward_dynamics(params, qa, qda, tau, *, variant="full") -> qdda
    simulate(params, qa0, qda0, tau_of_t, dt, duration, *, variant="full") -> PaperSimulation(t, qa, qda, qdda, tau)
    kinetic_energy(params, qa, qda), potential_energy(params, qa)
    VARIANTS = ("full", "no_coriolis", "diagonal_mass")
"""

from .dynamics import (
    VARIANTS,
    Forces,
    Variant,
    inverse_dynamics,
    inverse_dynamics_by_bodies,
    kinetic_energy,
    mass_matrix,
    potential_energy,
)
from .forward import PaperSimulation, forward_dynamics, simulate

__all__ = [
    "VARIANTS",
    "Forces",
    "PaperSimulation",
    "Variant",
    "forward_dynamics",
    "inverse_dynamics",
    "inverse_dynamics_by_bodies",
    "kinetic_energy",
    "mass_matrix",
    "potential_energy",
    "simulate",
]
