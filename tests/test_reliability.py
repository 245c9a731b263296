"""Issue 15's attacks, one test each: every one exits 2 with one line naming the file, key or flag,
before any work, where it used to hang, trace back, collide or pass a gate on nonsense.

(Signals and the swap: tests/test_output.py. Generated inputs: tests/test_fuzz.py.)
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from importlib import resources
from pathlib import Path

import pytest

import icaro
from icaro.cli import main

REPO = Path(__file__).resolve().parents[1]
REFERENCE = (resources.files("icaro") / "data" / "icaro.toml").read_text()
HARMONIC = (REPO / "validation" / "harmonic.toml").read_text()
CIRCLE = (REPO / "validation" / "circle.toml").read_text()
ICARO = Path(sys.executable).with_name("icaro")


def _sub(text: str, pattern: str, new: str) -> str:
    out, n = re.subn(pattern, new, text, count=1, flags=re.M)
    assert n == 1, pattern
    return out


def _run(args, capsys):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def _one_line(code: int, err: str, *needles: str) -> str:
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    for n in needles:
        assert n in lines[0], (n, lines[0])
    return lines[0]


def _case_dir(tmp_path: Path, text: str, name: str = "attack") -> Path:
    folder = tmp_path / "cases"
    folder.mkdir(exist_ok=True)
    (folder / f"{name}.toml").write_text(text)
    return folder


FAST = ["--samples", "100", "--no-reports", "--no-forward"]

# --- 9 and 7: numbers that are not numbers, or too large to compute with ----------------------------

BAD_PARAMS = [
    ("bool array", r"^vector = .*$", "vector = [true, true, false]", "'gravity.vector': expected a number, got True"),
    ("string array", r"^com = .*$", 'com = ["0", "0", "0"]', "'bodies.slider.com': expected a number, got '0'"),
    ("huge gravity", r"^vector = .*$", "vector = [1e300, 1e300, 1e300]", "'gravity.vector'"),
    ("400-digit integer", r"^max_force = .*$", "max_force = " + "9" * 400, "'limits.max_force'"),
    ("scalar com 1e300", r"^com = .*$", "com = 1e300", "'bodies.slider.com'"),
    ("mass 1e308", r"^mass = .*$", "mass = 1e308", "'bodies.slider.mass'"),
    ("a date", r"^max_force = .*$", "max_force = 1979-05-27", "'limits.max_force': expected a number"),
    ("massless with inertia", r"^mass = 0\.254.*$", "mass = 0.0", "'bodies.cross.inertia': a massless body"),
    ("arrays 5000 deep", r"^max_force = .*$", "max_force = " + "[" * 5000 + "]" * 5000, "nested too deeply"),
    ("tables 3000 deep", r"^max_force = .*$", "max_force = " + "{a=" * 3000 + "1" + "}" * 3000, "nested too deeply"),
]


@pytest.mark.parametrize("label,pattern,new,needle", BAD_PARAMS, ids=[b[0] for b in BAD_PARAMS])
def test_a_parameter_that_is_not_a_plain_number_is_refused(tmp_path, capsys, label, pattern, new, needle):
    path = tmp_path / "robot.toml"
    path.write_text(_sub(REFERENCE, pattern, new))
    code, _, err = _run(["validate", "line", *FAST, "--params", path, "--out", tmp_path / "out"], capsys)
    _one_line(code, err, str(path), needle)
    assert not (tmp_path / "out").exists()


BAD_CASES = [
    ("diameter 1e-320", CIRCLE, [(r"^diameter = .*$", "diameter = 1e-320")], "'motion.diameter'"),
    ("diameter and v_max 1e300", CIRCLE, [(r"^diameter = .*$", "diameter = 1e300"), (r"^v_max = .*$", "v_max = 1e300")],
     "'motion.diameter'"),
    ("a_max 1e-12, laps 1e-320", CIRCLE, [(r"^a_max = .*$", "a_max = 1e-12"), (r"^laps = .*$", "laps = 1e-320")],
     "'motion.a_max'"),
    ("phase 1e300", HARMONIC, [(r"^phase = .*$", "phase = 1e300")], "'motion.phase'"),
    ("400-digit duration", HARMONIC, [(r"^duration = .*$", "duration = " + "9" * 400)], "'motion.duration'"),
    ("dt 1e-300", HARMONIC, [(r"^dt = .*$", "dt = 1e-300")], "'motion.dt'"),
    ("neglect slider and platform", HARMONIC + '\n[models]\npaper_model_neglects = ["slider", "platform"]\n', [],
     "'models.paper_model_neglects'"),
]


@pytest.mark.parametrize("label,text,edits,needle", BAD_CASES, ids=[b[0] for b in BAD_CASES])
def test_a_case_value_out_of_range_is_refused_naming_the_key(tmp_path, capsys, label, text, edits, needle):
    for pattern, new in edits:
        text = _sub(text, pattern, new)
    folder = _case_dir(tmp_path, text)
    code, _, err = _run(["validate", "--cases-dir", folder, *FAST, "--out", tmp_path / "out"], capsys)
    _one_line(code, err, str(folder / "attack.toml"), needle)


def test_a_neglect_that_leaves_a_bad_set_names_the_case_key_before_the_run(tmp_path, capsys):
    """The parameter set's platform weighs nothing, so neglecting the slider leaves both massless:
    the case file's key is named, not the parameter file, and before any output is made."""
    params = tmp_path / "robot.toml"
    text = _sub(REFERENCE, r"^mass = 1\.60 ", "mass = 0.0 ")
    text = _sub(text, r"^inertia = \[\[0\.007716.*\n.*\n.*\]\]", "inertia = [[0, 0, 0], [0, 0, 0], [0, 0, 0]]")
    params.write_text(text)
    folder = _case_dir(tmp_path, HARMONIC + '\n[models]\npaper_model_neglects = ["slider"]\n')
    code, _, err = _run(["validate", "--cases-dir", folder, "--params", params, *FAST, "--out", tmp_path / "o"], capsys)
    _one_line(code, err, "attack.toml", "'models.paper_model_neglects'")
    assert not (tmp_path / "o").exists()


