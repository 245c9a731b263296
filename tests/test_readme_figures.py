"""The measured figures of README.md, docs/*.md and robots/README.md (every block tools/readme.py
renders, ``make readme``: tables and sentences) agree with the run: the validation figures against a
fresh run (or the gate run ``make test`` has just made), the studies', the benchmark's and the
robots' against their latest summaries when present (skipped, saying which command writes them,
when absent); and the comparison is shown, on small summaries of the same layout, to catch a figure
that moved, in a table or in a sentence."""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
ICARO = Path(sys.executable).with_name("icaro")

spec = importlib.util.spec_from_file_location("readme_tool", ROOT / "tools" / "readme.py")
readme = importlib.util.module_from_spec(spec)
spec.loader.exec_module(readme)

ALL = [(doc, m) for doc in readme.DOCUMENTS for m in readme.blocks((ROOT / doc).read_text(encoding="utf-8"))]
"""Every block of every document tools/readme.py renders: (document, match)."""
VALIDATION = "reports/latest/summary.json"


def test_every_block_has_a_renderer_and_a_body():
    assert {m.group("name") for _, m in ALL} <= set(readme.BLOCKS)
    assert {"validation-table", "engine-agreement", "forward-table"} <= {m.group("name") for _, m in ALL}
    assert {doc for doc, _ in ALL} >= {"README.md", "docs/validation.md", "docs/model.md", "robots/README.md"}
    for doc, m in ALL:
        assert readme.numbers(m.group("body")), f"{doc} block {m.group('name')} is empty: run make readme"


@pytest.fixture(scope="module")
def validation_summary(tmp_path_factory) -> dict:
    """summary.json of a run of every case with the three engines: the gate run of ``make test``
    when it is there and newer than every document, else a fresh run (no reports)."""
    gate = ROOT / "reports" / "gate" / "summary.json"
    newest = max((ROOT / doc).stat().st_mtime for doc in readme.DOCUMENTS)
    if gate.is_file() and gate.stat().st_mtime > newest:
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


def _id(item) -> str:
    return f"{item[0]}:{item[1].group('name')}"


@pytest.mark.parametrize("item", [x for x in ALL if x[1].group("file") == VALIDATION], ids=_id)
def test_validation_figures_match_the_run(item, validation_summary):
    doc, m = item
    render, noise = readme.BLOCKS[m.group("name")]
    diffs = readme.compare(m.group("body"), render(validation_summary), noise)
    assert not diffs, f"{doc} block {m.group('name')} is stale (make validate && make readme): {diffs}"


def _render(name: str, data: dict, where: str) -> str:
    try:
        return readme.BLOCKS[name][0](data)
    except KeyError as exc:
        pytest.fail(f"{where} lacks {exc}: the summary's layout changed (rerun its command and make readme, or "
                    "update tools/readme.py)")


@pytest.mark.parametrize("item", ALL, ids=_id)
def test_figures_match_their_committed_summary(item):
    """Every block against the committed copy of its summary (docs/figures/, tools/readme.py's
    ``snapshot``), wherever the tests run, and against the command's latest run on this machine when
    that is newer. Noise: tools/readme.py's NOISE."""
    doc, m = item
    file, noise = m.group("file"), readme.BLOCKS[m.group("name")][1]
    copy = ROOT / readme.snapshot(file)
    if file in readme.PENDING and not copy.is_file():
        latest = readme.load_source(ROOT / file)
        if latest is None:
            pytest.skip(f"{file}: no committed copy yet (tools/readme.py PENDING) and not written on this machine")
        diffs = readme.compare(m.group("body"), _render(m.group("name"), latest, file), noise)
        assert not diffs, f"{doc} block {m.group('name')} disagrees with {file} (make readme): {diffs}"
        return
    assert copy.is_file(), f"{doc} block {m.group('name')}: no {readme.snapshot(file)} (run the command, then make readme)"
    diffs = readme.compare(m.group("body"), _render(m.group("name"), json.loads(copy.read_text(encoding="utf-8")),
                                                    str(copy)), noise)
    assert not diffs, f"{doc} block {m.group('name')} disagrees with {readme.snapshot(file)} (make readme): {diffs}"
    data, origin = readme.source(file, ROOT)
    if origin == "run":
        diffs = readme.compare(m.group("body"), _render(m.group("name"), data, file), noise)
        assert not diffs, f"{doc} block {m.group('name')} disagrees with the newer {file} (make readme): {diffs}"


