"""The validation suite: drive the paper's model and the multibody model with identical actuated-joint
motions and compare their actuator forces (eq. 48 of the paper), then report.

Modules, imports pointing one way (cli -> run -> cases, metrics, figures, report -> models):

- :mod:`.cases`: the case files (TOML under ``validation/``), loaded and validated.
- :mod:`.metrics`: eq. 48, eq. 51, the contributions' shares, the motor-limit flags (arrays only).
- :mod:`.run`: run one case or a list of them; write the outputs atomically.
- :mod:`.figures`: the per-case figures (like the paper's Figs 8-13) and the 3D sketch.
- :mod:`.report`: report.html (self-contained) and report.pdf.
- :mod:`.cli`: the ``icaro validate`` and ``icaro cases`` commands.
"""

from .cases import Case, default_cases_dir, load_case, load_cases
from .metrics import eq48_error, eq51_error, error_stats, gate_passed, motor_limits, shares

__all__ = [
    "Case",
    "default_cases_dir",
    "eq48_error",
    "eq51_error",
    "error_stats",
    "gate_passed",
    "load_case",
    "load_cases",
    "motor_limits",
    "shares",
]
