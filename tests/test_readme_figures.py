"""The README's result tables agree with the run (tools/readme.py, ``make readme``): the validation
figures against a fresh run (or the gate run ``make test`` has just made), the studies' and the
benchmark's against their latest summaries when present; and the comparison is shown to catch a
figure that moved."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
ICARO = Path(sys.executable).with_name("icaro")

spec = importlib.util.spec_from_file_location("readme_tool", ROOT / "tools" / "readme.py")
readme = importlib.util.module_from_spec(spec)
spec.loader.exec_module(readme)

TEXT = (ROOT / "README.md").read_text(encoding="utf-8")
BLOCKS = {m.group("name"): m for m in readme.blocks(TEXT)}


def test_every_block_has_a_renderer_and_a_body():
    assert set(BLOCKS) <= set(readme.BLOCKS)
    assert {"validation-table", "engine-agreement", "forward-table"} <= set(BLOCKS)
    for name, m in BLOCKS.items():
        assert readme.numbers(m.group("body")), f"README block {name} is empty: run make readme"


@pytest.fixture(scope="module")
def validation_summary(tmp_path_factory) -> dict:
    """summary.json of a run of every case with the three engines: the gate run of ``make test``
    when it is there and newer than the README, else a fresh run (no reports)."""
    gate = ROOT / "reports" / "gate" / "summary.json"
    if gate.is_file() and gate.stat().st_mtime > (ROOT / "README.md").stat().st_mtime:
        s = json.loads(gate.read_text(encoding="utf-8"))
        if len(s.get("engines", [])) == 3:
            return s
    out = tmp_path_factory.mktemp("readme") / "run"
    proc = subprocess.run([str(ICARO), "validate", "--no-reports", "--engines", "pinocchio,mujoco,drake",
                           "--out", str(out)], capture_output=True, text=True, timeout=900)
    if proc.returncode == 2 and "not installed" in proc.stderr:
        pytest.skip(f"the README's figures need the three engines: {proc.stderr.strip()}")
    assert proc.returncode == 0, proc.stderr
    return json.loads((out / "summary.json").read_text(encoding="utf-8"))


@pytest.mark.parametrize("name", ["validation-table", "engine-agreement", "forward-table"])
def test_validation_figures_match_the_run(name, validation_summary):
    render, noise = readme.BLOCKS[name]
    diffs = readme.compare(BLOCKS[name].group("body"), render(validation_summary), noise)
    assert not diffs, f"README block {name} is stale (make validate && make readme): {diffs}"


@pytest.mark.parametrize("name", ["identify-table", "identify-crosscheck", "control-table", "bench-table"])
def test_study_figures_match_their_latest_summary(name):
    if name not in BLOCKS:
        pytest.skip(f"the README has no block {name}")
    f = ROOT / BLOCKS[name].group("file")
    if not f.is_file():
        pytest.skip(f"{f.relative_to(ROOT)} not written on this machine (its make target writes it)")
    render, noise = readme.BLOCKS[name]
    try:
        rendered = render(json.loads(f.read_text(encoding="utf-8")))
    except KeyError as exc:
        pytest.fail(f"{f.relative_to(ROOT)} lacks {exc}: the summary's layout changed, update tools/readme.py")
    diffs = readme.compare(BLOCKS[name].group("body"), rendered, noise)
    assert not diffs, f"README block {name} disagrees with {f.relative_to(ROOT)} (make readme): {diffs}"


def test_the_comparison_catches_a_moved_figure():
    body = "| harmonic | 1.90 / 1.76 / 1.71 | 8.0e-14 | 332 |"
    assert readme.compare(body, body, "roundoff-below-1e-9") == []
    assert readme.compare(body, body.replace("8.0e-14", "4.1e-14"), "roundoff-below-1e-9") == []  # round-off moves
    moved = readme.compare(body, body.replace("1.76", "1.80"), "roundoff-below-1e-9")
    assert moved and "README 1.76, run 1.8" in moved[0]
    assert readme.compare(body, body.replace("8.0e-14", "8.0e-12"), "roundoff-below-1e-9")
    assert readme.compare(body, "| harmonic | 1.90 |", "printed")[0].startswith("5 numbers in the README")
    assert readme.compare("6.75", "6.70", "printed")  # the README's old condition number
    assert readme.compare("8.5e-16", "8.2e-16", "roundoff") == []
