"""icaro.control.tables: each of the control study's tables built once from a summary, for the
report, the terminal and the documents' blocks (tools/readme.py renders them as Markdown)."""

import json
from pathlib import Path

from icaro.control import tables

ROOT = Path(__file__).resolve().parent.parent


def _small() -> dict:
    run = {"completed": True, "rms_error_norm_m": 12.34e-6, "rms_error_m": [1e-5, 2e-6, 0.0], "max_error_m": [3e-5, 1e-3, 0.0],
           "platform_error_max_m": 3.2e-5, "peak_force_n": [120.4, 80.0, 7.5], "saturation_fraction": [0.0, 0.25, 0.0],
           "compute_us": {"median": 41.26}, "closure_residual_max": 3.1e-12,
           "step_halving": {"rms_relative_change": 1e-4, "max_relative_change": 2e-4}}
    stopped = {"completed": False, "failure": "the plant left the workspace"}
    return {"controllers": ["pd", "computed_torque_full"],
            "cases": {"circle": {"pd": run, "computed_torque_full": {**run, "rms_error_norm_m": 9.9996e-4}},
                      "line": {"pd": stopped, "computed_torque_full": run}},
            "claims": [{"paper": "a claim", "numerator": "computed_torque_full", "denominator": "pd", "case": "circle",
                        "rms_numerator_m": 2e-6, "rms_denominator_m": 12.34e-6, "ratio": 0.162, "ratio_range": [0.1, 0.2],
                        "verdict": "holds: ..."}]}


def test_the_rms_table_for_the_report_and_the_documents():
    head, rows = tables.rms(_small())
    assert head == ["case", "PD", "CT full"]
    assert rows == [["circle", "12.3", "1e+03"], ["line", "n/a (stopped)", "12.3"]]
    head, rows = tables.rms_compact(_small())
    assert head == ["case", "PD", "computed torque, full"]
    assert rows == [["circle", "12.3", "1000"], ["line", "stopped", "12.3"]]


def test_a_cases_detail_and_a_stopped_run():
    head, rows = tables.case_detail(_small(), "circle")
    assert rows[0] == ["pd", "10 / 2 / 0", "1000", "32", "120 / 80 / 8", "0 / 25 / 0", "41.3", "0.02", "3.1e-12"]
    head, rows = tables.case_detail(_small(), "line")
    assert rows[0][:2] == ["pd", "stopped: the plant left the workspace"] and len(rows[0]) == len(head)


def test_the_claims_measured():
    assert tables.claims(_small())[1] == [["a claim", "CT full 2 µm vs PD 12.3 µm on circle", "0.162", "0.1 – 0.2",
                                           "holds: ..."]]
    assert tables.claims_compact(_small())[1][0][1] == (
        "computed torque, full 2 µm against PD 12.3 µm on circle: ratio 0.162 (0.1–0.2 over the cases)")


def test_the_committed_summary_builds_every_table():
    s = json.loads((ROOT / "docs/figures/control.json").read_text(encoding="utf-8"))
    for head, rows in [tables.rms(s), tables.claims(s), tables.rms_compact(s), tables.claims_compact(s),
                       *(tables.case_detail(s, c) for c in s["cases"])]:
        assert rows and all(len(r) == len(head) for r in rows)