_ROBOTS = ("five_bar_3d", "five_bar_6d", "four_bar", "delta", "leg")
_ICARO_GRAVITY = "--gravity=-5.663806141,-5.663806141,-5.663806141"
FRESH: dict[str, tuple[str, list[tuple[str, list[str]]]]] = {
    "reports/identify/summary.json": ("summary.json", [("", ["icaro", "identify", "--no-reports", "--out", "{out}"])]),
    "reports/control/summary.json": ("summary.json", [("", ["icaro", "control", "--no-reports", "--out", "{out}"])]),
    "reports/robots": ("", [(r, ["icaro", "check", f"robots/{r}.urdf", "--no-reports", "--out", "{out}"]) for r in _ROBOTS]
                       + [("icaro", ["icaro", "check", "urdf/icaro.urdf", _ICARO_GRAVITY, "--model",
                                     "icaro.icaro_robot.paper_model:forces", "--no-reports", "--out", "{out}"])]),
    "reports/robot_facts.json": ("facts.json", [("", ["python", "robots/check_robots.py", "--json", "{out}/facts.json"])]),
    "reports/identify-robots": ("", [(r, ["icaro", "identify", "--robot", path, "--no-reports", "--out", "{out}"])
                                     for r, path in (("four_bar", "robots/four_bar.urdf"),
                                                     ("five_bar_3d", "robots/five_bar_3d.urdf"), ("ur5", "{ur5}"))]),
}
"""The commands whose committed summary a fresh run checks, as the make targets run them (without
their reports: the figures are deterministic, seeded): per summary, the file of the run to read
("" for a folder of runs, one summary.json per sub-folder) and the runs, (sub-folder, command) with
``{out}`` the sub-folder."""


def _ur5() -> str:
    """example-robot-data's UR5 (make identify-robots' third robot)."""
    e = pytest.importorskip("example_robot_data")
    return e.getModelPath("ur_description/urdf/ur5_robot.urdf") + "/ur_description/urdf/ur5_robot.urdf"


def _fresh_run(spec: tuple[str, list[tuple[str, list[str]]]], root: Path) -> dict:
    """A summary's command(s) (an entry of :data:`FRESH` or :data:`QUICK`) run now, from the
    repository's root, into ``root``; the summary they wrote."""
    read, runs = spec
    for sub, argv in runs:
        out = root / sub if sub else root
        out.parent.mkdir(parents=True, exist_ok=True)
        fill = {"out": str(out), "ur5": _ur5() if any("{ur5}" in a for a in argv) else ""}
        cmd = [str(ICARO) if a == "icaro" else sys.executable if a == "python" else a.format(**fill) for a in argv]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900, cwd=ROOT)
        assert proc.returncode == 0, f"{' '.join(cmd)}: {proc.stderr}"
    return readme.load_source(root / read if read else root)


def _same_figures(file: str, copy: dict, fresh: dict) -> list[str]:
    """Every block of ``file`` rendered from the committed copy and from a fresh run, compared within
    the block's noise; a timing block is not compared (a time measures the machine it ran on, and
    the documents say which one)."""
    out = []
    for name in sorted({m.group("name") for _, m in ALL if m.group("file") == file}):
        noise = readme.BLOCKS[name][1]
        if noise == "timing":
            continue
        diffs = readme.compare(_render(name, copy, readme.snapshot(file)), _render(name, fresh, "the fresh run"), noise)
        out += [f"{name}: {d}" for d in diffs]
    return out


@pytest.mark.parametrize("file", sorted(FRESH))
def test_a_fresh_run_reproduces_the_committed_summary(file, tmp_path):
    """A stale copy fails: the command run now (this checkout's code) gives the committed figures
    within their noise."""
    copy = json.loads((ROOT / readme.snapshot(file)).read_text(encoding="utf-8"))
    diffs = _same_figures(file, copy, _fresh_run(FRESH[file], tmp_path / "run"))
    assert not diffs, f"{readme.snapshot(file)} is stale (run its command, then make readme): {diffs}"


def test_the_validation_run_reproduces_the_committed_summary(validation_summary):
    copy = json.loads((ROOT / readme.snapshot(VALIDATION)).read_text(encoding="utf-8"))
    diffs = _same_figures(VALIDATION, copy, validation_summary)
    assert not diffs, f"{readme.snapshot(VALIDATION)} is stale (make validate && make readme): {diffs}"


