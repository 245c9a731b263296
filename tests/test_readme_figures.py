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

import numpy as np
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
_IDENTIFY = ("summary.json", [("", ["icaro", "identify", "--no-reports", "--out", "{out}"])])
"""``make identify``'s run (without its reports): the Monte-Carlo at ``icaro identify``'s default
trials (``study.TRIALS``, 4), which is also the quick profile of ``make identify-mc`` (:data:`QUICK`)."""
FRESH: dict[str, tuple[str, list[tuple[str, list[str]]]]] = {
    "reports/identify/summary.json": _IDENTIFY,
    "reports/control/summary.json": ("summary.json", [("", ["icaro", "control", "--no-reports", "--out", "{out}"])]),
    "reports/robots": ("", [(r, ["icaro", "check", f"robots/{r}.urdf", "--no-reports", "--out", "{out}"]) for r in _ROBOTS]
                       + [("icaro", ["icaro", "check", "urdf/icaro.urdf", _ICARO_GRAVITY, "--model",
                                     "icaro.icaro_robot.paper_model:forces", "--no-reports", "--out", "{out}"])]),
    "reports/robot_facts.json": ("facts.json", [("", ["python", "robots/check_robots.py", "--json", "{out}/facts.json"])]),
    "reports/identify-robots": ("", [(r, ["icaro", "identify", "--robot", path, "--no-reports", "--out", "{out}"])
                                     for r, path in (("four_bar", "robots/four_bar.urdf"),
                                                     ("five_bar_3d", "robots/five_bar_3d.urdf"), ("ur5", "{ur5}"))]),
    # make workspace on three of its seven robots (the others take tens of seconds each): the four-bar's serial
    # flags, five_bar_sym's every status, I.Ca.Ro.'s paper figures; in this process (--workers 0: the same
    # figures, without a local cluster's start)
    "reports/workspace": ("", [(r, ["icaro", "workspace", f"robots/{r}.urdf", "--workers", "0", "--quiet", "--no-reports",
                                    "--out", "{out}"]) for r in ("four_bar", "five_bar_sym")]
                          + [("icaro", ["icaro", "workspace", "urdf/icaro.urdf", _ICARO_GRAVITY, "--end", "platform",
                                        "--velocity", "0.6", "--acceleration", "1.4", "--workers", "0", "--quiet",
                                        "--no-reports", "--out", "{out}"])]),
    # make simulate's --no-limits runs: the four-bar's second and the five-bar's singular passage (the leg's takes as
    # long as the four-bar's)
    "reports/simulate/no-limits": ("", [(r, ["icaro", "simulate", f"robots/{r}.urdf", "--no-limits", "--no-reports",
                                             "--out", "{out}"]) for r in ("four_bar", "five_bar_3d")]),
    # make robots' CAD exports, two of eight (some seconds each): a massless spherical joint's two links, and an
    # amplitude probed down from the default
    "reports/robots/cad": ("", [(r, ["icaro", "check", f"robots/cad/{r}.urdf", "--no-reports", "--out", "{out}"])
                                for r in ("rssr_spherical", "four_bar_off_middle")]),
}
"""The commands whose committed summary a fresh run checks, as the make targets run them (without
their reports: the figures are deterministic, seeded): per summary, the file of the run to read
("" for a folder of runs, one summary.json per sub-folder) and the runs, (sub-folder, command) with
``{out}`` the sub-folder. A folder's copy is checked on the sub-folders run (:func:`_run_part`)."""


def _run_part(spec: tuple[str, list[tuple[str, list[str]]]], copy: dict) -> dict:
    """A committed copy of a folder of runs restricted to the sub-folders ``spec`` runs (every one
    of them in the copy), or the copy as it is for a single run."""
    read, runs = spec
    if read:
        return copy
    subs = [sub for sub, _ in runs]
    assert set(subs) <= set(copy), f"the copy lacks {set(subs) - set(copy)}"
    return {sub: copy[sub] for sub in sorted(subs)}


def _ur5() -> str:
    """example-robot-data's UR5 (make identify-robots' third robot)."""
    e = pytest.importorskip("example_robot_data")
    return e.getModelPath("ur_description/urdf/ur5_robot.urdf") + "/ur_description/urdf/ur5_robot.urdf"


