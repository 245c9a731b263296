"""icaro.identification.tables: each of the study's tables built once from a summary, for the
report, the terminal and the documents' blocks (tools/readme.py renders them as Markdown)."""

import json
from pathlib import Path

from icaro.identification import tables

ROOT = Path(__file__).resolve().parent.parent


def _small() -> dict:
    p = {"name": "m_slider_R", "combination": "m_slider_R + m_link2", "true": 44.2864, "identified": 44.28671,
         "sigma": 0.0016, "error_over_sigma": -1.25, "reference": 43.0}
    q = {"name": "Ixx_link1_R", "combination": "Ixx_link1_R", "true": -0.125998, "identified": -0.118451,
         "sigma": 0.0046, "error_over_sigma": 1.64, "reference": 0.0}
    run = {"rms_n": [1.0, 0.25, 12.0], "max_n": [3.0, 2.5, 40.0], "eq48_max": [1e-3, 2e-3, 5e-4]}
    return {"base_parameters": [p, q],
            "cross_check": {"circle": {"eq48_before": [0.01, 0.02, 0.015], "eq48_after": [1e-4, 3e-4, 2e-4],
                                       "eq48_paper_no_crosses": [0.05, 0.04, 0.03]}},
            "validation": {"motion_2": {"prior": {**run, "rms_n": [2.0, 1.5, 13.0]}, "ols": run, "wls": run,
                                        "pc_wls": {**run, "rms_n": [1.0, 0.25, 12.5]},
                                        "noise_rms_n": [0.99, 0.26, 11.9]}}}


def test_the_base_parameters_for_the_report_and_the_documents():
    head, rows = tables.parameters(_small())
    assert head[0] == "base parameter" and len(rows) == 2 and all(len(r) == len(head) for r in rows)
    assert rows[0][:2] == ["m_slider_R", "kg"] and rows[0][4] == "44.2867 ± 0.0016" and rows[0][5] == "−1.25"
    assert rows[1][1] == "kg m²" and rows[1][3] == "−0.125998" and rows[1][6] == "0"
    head, rows = tables.parameters_compact(_small())
    assert head == ["base parameter", "true", "identified ± σ", "reference set"]
    # identified to the digits σ leaves (σ 0.0016: four decimals); a leading minus typeset
    assert rows == [["m_slider_R (kg)", "44.2864", "44.2867 ± 0.0016", "43"],
                    ["Ixx_link1_R (kg m²)", "−0.125998", "−0.1185 ± 0.0046", "0"]]


def test_the_cross_check_per_axis_and_on_the_worst():
    assert tables.cross_check(_small())[1] == [["circle", "1 / 2 / 1.5", "0.01 / 0.03 / 0.02", "5 / 4 / 3"]]
    assert tables.cross_check_worst(_small())[1] == [["circle", "2 %", "0.03 %", "5 %"]]


def test_estimators_that_print_alike_share_a_row():
    head, rows = tables.validation_compact(_small())
    assert [r[1] for r in rows] == ["prior (reference set)", "ols, wls", "pc_wls", "the noise drawn"]
    assert rows[1][2:] == ["1.000 / 0.2500 / 12.00", "3.00 / 2.50 / 40.0", "0.2"] and rows[3][3:] == ["", ""]
    assert all(len(r) == len(head) for r in rows)


def test_the_committed_summary_builds_every_table():
    s = json.loads((ROOT / "docs/figures/identify.json").read_text(encoding="utf-8"))
    for build in (tables.parameters, tables.cross_check, tables.estimators, tables.consistency, tables.standard,
                  tables.repair, tables.validation, tables.length, tables.parameters_compact,
                  tables.cross_check_worst, tables.estimators_compact, tables.validation_compact):
        head, rows = build(s)
        assert rows and all(len(r) == len(head) for r in rows if build is not tables.estimators), build.__name__
    robots = json.loads((ROOT / "docs/figures/identify-robots.json").read_text(encoding="utf-8"))
    head, rows = tables.robots(robots)
    assert len(rows) == len(robots) and all(len(r) == len(head) for r in rows)
