"""The control study's files: the runs' CSVs (:data:`CSV_COLUMNS`), rms_error.csv, the reports and
summary.json (:func:`write_outputs`)."""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from .._files import to_json
from .metrics import RunOutput
from .plant import LoopResult

CSV_COLUMNS: tuple[str, ...] = ("t_s",) + tuple(
    f"{name}_{i}_{unit}"
    for name, unit in (("qa_ref", "m"), ("qa", "m"), ("qa_meas", "m"), ("qda_ref", "m_s"), ("qda", "m_s"),
                       ("qda_meas", "m_s"), ("e", "m"), ("tau_cmd", "n"), ("tau", "n"), ("saturated", "flag"))
    for i in (1, 2, 3)
) + ("platform_error_m", "closure_residual")
"""Columns of ``runs/<case>/<controller>.csv``: t (s); per slider i the reference, the plant's and the
measured positions (m) and velocities (m/s), the error e = q_ref − q_a (m), the commanded and the
applied forces (N), 1 where the command was clipped; the platform position error |p − p_ref| (m)
and the weld residual (rad / m). No timing: the same inputs give the same bytes."""


def _run_columns(r: LoopResult) -> np.ndarray:
    return np.column_stack([r.t, r.qa_ref, r.qa, r.qa_meas, r.qda_ref, r.qda, r.qda_meas, r.error, r.tau_cmd,
                            r.tau, r.saturated.astype(float), np.linalg.norm(r.p - r.p_ref, axis=1), r.residual])


def write_run_csv(path: Path, r: LoopResult) -> None:
    """The table of :func:`run_frame` as CSV, 12 significant digits (deterministic text; numpy's
    writer, several times faster than pandas' on these sizes)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(path, _run_columns(r), fmt="%.12g", delimiter=",", header=",".join(CSV_COLUMNS), comments="",
               encoding="utf-8")


def mkparent(path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def run_csv_path(folder: Path, case: str, controller: str) -> Path:
    """Where the CSV of (case, controller) goes in an output folder."""
    return Path(folder) / "runs" / case / f"{controller}.csv"


def rms_table_frame(summary: dict[str, Any]):
    """RMS tracking error norm, m: cases × controllers, as a pandas DataFrame (NaN: not completed)."""
    import pandas as pd

    rows = {case: {ctrl: (m["rms_error_norm_m"] if m.get("completed") else math.nan) for ctrl, m in runs.items()}
            for case, runs in summary["cases"].items()}
    frame = pd.DataFrame.from_dict(rows, orient="index", columns=summary["controllers"])
    frame.index.name = "case"
    return frame


def write_outputs(folder: Path, summary: dict[str, Any], outputs: Sequence[RunOutput], *, reports: bool = True,
                  progress: Callable[[str], None] | None = None, started: float | None = None) -> None:
    """Write the CSVs, the figures and reports (unless ``reports`` is false) and summary.json into
    ``folder`` (which the caller makes safe: ``icaro control`` writes into the temporary folder of
    :func:`icaro._output.output_directory`).

    ``started``: the ``time.perf_counter()`` of the command's start; summary.json then records the
    whole wall time as ``timing_s.total`` (inputs, simulations, outputs), written last."""
    say = progress or (lambda _m: None)
    folder = Path(folder)
    start = time.perf_counter()
    for o in outputs:
        path = run_csv_path(folder, o.case, o.controller)
        if not path.exists():  # run_study(csv_folder=folder) wrote them already
            write_run_csv(path, o.result)
    rms_table_frame(summary).to_csv(folder / "rms_error.csv", float_format="%.6g", lineterminator="\n")
    if reports:
        from .report import write_reports

        say("writing figures and reports ...")
        write_reports(folder, summary, outputs)
    timing = summary.setdefault("timing_s", {})
    timing["outputs"] = time.perf_counter() - start
    if started is not None:
        timing["total"] = time.perf_counter() - started
    (folder / "summary.json").write_text(to_json(summary), encoding="utf-8")


__all__ = ["CSV_COLUMNS", "mkparent", "rms_table_frame", "run_csv_path", "write_outputs", "write_run_csv"]
