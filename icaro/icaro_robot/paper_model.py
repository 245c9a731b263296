"""The paper's model of I.Ca.Ro. as an ``icaro check --model`` (the worked example of the option).

``icaro check urdf/icaro.urdf --gravity GX,GY,GZ --model icaro.icaro_robot.paper_model:forces`` gates the
paper's inverse dynamics (:func:`icaro.paper.inverse_dynamics` with :func:`icaro.load_params`)
against the engines' closed-chain forces on the same motion. I.Ca.Ro.'s independent coordinates
are its three motors, ``leg1_q1``, ``leg2_q1``, ``leg3_q1`` (the sidecar's order; no idle
mobility), the actuated positions q_{1,i} of the paper (m). ``urdf/icaro.urdf`` carries no gravity:
pass the parameter set's (``icaro.load_params().gravity``, −9.81·(1, 1, 1)/√3 m/s² for the bundled
one) with ``--gravity``.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError

COORDINATES = ("leg1_q1", "leg2_q1", "leg3_q1")


def forces(q_c: np.ndarray, qd_c: np.ndarray, qdd_c: np.ndarray) -> np.ndarray:
    """τ (N, 3), N, of the paper's model (eq. 47) for the motion (N, 3) of ``leg<i>_q1`` (m, m/s, m/s²).

    Raises:
        InputError: not three coordinates.
    """
    from .. import paper
    from ..params import load_params

    q_c = np.asarray(q_c, dtype=float)
    if q_c.ndim != 2 or q_c.shape[1] != 3:
        raise InputError(f"icaro.icaro_robot.paper_model.forces: expected I.Ca.Ro.'s coordinates {', '.join(COORDINATES)} "
                         f"(N, 3), got shape {q_c.shape}")
    return np.asarray(paper.inverse_dynamics(load_params(), q_c, qd_c, qdd_c).total, dtype=float)


__all__ = ["COORDINATES", "forces"]
