"""The validation suite: drive the paper's model and the multibody engine with identical actuated-joint
motions and compare their actuator forces (eq. 48 of the paper), then report.

Modules, imports pointing one way (run -> report -> figures -> results -> metrics, findings, cases
-> trajectories -> the models):

- :mod:`.cases`: the case files (TOML under ``validation/``), loaded and validated.
- :mod:`.trajectories`: the analytic motions of the cases, with exact derivatives.
- :mod:`.metrics`: eq. 48, eq. 51, the contributions' shares, the motor-limit flags (arrays only).
- :mod:`.findings`: our finding for a case, in words, from its summary (beside the metrics).
- :mod:`.results`: :class:`~.results.CaseResult`, the CSV tables and the run's summary.
- :mod:`.engines`: which multibody engines run, their inverse dynamics along a case and their
  pairwise agreement.
- :mod:`.forward`: the forward-dynamics cross-validation (each model's forces drive the other's
  simulation).
- :mod:`.run`: run one case or a list of them; write the outputs atomically.
- :mod:`.figures`: the per-case figures (like the paper's Figs 8-13), the sliders' motion, each
  engine over time, the native-API figure and the robot from the engine's frames (PDF, PNG);
  :mod:`.interactive` their interactive counterparts and the 3D robot view (HTML).
- :mod:`.report`: report.html (self-contained) and report.pdf; :mod:`.engines_report` their
  engines section.
- :mod:`.tables`: every table of a run, built once from its summary (the reports, the terminal,
  the documents' blocks); :mod:`.prose`: the sentences the documents quote from a run.
- :mod:`.bench`: the benchmark behind ``icaro bench``.

The command line (``icaro validate``, ``icaro cases``, ``icaro bench``) is in :mod:`icaro.cli`.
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