def test_a_stale_committed_summary_is_caught():
    """The fresh-run comparison on the committed identification summary with one figure moved (the
    identified mass of the first base parameter by 1 mg), and on the validation summary with a
    round-off figure moved beyond its factor (eq. 48 of the harmonic case times 10)."""
    copy = json.loads((ROOT / readme.snapshot("reports/identify/summary.json")).read_text(encoding="utf-8"))
    moved = json.loads(json.dumps(copy))
    moved["base_parameters"][0]["identified"] += 1e-3
    assert _same_figures("reports/identify/summary.json", copy, copy) == []
    assert _same_figures("reports/identify/summary.json", copy, moved)
    v = json.loads((ROOT / readme.snapshot(VALIDATION)).read_text(encoding="utf-8"))
    worse = json.loads(json.dumps(v))
    worse["cases"]["harmonic"]["max_error"] = [10 * x for x in worse["cases"]["harmonic"]["max_error"]]
    assert _same_figures(VALIDATION, v, v) == [] and _same_figures(VALIDATION, v, worse)


QUICK = {
    "reports/bench.json": ("bench.json", [("", ["icaro", "bench", "--samples", "2000", "--engine-samples", "20",
                                                "--repeats", "2", "--big-samples", "2000", "--no-validate",
                                                "--json", "{out}/bench.json"])]),
}
"""Commands too long to rerun whole in ``make test`` (``make bench``: minutes), run in a quick profile
(fewer samples and repeats, some seconds): the figures that do not depend on the profile (the
engines' agreement with the paper model on 1000 random states) are checked against the documents,
and every block is rendered from the quick run (the summary's layout is what the renderers read);
the times are measurements of the machine the documents name."""


@pytest.mark.parametrize("file", sorted(QUICK))
def test_a_quick_run_reproduces_the_documents_figures(file, tmp_path):
    fresh = _fresh_run(QUICK[file], tmp_path / "run")
    checked = []
    for doc, m in ALL:
        if m.group("file") != file:
            continue
        name = m.group("name")
        rendered = _render(name, fresh, "the quick run")
        noise = readme.BLOCKS[name][1]
        if noise != "timing":
            diffs = readme.compare(m.group("body"), rendered, noise)
            assert not diffs, f"{doc} block {name} disagrees with a quick run of its command: {diffs}"
            checked.append(name)
    assert checked, f"no figure of {file} is independent of the quick profile"


def test_every_summary_is_checked_against_a_fresh_run():
    """No summary's figures go unchecked: each is rerun here (FRESH, or the validation run), or is
    pending its first committed copy."""
    files = {m.group("file") for _, m in ALL}
    unchecked = files - set(FRESH) - set(QUICK) - {VALIDATION} - set(readme.PENDING)
    assert not unchecked, f"add their command to FRESH (or QUICK) here: {unchecked}"


def test_pending_summaries_are_still_pending():
    """A summary leaves PENDING when its copy is committed (and every block's summary is either)."""
    assert not [f for f in readme.PENDING if (ROOT / readme.snapshot(f)).is_file()], "drop them from PENDING"
    files = {m.group("file") for _, m in ALL}
    assert set(readme.PENDING) <= files


def test_snapshot_names():
    assert readme.snapshot("reports/identify/summary.json") == "docs/figures/identify.json"
    assert readme.snapshot("reports/latest/summary.json") == "docs/figures/latest.json"
    assert readme.snapshot("reports/robots") == "docs/figures/robots.json"
    assert readme.snapshot("reports/bench.json") == "docs/figures/bench.json"
    assert readme.snapshot("reports/identify-robots") == "docs/figures/identify-robots.json"


def test_the_latest_run_is_preferred_when_newer(tmp_path):
    """make readme renders from a run newer than the copy and updates the copy; an older run (a
    checkout of newer copies) does not overwrite them."""
    (tmp_path / "reports" / "x").mkdir(parents=True)
    run = tmp_path / "reports" / "x" / "summary.json"
    run.write_text(json.dumps({"v": 1}))
    assert readme.source("reports/x/summary.json", tmp_path) == ({"v": 1}, "run")
    assert readme.write_snapshot("reports/x/summary.json", {"v": 1}, tmp_path)
    assert not readme.write_snapshot("reports/x/summary.json", {"v": 1}, tmp_path)  # unchanged
    copy = tmp_path / "docs" / "figures" / "x.json"
    os.utime(run, (copy.stat().st_mtime - 10,) * 2)
    copy.write_text(json.dumps({"v": 2}))
    assert readme.source("reports/x/summary.json", tmp_path) == ({"v": 2}, "snapshot")
    assert readme.source("reports/y/summary.json", tmp_path) == (None, "")


def test_a_committed_copy_names_no_folder_of_the_machine(tmp_path):
    data = {"case": {"source": f"{tmp_path}/validation/line.toml", "urdf": f"{sys.prefix}/share/x.urdf",
                     "values": [1.5, "n"]}}
    assert readme.write_snapshot("reports/x/summary.json", data, tmp_path)
    copy = json.loads((tmp_path / "docs" / "figures" / "x.json").read_text(encoding="utf-8"))
    assert copy == {"case": {"source": "validation/line.toml", "urdf": "<python>/share/x.urdf", "values": [1.5, "n"]}}
    for f in (ROOT / "docs" / "figures").glob("*.json"):
        text = f.read_text(encoding="utf-8")
        assert str(ROOT) not in text and sys.prefix not in text, f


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


