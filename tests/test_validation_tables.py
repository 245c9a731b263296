"""icaro.validation.tables: each of the validation study's tables built once from a summary, for
the reports, the terminal and the documents' blocks (tools/readme.py renders them as Markdown)."""

import json
from pathlib import Path

from icaro.validation import tables

ROOT = Path(__file__).resolve().parent.parent


def _case(gated: bool, err: float) -> dict:
    return {"gated": gated, "passed": err < 0.01, "samples": 101, "max_error": [err, 2 * err, 0.0],
            "mean_error": [err / 2, err, 0.0], "eq51_max_error": [0.18, 0.1, 0.05],
            "shares": {"inertia": [0.2, 0.25, 0.3], "coriolis": [1e-3, 1e-3, 1e-3], "gravity": [0.9996, 0.999, 0.98]},
            "motor_limits": {"max_force": [410.2, 300.0, 20.0], "force_exceeded": False, "speed_exceeded": True},
            "paper_finding": "tau_V negligible", "our_finding": "tau_V share 0.1 %",
            "engines": {"pinocchio": {"max_error": [1e-16, 2e-16, 3e-16], "native_max_error": None,
                                      "us_per_sample": 12.34}},
            "forward": {"pinocchio": {"max_deviation_m": [1e-9, 2e-9, 0.0], "gated": gated,
                                      "paper_from_engine": {"max_deviation_m": [3e-9]}}}}


def _small() -> dict:
    return {"engines": ["pinocchio"], "reference_engine": "pinocchio",
            "cases": {"circle": _case(True, 1e-16), "crosses": _case(False, 0.012)}}


def test_the_cases_for_the_reports_the_terminal_and_the_documents():
    head, rows = tables.cases(_small())
    assert head == list(tables.TABLE_HEADER) and len(rows) == 2 and all(len(r) == len(head) for r in rows)
    assert rows[0][3] == "1.0e-14 / 2.0e-14 / 0" and rows[0][5] == "pass" and rows[0][9] == "exceeded: speed"
    assert rows[1][5] == "over gate (ungated)" and rows[1][7] == "30.0 / 0.1 / 100.0"
    head, rows = tables.cases_compact(_small())
    assert rows[0] == ["circle", "yes", "1.0e-14 / 2.0e-14 / 0", "20–30 / 0.1 / 98–100", "18", "410"]


def test_the_forward_table_leaves_the_ungated_cases_out_unless_asked():
    head, rows = tables.forward_compact(_small())
    assert head == ["case", "Pinocchio (µm)", "Pinocchio τ → paper model (µm)"] and rows == [["circle", "0.002", "0.003"]]
    assert [r[0] for r in tables.forward_compact(_small(), ungated=True)[1]] == ["circle", "crosses"]


def test_findings_and_timing():
    assert tables.findings(_small())[1][0] == ["circle", "tau_V negligible", "tau_V share 0.1 %"]
    assert tables.timing(_small()) == (["case", "samples", "pinocchio (µs/sample)"],
                                       [["circle", "101", "12.3"], ["crosses", "101", "12.3"]])


def test_the_committed_summary_builds_every_table():
    s = json.loads((ROOT / "docs/figures/latest.json").read_text(encoding="utf-8"))
    for head, rows in [tables.cases(s), tables.agreement(s), tables.forward(s), tables.timing(s), tables.findings(s),
                       tables.cases_compact(s), tables.forward_compact(s), tables.native_compact(s)]:
        assert rows and all(len(r) == len(head) for r in rows)