_RUNS: dict[str, dict] = {}
"""The summaries of the commands run in this session, by command (a command of :data:`FRESH` and
:data:`QUICK` alike runs once)."""


@pytest.fixture(scope="module")
def fresh_run(tmp_path_factory):
    """``fresh_run(spec)``: :func:`_fresh_run` of an entry of :data:`FRESH` or :data:`QUICK`, run
    once per session."""

    def run(spec: tuple[str, list[tuple[str, list[str]]]]) -> dict:
        key = json.dumps(spec)
        if key not in _RUNS:
            _RUNS[key] = _fresh_run(spec, tmp_path_factory.mktemp("fresh") / "run")
        return _RUNS[key]

    return run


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
def test_a_fresh_run_reproduces_the_committed_summary(file, fresh_run):
    """A stale copy fails: the command run now (this checkout's code) gives the committed figures
    within their noise."""
    copy = _run_part(FRESH[file], json.loads((ROOT / readme.snapshot(file)).read_text(encoding="utf-8")))
    diffs = _same_figures(file, copy, fresh_run(FRESH[file]))
    assert not diffs, f"{readme.snapshot(file)} is stale (run its command, then make readme): {diffs}"


def test_the_validation_run_reproduces_the_committed_summary(validation_summary):
    copy = json.loads((ROOT / readme.snapshot(VALIDATION)).read_text(encoding="utf-8"))
    diffs = _same_figures(VALIDATION, copy, validation_summary)
    assert not diffs, f"{readme.snapshot(VALIDATION)} is stale (make validate && make readme): {diffs}"


def test_a_stale_committed_summary_is_caught():
    """The fresh-run comparison on the committed identification summary with one figure moved (the
    identified mass of the first base parameter by 1 mg), on the validation summary with a
    round-off figure moved beyond its factor (eq. 48 of the harmonic case times 10), and on the
    workspace atlas (a count of samples, I.Ca.Ro.'s peak static force by 1 N), the simulate table (a
    count of steps) and the CAD exports' table (a native deviation by 10 %)."""
    copy = json.loads((ROOT / readme.snapshot("reports/identify/summary.json")).read_text(encoding="utf-8"))
    moved = json.loads(json.dumps(copy))
    moved["base_parameters"][0]["identified"] += 1e-3
    assert _same_figures("reports/identify/summary.json", copy, copy) == []
    assert _same_figures("reports/identify/summary.json", copy, moved)
    v = json.loads((ROOT / readme.snapshot(VALIDATION)).read_text(encoding="utf-8"))
    worse = json.loads(json.dumps(v))
    worse["cases"]["harmonic"]["max_error"] = [10 * x for x in worse["cases"]["harmonic"]["max_error"]]
    assert _same_figures(VALIDATION, v, v) == [] and _same_figures(VALIDATION, v, worse)
    # the workspace atlas on the robots FRESH runs: a count of samples and I.Ca.Ro.'s peak static force moved
    ws = _run_part(FRESH["reports/workspace"], json.loads((ROOT / readme.snapshot("reports/workspace")).read_text(
        encoding="utf-8")))
    assert _same_figures("reports/workspace", ws, ws) == []
    for robot, path, by in (("five_bar_sym", ("counts", "none"), 5), ("icaro", ("worst_motor_force", 0, "static"), 1.0)):
        moved = json.loads(json.dumps(ws))
        *head, last = path
        node = moved[robot]
        for k in head:
            node = node[k]
        node[last] += by
        assert _same_figures("reports/workspace", ws, moved), (robot, path)
    # the simulate table: the leg's steps in Drake by 2
    sim = json.loads((ROOT / readme.snapshot("reports/simulate/no-limits")).read_text(encoding="utf-8"))
    moved = json.loads(json.dumps(sim))
    moved["leg"]["engines"]["drake"]["steps"] += 2
    assert _same_figures("reports/simulate/no-limits", sim, sim) == [] and _same_figures(
        "reports/simulate/no-limits", sim, moved)
    # the CAD exports' table: MuJoCo's native deviation on rssr_spherical by 10 %
    cad = _run_part(FRESH["reports/robots/cad"], json.loads((ROOT / readme.snapshot("reports/robots/cad")).read_text(
        encoding="utf-8")))
    moved = json.loads(json.dumps(cad))
    moved["rssr_spherical"]["engines"]["mujoco"]["native_forward_deviation_m"] *= 1.1
    assert _same_figures("reports/robots/cad", cad, cad) == [] and _same_figures("reports/robots/cad", cad, moved)