def test_the_sample_count_of_a_tiny_dt_is_right():
    from icaro.validation import trajectories

    params = icaro.load_params()
    with pytest.raises(icaro.InputError, match=r"gives 6e\+300 samples"):
        trajectories.harmonic(params, 0.1, frequency=1.0, duration=6.0, dt=1e-300)
    with pytest.raises(icaro.InputError, match="more than 1.8e308 samples"):
        trajectories.harmonic(params, 0.1, frequency=1.0, duration=6.0, dt=5e-324)


def test_a_motion_too_short_to_sample_is_an_input_error():
    from icaro.validation import trajectories

    params = icaro.load_params()
    with pytest.raises(icaro.InputError, match="too short to sample"):
        trajectories.circle(params, radius=1e-320, v_max=0.6, a_max=0.75, samples=100, approach=False)
    with pytest.raises(icaro.InputError):
        trajectories.circle(params, radius=1e300, v_max=1e300, a_max=0.75, samples=100)


@pytest.mark.parametrize("args,needle", [
    (["--natural-frequency", "1e300"], "--natural-frequency"),
    (["--encoder-resolution", "1e-320"], "--encoder-resolution"),
    (["--rate", "1e300"], "--rate"),
])
def test_control_options_that_would_overflow_are_refused(tmp_path, capsys, args, needle):
    code, _, err = _run(["control", "line", "--controllers", "pd", *args, "--no-reports", "--out", tmp_path / "o"],
                        capsys)
    _one_line(code, err, needle)
    assert not (tmp_path / "o").exists()


# --- 3: output names never collide ------------------------------------------------------------------


def test_cases_whose_outputs_would_collide_are_refused_before_the_run(tmp_path, capsys):
    folder = _case_dir(tmp_path, HARMONIC, "harmonic")
    (folder / "harmonic_eq51.toml").write_text(HARMONIC)
    code, _, err = _run(["validate", "--cases-dir", folder, *FAST, "--out", tmp_path / "out"], capsys)
    _one_line(code, err, "'harmonic'", "'harmonic_eq51'", "harmonic_eq51.csv")
    (folder / "harmonic_eq51.toml").rename(folder / "harmonic_engines.toml")
    code, _, err = _run(["validate", "--cases-dir", folder, *FAST, "--out", tmp_path / "out"], capsys)
    _one_line(code, err, "harmonic_engines.csv")
    assert not (tmp_path / "out").exists()