def _summaries(root: Path) -> None:
    """Small summaries of the layout the commands write, for the tests that need none of theirs."""
    case = {"forward": {e: {"closure_residual_max": r, "energy_balance_rel": en, "max_deviation_m": [d, d, d],
                            "window_s": 0.5}
                        for e, r, en, d in (("pinocchio", 7.4e-12, 2.3e-6, 3e-12), ("mujoco", 2.5e-7, 4.2e-4, 1e-6),
                                            ("drake", 7.1e-6, 0.46, 1.1e-3))}}
    slow = {"forward": {e: {**f, "energy_balance_rel": f["energy_balance_rel"] / 100}
                        for e, f in case["forward"].items()}}
    (root / "reports" / "latest").mkdir(parents=True)
    (root / "reports" / "latest" / "summary.json").write_text(json.dumps(
        {"reference_engine": "pinocchio", "cases": {"line": slow, "fast_circle": case}}))
    (root / "reports" / "control").mkdir(parents=True)
    (root / "reports" / "control" / "summary.json").write_text(json.dumps(
        {"gains": {"natural_frequency_hz": 10.0, "omega_n_rad_s": 62.83185307179586, "zeta": 1.0,
                   "decentralised_kp_n_m": [135365.9952526652] * 3}}))


def test_a_doctored_prose_figure_is_caught(tmp_path):
    """The prose blocks: rendered from a summary, inside a list item too (indented), and a figure
    typed over by hand (the closure residual, the mass at home) found by the comparison."""
    _summaries(tmp_path)
    doc = ("# x\n\n<!-- icaro:engines-forward from reports/latest/summary.json -->\nold\n"
           "<!-- /icaro:engines-forward -->\n\n- a list\n  <!-- icaro:control-gains from reports/control/summary.json -->\n"
           "  old\n  <!-- /icaro:control-gains -->\n<!-- icaro:bench-table from reports/bench.json -->\n1\n"
           "<!-- /icaro:bench-table -->\n")
    text, missing = readme.render(doc, tmp_path)
    assert missing == ["bench-table: reports/bench.json not found"]  # kept as it was, and said so
    found = {m.group("name"): m for m in readme.blocks(text)}
    body = found["engines-forward"].group("body")
    assert "under 7.4e-12 m" in body and "0.46 % on the other cases and 46 % on fast_circle" in body
    assert "1.1 mm" in body and "(energy balance within 0.46)" not in body  # the worst engine's energy said once
    gains = found["control-gains"].group("body")
    assert gains.startswith("  - One gain rule") and "(34.3 kg)" in gains and "  <!-- /icaro:control-gains" in text
    assert readme.render(text, tmp_path)[0] == text  # rendering is idempotent
    for name, old, new in (("engines-forward", "7.1e-06 m", "9.1e-06 m"), ("engines-forward", "and 46 %", "and 40 %"),
                           ("control-gains", "34.3 kg", "34.8 kg")):
        noise = readme.BLOCKS[name][1]
        b = found[name].group("body")
        assert readme.compare(b, b, noise) == []
        assert readme.compare(b.replace(old, new), b, noise), (name, old, new)
    # the residual at round-off moves within a factor 3 and is not a disagreement
    b = found["engines-forward"].group("body")
    assert readme.compare(b.replace("7.4e-12", "3.0e-12"), b, "roundoff-below-1e-9") == []


def test_a_folder_source_gives_every_robot(tmp_path):
    for r in ("four_bar", "leg"):
        (tmp_path / r).mkdir()
        (tmp_path / r / "summary.json").write_text(json.dumps({"robot": {"name": r}}))
    (tmp_path / "notes").mkdir()  # no summary.json: not a robot
    assert readme.load_source(tmp_path) == {"four_bar": {"robot": {"name": "four_bar"}}, "leg": {"robot": {"name": "leg"}}}
    assert readme.load_source(tmp_path / "absent") is None


def test_a_builders_table_in_markdown():
    """A study's (header, rows) as the documents' rows: pipes escaped, an empty cell one space wide."""
    assert readme.markdown(["a", "max |τ|"], [["1", ""], ["x|y", "2"]]) == (
        "| a | max \\|τ\\| |\n|---|---|\n| 1 | |\n| x\\|y | 2 |")