def test_a_stale_monte_carlo_copy_is_caught():
    """The quick check of the committed Monte-Carlo summary (:func:`_first_trials`) on the copy and on
    a quick run made of its first 4 trials, then with one figure moved: a trial's estimate (by 3e-9
    relative: beyond round-off, far below what the documents print), a row of the table (mean z² by
    0.001), a length-study σ (by 1 %), the draws of other seeds."""
    copy = json.loads((ROOT / readme.snapshot(MC)).read_text(encoding="utf-8"))

    def first(s: dict, n: int = 4) -> dict:
        q = json.loads(json.dumps(s))
        mc = q["monte_carlo"]
        mc["trials"], mc["seeds"] = n, [mc["seeds"][0], mc["seeds"][0] + n - 1]
        mc["per_trial"] = {e: {k: v[:n] for k, v in t.items()} for e, t in mc["per_trial"].items()}
        return q

    quick = first(copy)
    assert copy["monte_carlo"]["trials"] == 100 and _first_trials(copy, copy) == [] and _first_trials(copy, quick) == []
    moved = json.loads(json.dumps(quick))
    moved["monte_carlo"]["per_trial"]["wls"]["beta"][3][1] *= 1 + 3e-9
    diffs = _first_trials(copy, moved)
    assert len(diffs) == 1 and diffs[0].startswith("trial 3: wls beta[1]: copy "), diffs
    row = json.loads(json.dumps(copy))
    row["monte_carlo"]["parameters"][2]["mean_z2"] += 1e-3
    assert _first_trials(row, quick)  # the table's row is no longer its trials' (nor the wls row)
    row["monte_carlo"]["estimators"]["wls"][2]["mean_z2"] += 1e-3
    assert [d for d in _first_trials(row, quick) if "mean_z2" in d]
    length = json.loads(json.dumps(quick))
    length["length_study"][0]["sigma"]["m_slider_R"] *= 1.01
    assert [d for d in _first_trials(copy, length) if d.startswith("length study, 1 periods")]
    other = json.loads(json.dumps(quick))
    other["monte_carlo"]["seeds"] = [2000, 2003]
    assert _first_trials(copy, other)


MC = "reports/identify-mc/summary.json"

QUICK = {
    "reports/bench.json": ("bench.json", [("", ["icaro", "bench", "--samples", "2000", "--engine-samples", "20",
                                                "--repeats", "2", "--big-samples", "2000", "--no-validate",
                                                "--json", "{out}/bench.json"])]),
    MC: _IDENTIFY,
}
"""Commands too long to rerun whole in ``make test``, run in a quick profile, and every block rendered
from the quick run (the summary's layout is what the renderers read). ``make bench`` (minutes) with
fewer samples and repeats (some seconds): the figures that do not depend on the profile (the
engines' agreement with the paper model on 1000 random states) are checked against the documents;
the times are measurements of the machine the documents name. ``make identify-mc`` (100 trials)
at ``icaro identify``'s default 4 trials, the run of ``make identify`` (:data:`_IDENTIFY`, run once
for both): every figure of its blocks is over the 100 trials, so its committed copy is checked by
:func:`_first_trials` instead (:data:`QUICK_CHECKS`)."""


def _close(a: float, b: float, rel: float) -> bool:
    return abs(a - b) <= rel * max(abs(a), abs(b))