def test_every_figure_of_the_report_is_in_the_output_names():
    from icaro.validation.report import FIGURE_CAPTIONS
    from icaro.validation.run import FIGURE_KEYS

    assert set(FIGURE_CAPTIONS) | {"native"} == set(FIGURE_KEYS)


def test_a_case_file_name_that_is_not_utf8_is_refused(tmp_path, capsys):
    folder = _case_dir(tmp_path, HARMONIC, "harmonic")
    with open(os.fsencode(folder) + b"/bad\xff.toml", "w") as f:
        f.write(HARMONIC)
    code, _, err = _run(["validate", "--cases-dir", folder, "--samples", "100", "--out", tmp_path / "out"], capsys)
    _one_line(code, err, "not valid UTF-8")


# --- 6 and 10: FIFOs, devices, terminals; an output folder among the cases ----------------------------


@pytest.mark.parametrize("where", ["params", "case", "dev-zero"])
def test_a_fifo_or_device_as_input_is_refused_without_blocking(tmp_path, capsys, where):
    if where == "params":
        os.mkfifo(tmp_path / "p.toml")
        args = ["validate", "line", *FAST, "--params", tmp_path / "p.toml"]
    elif where == "case":
        folder = tmp_path / "cases"
        folder.mkdir()
        os.mkfifo(folder / "f.toml")
        args = ["validate", "--cases-dir", folder, *FAST]
    else:
        args = ["validate", "line", *FAST, "--params", "/dev/zero"]
    code, _, err = _run([*args, "--out", tmp_path / "out"], capsys)
    _one_line(code, err, "not a regular file")


def test_a_parameter_file_larger_than_the_bound_is_refused(tmp_path, capsys):
    from icaro._files import MAX_INPUT_BYTES

    path = tmp_path / "big.toml"
    path.write_text(REFERENCE + "#" * MAX_INPUT_BYTES + "\n")
    code, _, err = _run(["validate", "line", *FAST, "--params", path, "--out", tmp_path / "out"], capsys)
    _one_line(code, err, str(path), "(64 MiB)")


