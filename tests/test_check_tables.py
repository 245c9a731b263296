"""icaro.check.tables: the documents' tables over the test robots, built once from their summaries."""

import json
from pathlib import Path

from icaro.check import tables

ROOT = Path(__file__).resolve().parent.parent


def test_the_robots_in_the_documents_order():
    assert tables.robot_order({"written_by": "x", "zeta": {}, "leg": {}, "four_bar": {}}) == ["four_bar", "leg", "zeta"]


def test_a_robot_without_idle_joints_nor_native_paths():
    x = {"engine_agreement": {"mujoco/pinocchio": 2.5e-15}, "engine_agreement_worst": "mujoco/pinocchio",
         "engines": {"pinocchio": {"round_trip": 1e-12, "native_forward_deviation_m": 4e-10},
                     "mujoco": {"round_trip": 3e-12, "native_forward_deviation_m": 0.0123}},
         "robot": {"idle": []}}
    head, rows = tables.robots({"four_bar": x})
    assert len(rows[0]) == len(head) and rows[0][:4] == ["four_bar", "2.5e-15", "3.0e-12", "–"]
    # µm, an exponent below 1e-3 µm; "–" for an engine that did not run
    assert sorted(rows[0][4].split(" / ")) == sorted(["4.0e-04", "12300"] + ["–"] * (len(head[4].split(" / ")) - 2))


def test_the_committed_summaries_build_every_table():
    for name, build in (("robots", tables.robots), ("robot_facts", tables.robot_facts)):
        s = json.loads((ROOT / f"docs/figures/{name}.json").read_text(encoding="utf-8"))
        head, rows = build(s)
        assert rows and all(len(r) == len(head) for r in rows)