def _first_trials(copy: dict, quick: dict) -> list[str]:
    """A committed Monte-Carlo summary (``monte_carlo`` of ``make identify-mc``, T trials) against a
    quick run of n <= T trials: the quick run's trials are the copy's first n, β̂ and σ of every
    estimator within round-off (trial k's noise from seed ``seeds[0] + k``, whatever the trials'
    number: the same draws); the copy's rows (bias, std, mean σ, mean z², within 3σ) are
    ``monte_carlo.summarise`` of its own trials (what the documents' table prints comes from the
    trials checked, and from the others computed alike); the length study (one experiment per
    length, not a trial) within round-off."""
    from icaro.identification.monte_carlo import summarise

    out = []
    mc, qc = copy["monte_carlo"], quick["monte_carlo"]
    n = qc["trials"]
    if qc["seeds"][0] != mc["seeds"][0] or n > mc["trials"]:
        return [f"the quick run's trials (seeds {qc['seeds']}) are not the first of the copy's ({mc['seeds']})"]
    for est, trials in mc["per_trial"].items():
        for key in ("beta", "sigma"):
            mine, fresh = trials[key][:n], qc["per_trial"][est][key]
            out += [f"trial {k}: {est} {key}[{j}]: copy {a:.12g}, run {b:.12g}" for k, (x, y) in
                    enumerate(zip(mine, fresh)) for j, (a, b) in enumerate(zip(x, y)) if not _close(a, b, 1e-9)]
    names = [p["name"] for p in copy["base_parameters"]]
    true = np.array([p["true"] for p in copy["base_parameters"]])
    for est, trials in mc["per_trial"].items():
        rows = summarise(names, true, np.array(trials["beta"]), np.array(trials["sigma"]))
        out += [f"{est} {r['name']} {k}: the copy's {x[k]:.12g}, its trials' {r[k]:.12g}"
                for r, x in zip(rows, mc["estimators"][est]) for k in r if k != "name" and not _close(x[k], r[k], 1e-9)]
    if mc["parameters"] != mc["estimators"][mc["estimator"]]:
        out.append(f"the copy's parameters are not its {mc['estimator']} rows")
    for a, b in zip(copy["length_study"], quick["length_study"], strict=True):
        out += [f"length study, {a['periods']} periods: sigma {k}: copy {a['sigma'][k]:.12g}, run {b['sigma'][k]:.12g}"
                for k in a["sigma"] if not _close(a["sigma"][k], b["sigma"][k], 1e-9)]
    return out


QUICK_CHECKS = {MC: _first_trials}
"""The quick runs whose blocks' figures all depend on the profile: their committed copy checked
against the quick run by a comparison of their own, ``check(copy, quick) -> disagreements``."""


@pytest.mark.parametrize("file", sorted(QUICK))
def test_a_quick_run_reproduces_the_documents_figures(file, fresh_run):
    fresh = fresh_run(QUICK[file])
    checked, rendered_all = [], set()
    for doc, m in ALL:
        if m.group("file") != file:
            continue
        name = m.group("name")
        rendered = _render(name, fresh, "the quick run")
        rendered_all.add(name)
        noise = readme.BLOCKS[name][1]
        if noise != "timing" and file not in QUICK_CHECKS:
            diffs = readme.compare(m.group("body"), rendered, noise)
            assert not diffs, f"{doc} block {name} disagrees with a quick run of its command: {diffs}"
            checked.append(name)
    assert rendered_all, f"no document renders {file}"
    if file in QUICK_CHECKS:
        copy = json.loads((ROOT / readme.snapshot(file)).read_text(encoding="utf-8"))
        diffs = QUICK_CHECKS[file](copy, fresh)
        assert not diffs, f"{readme.snapshot(file)} disagrees with a quick run of its command (run it, then make readme): {diffs}"
        checked.append(file)
    assert checked, f"no figure of {file} is independent of the quick profile"


def test_every_summary_is_checked_against_a_fresh_run():
    """No summary's figures go unchecked: each is rerun here (FRESH, QUICK, or the validation run),
    and has its committed copy."""
    files = {m.group("file") for _, m in ALL}
    unchecked = files - set(FRESH) - set(QUICK) - {VALIDATION}
    assert not unchecked, f"add their command to FRESH (or QUICK) here: {unchecked}"
    assert not [f for f in files if not (ROOT / readme.snapshot(f)).is_file()], "run their command, then make readme"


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
