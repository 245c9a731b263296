"""Nothing a user owns is ever lost, and every bad input exits 2 with one line, before the work.

Output folders (``icaro validate --out``) and files (``icaro urdf --out``, ``icaro bench --json``),
signals and concurrent runs; bad parameter and case files; sampling that is too coarse or larger
than the memory; a numpy-only install; the read-only parameter set; the repository standing on its
own (nothing points outside it, an installed copy finds its cases).
"""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import tracemalloc
import zipfile
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

import icaro
from icaro import paper
from icaro._output import MARKER
from icaro.cli import main

ICARO = Path(sys.executable).with_name("icaro")
REFERENCE = resources.files("icaro") / "data" / "icaro.toml"
REPO = Path(__file__).resolve().parents[1]
FAST = ["--samples", "100", "--no-reports"]


def run_cli(args, capsys):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(code, err, *needles):
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(("icaro: error:", "icaro validate: error:")), err
    assert "Traceback" not in err
    for n in needles:
        assert n in lines[0], (n, lines[0])
    return lines[0]


def snapshot(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def leftovers(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if ".tmp-" in p.name or ".old-" in p.name or p.name.endswith(".icaro-lock"))


# --- 1. --out never deletes what icaro did not write -------------------------------------------------


def test_a_foreign_folder_is_refused_and_kept(tmp_path, capsys):
    """The data loss of old: a clone, a home folder, the cases folder passed as --out."""
    user = tmp_path / "clone"
    (user / ".git").mkdir(parents=True)
    (user / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    (user / "notes.txt").write_text("mine")
    before = snapshot(user)
    code, _, err = run_cli(["validate", "line", *FAST, "--out", user], capsys)
    one_line_error(code, err, str(user), "not written by icaro", "pick a new or empty folder")
    assert snapshot(user) == before
    assert leftovers(tmp_path) == []


def test_the_repository_folders_survive(capsys, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    for folder in (REPO, REPO / "validation", REPO / "reports", REPO / "tests"):
        before = snapshot(folder) if folder != REPO else None
        code, _, err = run_cli(["validate", "line", *FAST, "--out", folder], capsys)
        one_line_error(code, err, "not written by icaro")
        if before is not None:
            assert snapshot(folder) == before


def test_an_icaro_folder_with_a_user_file_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    assert run_cli(["validate", "line", *FAST, "--out", out], capsys)[0] == 0
    assert (out / MARKER).is_file() and json.loads((out / MARKER).read_text())["written_by"] == "icaro"
    (out / "my_analysis.ipynb").write_text("{}")
    code, _, err = run_cli(["validate", "line", *FAST, "--out", out], capsys)
    one_line_error(code, err, "my_analysis.ipynb", "icaro did not write")
    assert (out / "my_analysis.ipynb").read_text() == "{}"


def test_an_empty_folder_and_an_icaro_folder_are_written(tmp_path, capsys):
    out = tmp_path / "empty"
    out.mkdir()
    assert run_cli(["validate", "line", *FAST, "--out", out], capsys)[0] == 0
    first = (out / "summary.json").read_text()
    assert run_cli(["validate", "circle", *FAST, "--out", out], capsys)[0] == 0  # replaced: icaro made it
    assert "circle" in json.loads((out / "summary.json").read_text())["cases"] and first
    assert not (out / "line.csv").exists()
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("bad", [".", "", "  "])
def test_out_dot_or_empty_is_refused(bad, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "keep.txt").write_text("x")
    code, _, err = run_cli(["validate", "line", *FAST, "--out", bad], capsys)
    one_line_error(code, err)
    assert (tmp_path / "keep.txt").read_text() == "x"
    assert leftovers(tmp_path) == [] and leftovers(tmp_path.parent) == []


def test_a_parent_of_the_working_folder_is_refused(tmp_path, capsys, monkeypatch):
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    monkeypatch.chdir(work)
    code, _, err = run_cli(["validate", "line", *FAST, "--out", tmp_path / "a"], capsys)
    one_line_error(code, err, "current folder")


def test_a_parent_that_is_a_file_is_refused(tmp_path, capsys):
    (tmp_path / "file").write_text("x")
    code, _, err = run_cli(["validate", "line", *FAST, "--out", tmp_path / "file" / "out"], capsys)
    one_line_error(code, err, "is a file, not a folder")
    assert (tmp_path / "file").read_text() == "x"


def test_a_read_only_file_system_is_a_clear_error(tmp_path, capsys, monkeypatch):
    """As a read-only mount answers mkdtemp (EROFS); root ignores permission bits, so simulate it."""
    def read_only(*args, **kwargs):
        raise OSError(errno.EROFS, os.strerror(errno.EROFS))

    monkeypatch.setattr(tempfile, "mkdtemp", read_only)
    code, _, err = run_cli(["validate", "line", *FAST, "--out", tmp_path / "out"], capsys)
    one_line_error(code, err, "Read-only file system")
    assert leftovers(tmp_path) == [] and not (tmp_path / "out").exists()


def test_a_real_read_only_place_is_a_clear_error(capsys):
    code, _, err = run_cli(["validate", "line", *FAST, "--out", "/sys/icaro-out"], capsys)
    one_line_error(code, err, "/sys/icaro-out")


def test_a_symlink_is_written_through_into_its_target(tmp_path, capsys):
    target = tmp_path / "target"
    target.mkdir()
    link = tmp_path / "link"
    link.symlink_to(target)
    assert run_cli(["validate", "line", *FAST, "--out", link], capsys)[0] == 0
    assert link.is_symlink() and (target / "summary.json").is_file()
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "x").write_text("x")
    link2 = tmp_path / "link2"
    link2.symlink_to(foreign)
    code, _, err = run_cli(["validate", "line", *FAST, "--out", link2], capsys)
    one_line_error(code, err, "not written by icaro")
    assert (foreign / "x").read_text() == "x"


def _start(args, cwd):
    return subprocess.Popen([str(ICARO), *map(str, args)], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _wait_for_line(proc, prefix, timeout=120):
    """Read stderr lines until one starts with ``prefix``; returns the lines read."""
    seen = []
    end = time.time() + timeout
    while time.time() < end:
        line = proc.stderr.readline()
        if not line:
            break
        seen.append(line)
        if line.startswith(prefix):
            return seen
    raise AssertionError(f"no line starting with {prefix!r}: {seen}")


def test_sigterm_keeps_the_previous_report_and_leaves_no_temporary(tmp_path, capsys):
    out = tmp_path / "out"
    assert run_cli(["validate", "line", *FAST, "--out", out], capsys)[0] == 0
    before = snapshot(out)
    proc = _start(["validate", "--out", out], tmp_path)  # every case, full sampling: seconds of work
    _wait_for_line(proc, "[1/")
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert "terminated" in err and "Traceback" not in err
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


def test_two_runs_into_one_folder_the_second_is_refused(tmp_path):
    out = tmp_path / "out"
    first = _start(["validate", "--out", out], tmp_path)
    _wait_for_line(first, "[1/")  # it holds the lock
    second = subprocess.run([str(ICARO), "validate", "line", *FAST, "--out", str(out)], cwd=tmp_path,
                            capture_output=True, text=True, timeout=120)
    assert second.returncode == 2
    assert "another icaro run is writing" in second.stderr and len(second.stderr.strip().splitlines()) == 1
    first.communicate(timeout=300)
    assert first.returncode == 0
    assert (out / "summary.json").is_file() and leftovers(tmp_path) == []


def test_a_user_file_named_like_the_lock_is_refused_and_kept(tmp_path, capsys):
    out = tmp_path / "out"
    lock = tmp_path / ".out.icaro-lock"
    lock.write_text("my notes\n")
    code, _, err = run_cli(["validate", "line", *FAST, "--out", out], capsys)
    one_line_error(code, err, "not icaro's lock file")
    assert lock.read_text() == "my notes\n" and not out.exists()
    dangling = tmp_path / "elsewhere.txt"
    lock.unlink()
    lock.symlink_to(dangling)
    code, _, err = run_cli(["validate", "line", *FAST, "--out", out], capsys)
    one_line_error(code, err, "symbolic link")
    assert lock.is_symlink() and not dangling.exists() and not out.exists()


def test_a_file_put_into_the_old_folder_during_the_run_is_kept(tmp_path, monkeypatch):
    from icaro import _output

    out = tmp_path / "out"
    with _output.output_directory(out, command="test") as tmp:
        (tmp / "a.txt").write_text("first\n")
    real_check = _output.check_output_directory
    calls = []

    def check_then_intrude(path, **kw):  # another program writes between icaro's last check and its swap
        result = real_check(path, **kw)
        calls.append(path)
        if len(calls) == 2:
            (out / "mine.txt").write_text("keep me\n")
        return result

    monkeypatch.setattr(_output.folder, "check_output_directory", check_then_intrude)
    with pytest.raises(icaro.errors.OutputError, match="mine.txt"):
        with _output.output_directory(out, command="test") as tmp:
            (tmp / "a.txt").write_text("second\n")
    assert len(calls) == 2
    assert (out / "mine.txt").read_text() == "keep me\n" and (out / "a.txt").read_text() == "first\n"
    assert leftovers(tmp_path) == []


def test_a_file_that_replaces_the_lock_during_the_run_is_kept(tmp_path):
    from icaro import _output

    out, lock = tmp_path / "out", tmp_path / ".out.icaro-lock"
    with _output.output_directory(out, command="test") as tmp:
        (tmp / "a.txt").write_text("a\n")
        lock.unlink()
        lock.write_text("someone else's\n")
    assert lock.read_text() == "someone else's\n" and (out / "a.txt").is_file()


def test_an_empty_folder_someone_made_inside_an_icaro_folder_is_kept(tmp_path):
    from icaro import _output

    out = tmp_path / "out"
    with _output.output_directory(out, command="test") as tmp:
        (tmp / "figures").mkdir()
        (tmp / "figures" / "a.txt").write_text("a\n")
        (tmp / "empty").mkdir()  # icaro's own empty folder is recorded and may be replaced
    with _output.output_directory(out, command="test") as tmp:
        (tmp / "b.txt").write_text("b\n")
    (out / "mine").mkdir()
    with pytest.raises(icaro.errors.OutputError, match="'mine'"):
        with _output.output_directory(out, command="test") as tmp:
            pass
    assert (out / "mine").is_dir() and (out / "b.txt").is_file()


# --- the same rules for icaro urdf and icaro bench ---------------------------------------------------


def test_urdf_out_rules(tmp_path, capsys):
    code, _, err = run_cli(["urdf", "--out", tmp_path / "robot.yaml"], capsys)
    one_line_error(code, err, "ending in .urdf")
    code, _, err = run_cli(["urdf", "--out", tmp_path], capsys)
    one_line_error(code, err)
    (tmp_path / "mine.urdf").write_text("<robot name='mine'/>")
    code, _, err = run_cli(["urdf", "--out", tmp_path / "mine.urdf"], capsys)
    one_line_error(code, err, "not written by icaro")
    assert (tmp_path / "mine.urdf").read_text() == "<robot name='mine'/>"
    (tmp_path / "other.yaml").write_text("closed_loop: []\n")  # a foreign sidecar: refused before either
    code, _, err = run_cli(["urdf", "--out", tmp_path / "other.urdf"], capsys)
    one_line_error(code, err, "sidecar")
    assert not (tmp_path / "other.urdf").exists()
    assert run_cli(["urdf", "--out", tmp_path / "new" / "r.urdf"], capsys)[0] == 0
    assert run_cli(["urdf", "--out", tmp_path / "new" / "r.urdf"], capsys)[0] == 0  # its own: replaced
    assert sorted(p.name for p in (tmp_path / "new").iterdir()) == ["r.urdf", "r.yaml"]


def test_bench_json_rules(tmp_path, capsys):
    (tmp_path / "results.json").write_text('{"mine": 1}')
    code, _, err = run_cli(["bench", "--no-validate", "--json", tmp_path / "results.json"], capsys)
    one_line_error(code, err, "not written by icaro")
    assert (tmp_path / "results.json").read_text() == '{"mine": 1}'
    code, _, err = run_cli(["bench", "--no-validate", "--json", tmp_path], capsys)
    one_line_error(code, err, "is a folder")


def test_a_folder_given_as_an_input_file_is_named_as_what_was_expected(tmp_path):
    from icaro._files import read_input_bytes
    from icaro.errors import ParamsError

    with pytest.raises(ParamsError) as info:
        read_input_bytes(tmp_path, "URDF", ParamsError)
    assert str(info.value) == f"{tmp_path}: is a folder; expected a URDF"  # not "(TOML)": a URDF is XML


# --- 2. every bad input: exit 2, one line, before the work ------------------------------------------


@pytest.mark.parametrize("content,needle", [
    (b"\x00\x01\x02\xff\xfe binary", "not UTF-8"),
    ("# caf\u00e9\n".encode("latin-1") + REFERENCE.read_bytes(), "not UTF-8"),
])
def test_a_parameter_file_that_is_not_utf8(tmp_path, capsys, content, needle):
    bad = tmp_path / "bad.toml"
    bad.write_bytes(content)
    code, _, err = run_cli(["validate", "line", *FAST, "--params", bad, "--out", tmp_path / "o"], capsys)
    one_line_error(code, err, str(bad), needle)
    assert not (tmp_path / "o").exists()


def test_a_case_file_that_is_not_utf8(tmp_path, capsys):
    cases = tmp_path / "cases"
    cases.mkdir()
    (cases / "x.toml").write_bytes("# \u00e9\n".encode("latin-1") + (REPO / "validation" / "line.toml").read_bytes())
    code, _, err = run_cli(["validate", *FAST, "--cases-dir", cases, "--out", tmp_path / "o"], capsys)
    one_line_error(code, err, "x.toml", "not UTF-8")


def test_a_utf8_bom_is_accepted(tmp_path):
    bom = tmp_path / "bom.toml"
    bom.write_bytes(b"\xef\xbb\xbf" + REFERENCE.read_bytes())
    assert icaro.load_params(bom).body("link2").mass == icaro.load_params().body("link2").mass


def test_every_mass_zero_is_refused_at_load(tmp_path):
    text = REFERENCE.read_text()
    import re

    zero = re.sub(r"^mass = [0-9.]+", "mass = 0.0", text, flags=re.M)
    assert zero != text
    bad = tmp_path / "zero.toml"
    bad.write_text(zero)
    with pytest.raises(icaro.ParamsError, match="bodies.slider.mass.*bodies.platform.mass"):
        icaro.load_params(bad)


def test_zero_gravity_and_a_horizontal_circle(tmp_path, capsys):
    text = REFERENCE.read_text()
    import re

    g0, n = re.subn(r"vector = \[[^\]]*\]", "vector = [0.0, 0.0, 0.0]", text)
    assert n == 1
    bad = tmp_path / "g0.toml"
    bad.write_text(g0)
    assert icaro.load_params(bad)  # a robot in orbit is a robot
    code, _, err = run_cli(["validate", "circle", *FAST, "--params", bad, "--out", tmp_path / "o"], capsys)
    one_line_error(code, err, "case 'circle'", "gravity.vector", "horizontal")
    assert "horizontal_basis" not in err


def test_a_motion_leaving_the_workspace_names_the_case(tmp_path, capsys):
    cases = tmp_path / "cases"
    cases.mkdir()
    (cases / "too_far.toml").write_text((REPO / "validation" / "line.toml").read_text()
                                        .replace("distance = 0.5", "distance = 0.9"))
    code, _, err = run_cli(["validate", *FAST, "--cases-dir", cases, "--out", tmp_path / "o"], capsys)
    one_line_error(code, err, "case 'too_far'", "too_far.toml", "workspace cube")


def _case_with_dt(tmp_path, dt: str) -> Path:
    cases = tmp_path / "cases"
    cases.mkdir(exist_ok=True)
    text = (REPO / "validation" / "line.toml").read_text()
    import re

    new, n = re.subn(r"^dt = .*$", f"dt = {dt}", text, flags=re.M)
    assert n == 1
    (cases / "c.toml").write_text(new)
    return cases


def test_dt_larger_than_the_duration_is_refused(tmp_path, capsys):
    cases = _case_with_dt(tmp_path, "5.0")
    code, _, err = run_cli(["validate", "--no-reports", "--cases-dir", cases, "--out", tmp_path / "o"], capsys)
    one_line_error(code, err, "case 'c'", "expected at least 100")


def test_a_sampling_larger_than_the_memory_is_refused_before_allocating(tmp_path, capsys):
    cases = _case_with_dt(tmp_path, "1e-9")
    tracemalloc.start()
    code, _, err = run_cli(["validate", "--no-reports", "--cases-dir", cases, "--out", tmp_path / "o"], capsys)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    one_line_error(code, err, "case 'c'", "memory")
    assert peak < 200 * 2**20  # refused from the count, not by trying
    code, _, err = run_cli(["validate", "line", "--samples", "1000000000", "--no-reports", "--out", tmp_path / "o"],
                           capsys)
    one_line_error(code, err, "case 'line'", "memory")


def test_progress_within_a_long_case(tmp_path, capsys, monkeypatch):
    from icaro.validation import run as run_mod

    monkeypatch.setattr(run_mod, "PROGRESS_BLOCK", 100)
    code, _, err = run_cli(["validate", "line", "--samples", "250", "--no-reports", "--out", tmp_path / "o"], capsys)
    assert code == 0
    assert "line: multibody engine, 100/250 samples" in err and "250/250 samples" in err


@pytest.mark.parametrize("command", [["validate", "line", "--samples", "100"], ["bench", "--no-validate"]])
def test_a_numpy_only_install_names_the_extra(tmp_path, command):
    """As if pinocchio, pandas and matplotlib were not installed (``pip install .``)."""
    code = ("import sys\n"
            "for m in ('pinocchio', 'pandas', 'matplotlib', 'yaml'): sys.modules[m] = None\n"
            "from icaro.cli import main\n"
            f"sys.exit(main({command + ['--out' if command[0] == 'validate' else '--json', str(tmp_path / 'o')]!r}))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "pip install 'icaro[validation]'" in lines[0] and "Traceback" not in proc.stderr
    assert not (tmp_path / "o").exists()


def test_params_bodies_is_read_only(params):
    with pytest.raises(TypeError):
        params.bodies["link2"] = params.body("link1")  # type: ignore[index]
    changed = params.with_body("link2", mass=12.0)
    assert changed.body("link2").mass == 12.0 and params.body("link2").mass == 11.12


def test_mass_matrix_is_blocked_like_inverse_dynamics(params):
    from tests.helpers import random_states

    qa = random_states(params, 300_000, seed=3)[0]
    tracemalloc.start()
    M = paper.mass_matrix(params, qa)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    # The output is 21.6 MB; unblocked, the temporaries took about 1.1 kB per sample (330 MB here).
    assert peak < M.nbytes + 64 * 2**20
    np.testing.assert_allclose(M[:5], paper.mass_matrix(params, qa[:5]), rtol=1e-15, atol=0)


@pytest.mark.parametrize("bad", [[1j, 0.0, 0.0], None, "abc", [[1, 2], [3]]])
def test_complex_none_or_ragged_inputs_are_input_errors(params, bad):
    home = params.workspace_center + params.c
    z = np.zeros(3)
    calls = [
        lambda: paper.inverse_dynamics(params, bad, z, z),
        lambda: paper.inverse_dynamics(params, home, bad, z),
        lambda: paper.inverse_dynamics(params, home, z, bad),
        lambda: paper.inverse_dynamics(params, np.tile(home, (2, 1)), bad, np.zeros((2, 3))),
        lambda: paper.mass_matrix(params, bad),
        lambda: paper.kinetic_energy(params, home, bad),
        lambda: paper.potential_energy(params, bad),
    ]
    for call in calls:
        with pytest.raises(icaro.InputError):
            call()


# --- 3. the repository stands on its own ------------------------------------------------------------


def test_nothing_in_the_repository_points_outside_it():
    files = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True, check=True).stdout.split()
    offenders = []
    for name in files:
        path = REPO / name
        if name.startswith(".ci/") or not path.is_file():
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        for needle in ("../" + "shared", "MODEL" + ".md"):  # spelt in two parts: this file must pass too
            if needle in text:
                offenders.append(f"{name}: {needle}")
    assert offenders == []
    assert (REPO / "docs" / "model.md").is_file()


def test_a_built_package_carries_the_cases(tmp_path):
    """``pip install .`` (not editable): the wheel holds a copy of validation/*.toml, and an installed
    copy run from an unrelated folder finds them."""
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path / "w"), str(REPO)],
                          capture_output=True, text=True, timeout=600)
    if proc.returncode != 0 and "No matching distribution" in proc.stderr:
        pytest.skip("no build backend available offline")
    assert proc.returncode == 0, proc.stderr
    (wheel,) = (tmp_path / "w").glob("icaro-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    shipped = sorted(n.rsplit("/", 1)[1] for n in names if n.startswith("icaro/data/cases/"))
    assert shipped == sorted(p.name for p in (REPO / "validation").glob("*.toml"))
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    code = ("import sys; sys.path.insert(0, sys.argv[1])\n"
            "import icaro; assert icaro.__file__.startswith(sys.argv[1]), icaro.__file__\n"
            "from icaro.validation.cases import default_cases_dir, load_cases\n"
            "print(default_cases_dir(), len(load_cases(None)))\n")
    run = subprocess.run([sys.executable, "-c", code, str(site)], cwd=elsewhere, capture_output=True, text=True,
                         env={**os.environ, "PYTHONPATH": ""}, timeout=120)
    assert run.returncode == 0, run.stderr
    folder, count = run.stdout.split()
    assert folder.startswith(str(site)) and int(count) == len(shipped)
