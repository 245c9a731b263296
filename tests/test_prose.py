"""The documents' sentences: icaro._prose's shared words and each study's prose module on its
committed summary (tools/readme.py renders them into the documents' blocks)."""

import json
from pathlib import Path

import pytest

from icaro import bench
from icaro._prose import and_list, measured_on
from icaro.check import prose as check_prose
from icaro.control import prose as control_prose
from icaro.identification import prose as identification_prose
from icaro.validation import prose as validation_prose

ROOT = Path(__file__).resolve().parent.parent


def test_a_list_in_words():
    assert (and_list(["a"]), and_list(["a", "b"]), and_list(iter(["a", "b", "c"]))) == ("a", "a and b", "a, b and c")


def test_the_machine_a_time_was_measured_on():
    assert measured_on(None) == "on a machine the summary does not describe"
    assert measured_on({"cpus": 2, "cpu_model": "Xeon"}) == "on a 2-core Xeon"
    assert measured_on({"cpus": 2, "processor": "x86_64", "load_average": [0.504, None, 0.5]}) == (
        "on a 2-core x86_64 at a load average of 0.5")
    assert measured_on({"cpus": 4, "load_average": [0.5, 1.26]}) == "on a 4-core processor at a load average of 0.5 to 1.3"


@pytest.mark.parametrize("module, figures", [
    (validation_prose, "latest"), (identification_prose, "identify"), (control_prose, "control"),
    (check_prose, "robots"), (bench, "bench"),
])
def test_every_sentence_reads_its_committed_summary(module, figures):
    s = json.loads((ROOT / f"docs/figures/{figures}.json").read_text(encoding="utf-8"))
    skip = {"robots_note", "monte_carlo_note", "monte_carlo_timing", "facts_note"}  # other summaries' sentences
    for name in module.__all__:
        if name in skip or module is bench and name in {"BenchOptions", "run", "table_lines"}:
            continue
        text = getattr(module, name)(s)
        assert text.strip() and "{" not in text, name