def test_fifo_outputs_and_dev_stdout_are_refused_before_the_work(tmp_path, capsys):
    os.mkfifo(tmp_path / "x.urdf")
    code, _, err = _run(["urdf", "--out", tmp_path / "x.urdf"], capsys)
    _one_line(code, err, "not a regular file")
    os.mkfifo(tmp_path / "b.json")
    code, _, err = _run(["bench", "--json", tmp_path / "b.json", "--samples", "10"], capsys)
    _one_line(code, err, "not a regular file")
    proc = subprocess.run([str(ICARO), "bench", "--json", "/dev/stdout", "--samples", "10"], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 2 and "not a regular file" in proc.stderr and "[bench]" not in proc.stderr


def test_an_output_folder_named_like_a_case_does_not_break_the_cases(tmp_path, capsys, monkeypatch):
    folder = _case_dir(tmp_path, HARMONIC, "harmonic")
    monkeypatch.chdir(tmp_path)
    assert _run(["validate", "--cases-dir", folder, *FAST, "--out", folder / "zz.toml"], capsys)[0] == 0
    code, out, _ = _run(["cases", "--cases-dir", folder], capsys)
    assert code == 0 and out.startswith("harmonic") and "zz" not in out


# --- 4: two identify runs into one folder ------------------------------------------------------------


def test_a_second_identify_into_the_same_folder_is_refused_at_once(tmp_path):
    out = tmp_path / "ident"
    first = subprocess.Popen([str(ICARO), "identify", "--out", str(out), "--periods", "1", "--no-reports"],
                             cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 60
        while not list(tmp_path.glob(".ident.tmp-*")) and time.time() < deadline:  # it holds the lock
            time.sleep(0.05)
        second = subprocess.run([str(ICARO), "identify", "--out", str(out), "--periods", "1", "--no-reports"],
                                cwd=tmp_path, capture_output=True, text=True, timeout=120)
        assert second.returncode == 2 and "another icaro run is writing" in second.stderr, second.stderr
    finally:
        first.send_signal(signal.SIGTERM)
        first.communicate(timeout=60)


# --- 10: Ctrl-C while MuJoCo is imported --------------------------------------------------------------


def test_importing_the_mujoco_engine_starts_no_child_process():
    pytest.importorskip("mujoco")
    code = ("import subprocess\n"
            "def refuse(*a, **k): raise SystemExit('a child process was started')\n"
            "subprocess.Popen.__init__ = refuse\n"
            "import icaro.icaro_robot.mujoco\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                          env={k: v for k, v in os.environ.items() if k != "MUJOCO_GL"})
    assert proc.returncode == 0, proc.stderr


# --- 5: a long case costs the forward stage its window only -------------------------------------------


def test_the_forward_stage_of_a_long_case_computes_its_window_only(tmp_path):
    import tracemalloc

    import numpy as np

    from icaro.validation import forward
    from icaro.validation.cases import load_case

    params = icaro.load_params()
    fast = (REPO / "validation" / "fast_circle.toml").read_text()
    path = tmp_path / "long.toml"
    path.write_text(_sub(fast, r"^laps = .*$", "laps = 20000"))  # 10.5e3 s: 21 million grid instants
    case = load_case(path)
    tracemalloc.start()
    grid = forward.stage_grid(case, params)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert grid.motion.t.size == 2 * grid.steps + 1 <= 1001
    assert peak < 20 * 2**20, peak  # the whole grid was 21e6 samples x 10 columns x 8 bytes = 1.7 GB
    # The window's instants and states are those of the whole grid.
    short = load_case(REPO / "validation" / "fast_circle.toml")
    g = forward.stage_grid(short, params)
    duration = float(short.trajectory(params, samples=100).t[-1])
    full = short.trajectory(params, samples=max(100, 2 * int(round(duration / forward.STEP_S))) + 1)
    n = g.motion.t.size
    for a, b in zip(g.motion, full):
        np.testing.assert_array_equal(a, b[:n])


# --- found by the fuzz suite ----------------------------------------------------------------------------


def test_an_integer_beyond_4300_digits_is_a_params_error(tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text(_sub(REFERENCE, r"^max_force = .*$", "max_force = " + "9" * 5000))
    with pytest.raises(icaro.ParamsError, match="not valid TOML for icaro"):
        icaro.load_params(path)


def test_a_yaml_alias_bomb_in_a_sidecar_is_refused_at_once():
    from icaro.multibody.sidecar import read_sidecar

    bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{chr(98 + k)}: &{chr(98 + k)} [" + ", ".join([f"*{chr(97 + k)}"] * 9) + "]\n" for k in range(8))
    # The message shows the pair's size, never its repr (9^9 items: minutes and gigabytes).
    with pytest.raises(icaro.errors.DescriptionError, match="a list of 2 items"):
        read_sidecar(bomb + "closed_loop: [[*i, *i]]\ntype: [*i]\nname_mot: *i\n")
    with pytest.raises(icaro.errors.DescriptionError, match="4300 digits"):
        read_sidecar("closed_loop: [[a, b]]\ntype: [6d]\nname_mot: [" + "9" * 5000 + "]\n")


def test_a_urdf_mass_without_a_value_is_a_description_error(tmp_path):
    from icaro.multibody.description import load_description
    from icaro.icaro_robot.urdf_writer import urdf_text

    text = urdf_text(icaro.load_params()).replace('<mass value="2.62"/>', "<mass/>", 1)
    assert "<mass/>" in text
    (tmp_path / "r.urdf").write_text(text)
    with pytest.raises(icaro.errors.DescriptionError, match="<mass>: expected a value attribute"):
        load_description(tmp_path / "r.urdf")


@pytest.mark.parametrize("path", ["9" * 400, "a/" + "b" * 256, "x\0y"])
def test_a_path_too_long_or_with_a_nul_is_a_usage_error(capsys, path):
    """Found by the fuzz suite: `icaro cases --cases-dir 999...` (400 digits) was an OSError traceback."""
    code, _, err = _run(["cases", "--cases-dir", path], capsys)
    _one_line(code, err, "--cases-dir", "expected a path")
