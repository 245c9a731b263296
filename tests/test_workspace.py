"""``icaro workspace``: the command end to end, bad input, resume after a kill (the same bytes),
a real two-worker Dask cluster (the same bytes), the cross-check gate failing on a broken engine,
the payload against a closed form, the sampling."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from icaro.cli import main
from icaro.multibody.description import load_description
from icaro.multibody.mechanism import build_mechanism

ROOT = Path(__file__).resolve().parents[1]
FIVE_BAR = ROOT / "robots" / "five_bar_3d.urdf"
SYM = ROOT / "robots" / "five_bar_sym.urdf"


def _bytes(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*.parquet"))}


def test_command_writes_the_dataset_summary_and_report(tmp_path, capsys):
    out = tmp_path / "ws"
    code = main(["workspace", str(FIVE_BAR), "--grid", "9", "--workers", "0", "--quiet", "--velocity", "0.5",
                 "--acceleration", "1", "--out", str(out)])
    assert code == 0, capsys.readouterr().err
    s = json.loads((out / "summary.json").read_text())
    assert s["counts"]["samples"] == 81 and s["sampling"]["kind"] == "grid"
    assert 0.5 < s["fractions"]["assembled"] <= 1
    assert s["agreement"]["passed"] and set(s["agreement"]["engines"]) == {"mujoco", "drake"}
    assert all(e["max_error"] < 1e-9 and e["compared"] > 30 for e in s["agreement"]["engines"].values())
    assert s["speed"]["samples_per_second_per_worker"] > 0
    worst = s["worst_motor_force"][0]
    assert worst["bound"] >= abs(worst["static"])
    import pandas as pd

    data = pd.read_parquet(out / "dataset")
    assert len(data) == 81 and list(data["sample"]) == list(range(81))
    home = data[data["status"] == 0]
    assert np.all(home["tau_m1_min_Nm"] <= home["tau_m1_Nm"]) and np.all(home["tau_m1_Nm"] <= home["tau_m1_max_Nm"])
    assert (out / "report.html").stat().st_size > 10000 and (out / "report.pdf").stat().st_size > 10000
    assert "plotly" in (out / "report.html").read_text()[:400000].lower()
    assert not (tmp_path / ".ws.icaro-workspace").exists()  # the work folder goes once the output is in place


@pytest.mark.parametrize("args, message", [
    (["--points", "10", "--grid", "3"], "--points and --grid"),
    (["--ranges", "e1=0:1"], "--ranges: 'e1' is not a motor"),
    (["--ranges", "m1=1:0"], "expected LO < HI"),
    (["--end", "nowhere"], "--end: 'nowhere'"),
    (["--map", "m1,m1"], "--map"),
    (["--payload", "nowhere:1"], "--payload: 'nowhere'"),
    (["--engines", "pinocchio,nope"], "nope"),
    (["--scheduler", "not an address"], "--scheduler"),
    (["--scheduler", "tcp://127.0.0.1:9", "--workers", "2"], "--workers"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, args, message):
    out = tmp_path / "ws"
    base = ["workspace", str(FIVE_BAR), "--grid", "3", "--quiet", "--out", str(out)]
    code = main(base + (args if "--workers" in args else ["--workers", "0"] + args))
    err = capsys.readouterr().err.strip()
    assert code == 2 and message in err and len(err.splitlines()) == 1, err
    assert not out.exists() and not (tmp_path / ".ws.icaro-workspace").exists()


def test_unreachable_scheduler_is_refused_before_any_work(tmp_path):
    out = tmp_path / "ws"
    start = time.perf_counter()
    r = subprocess.run([sys.executable, "-c", "import sys; from icaro.cli import main; sys.exit(main())", "workspace",
                        str(FIVE_BAR), "--scheduler", "tcp://127.0.0.1:9", "--out", str(out)],
                       capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=120)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "--scheduler tcp://127.0.0.1:9" in lines[0] and "Traceback" not in r.stderr
    assert not out.exists() and not (tmp_path / ".ws.icaro-workspace").exists()
    assert time.perf_counter() - start < 60


def test_a_foreign_work_folder_is_refused(tmp_path, capsys):
    work = tmp_path / ".ws.icaro-workspace"
    work.mkdir()
    (work / "notes.txt").write_text("mine")
    code = main(["workspace", str(FIVE_BAR), "--grid", "3", "--workers", "0", "--quiet", "--out", str(tmp_path / "ws")])
    assert code == 2 and "notes.txt" in capsys.readouterr().err
    assert (work / "notes.txt").read_text() == "mine"


def _cli(*args: str) -> list[str]:
    return [sys.executable, "-c", "import sys; from icaro.cli import main; sys.exit(main())", "workspace", *args]


def test_only_partitions_icaro_signed_are_ever_removed_from_the_work_folder(tmp_path, capsys):
    """Ownership by content: a file named like a partition that icaro did not write stays, whether the
    run's parameters change (the old partitions discarded) or the run ends (the folder removed)."""
    import pandas as pd

    from icaro.workspace.dataset import WorkFolder, is_icaros, partition_name, to_parquet_bytes

    out = tmp_path / "atlas"
    with WorkFolder(out, {"run": 1}) as w:
        w.write(partition_name("part", 0), to_parquet_bytes(pd.DataFrame({"x": [1.0, 2.0]})))
        mine, user = w.path / partition_name("part", 0), w.path / partition_name("part", 1)
    user.write_bytes(b"PAR1 a user's file of the same name")
    assert is_icaros(mine) and not is_icaros(user)
    with WorkFolder(out, {"run": 2}) as w:  # other parameters: icaro's partition discarded, the user's kept
        assert not mine.exists() and user.read_bytes().startswith(b"PAR1 a user's")
        w.remove()
    assert user.exists() and w.path.is_dir()  # the folder stays: it holds the user's file


def test_a_work_folder_icaro_did_not_make_is_never_removed(tmp_path):
    """An empty folder of the work folder's name that icaro did not make is used but kept at the end
    (only icaro's files go), and so is a .lock that is not the empty file an earlier icaro kept."""
    import pandas as pd

    from icaro.workspace.dataset import WorkFolder, partition_name, to_parquet_bytes

    out = tmp_path / "atlas"
    (tmp_path / ".atlas.icaro-workspace").mkdir()  # the user's
    with WorkFolder(out, {"run": 1}) as w:
        w.write(partition_name("part", 0), to_parquet_bytes(pd.DataFrame({"x": [1.0]})))
        w.remove()
    assert w.path.is_dir() and os.listdir(w.path) == []
    other = tmp_path / "other"
    with WorkFolder(other, {"run": 1}) as w:  # a work folder icaro made, a user's .lock put in it
        (w.path / ".lock").write_text("the user's notes")
        w.remove()
    assert os.listdir(w.path) == [".lock"] and (w.path / ".lock").read_text() == "the user's notes"


def test_the_work_folder_is_held_by_the_output_lock(tmp_path):
    """The work folder's lock is an output folder's (icaro._output.lock, beside it, removed after the
    run); a second run of the same output is refused meanwhile; missing parents are made; the lock file
    an earlier icaro kept inside a work folder does not make it foreign."""
    from icaro.errors import OutputError
    from icaro.workspace.dataset import WorkFolder

    parent = tmp_path / "new" / "sub"
    out, lock = parent / "atlas", parent / "..atlas.icaro-workspace.icaro-lock"
    with WorkFolder(out, {"run": 1}) as w:
        assert lock.is_file() and w.path.is_dir()
        with pytest.raises(OutputError, match="another icaro run is writing"):
            with WorkFolder(out, {"run": 1}):
                pass
        assert lock.is_file()
    assert not lock.exists() and sorted(p.name for p in parent.iterdir()) == [".atlas.icaro-workspace"]
    (w.path / ".lock").write_bytes(b"")  # what an earlier icaro left
    with WorkFolder(out, {"run": 1}) as w:
        w.remove()
    assert sorted(p.name for p in parent.iterdir()) == []


def test_resume_after_a_kill_gives_the_same_bytes(tmp_path):
    """A run killed (SIGKILL) once a few partitions are in, then run again, gives the dataset of an
    uninterrupted run byte for byte, every partition; the second run says it resumed."""
    common = [str(SYM), "--grid", "21", "--chunk", "15", "--workers", "0", "--quiet", "--no-reports"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    killed, whole = tmp_path / "killed", tmp_path / "whole"
    work = tmp_path / ".killed.icaro-workspace"
    proc = subprocess.Popen(_cli(*common, "--out", str(killed)), env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and len(list(work.glob("part-*.parquet"))) < 4:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    partial = sorted(p.name for p in work.glob("*.parquet"))
    assert 4 <= len(partial) and not killed.exists()
    r = subprocess.run(_cli(*common, "--out", str(killed)), env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and "resuming" in r.stdout, r.stdout + r.stderr
    r = subprocess.run(_cli(*common, "--out", str(whole)), env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and "resuming" not in r.stdout
    a, b = _bytes(killed), _bytes(whole)
    assert set(a) == set(b) and len([k for k in a if k.startswith("dataset/")]) == 30
    assert all(a[k] == b[k] for k in a)


def test_two_worker_local_cluster_gives_the_same_bytes(tmp_path, capsys):
    """And leaves the process's environment as it found it: Dask's nanny sets OPENBLAS_NUM_THREADS=1
    (and the like) in the process that starts its workers, which every later subprocess inherited
    (``icaro identify`` run by tests/test_readme_figures.py after this file gave other figures)."""
    common = [str(FIVE_BAR), "--grid", "12", "--chunk", "30", "--engines", "pinocchio", "--quiet", "--no-reports"]
    before = dict(os.environ)
    assert main(["workspace", *common, "--workers", "2", "--out", str(tmp_path / "dask")]) == 0
    after = dict(os.environ)
    changed = {k: (before.get(k), after.get(k)) for k in set(before) | set(after) if before.get(k) != after.get(k)}
    assert not changed, f"the local cluster left the environment changed: {changed}"
    assert main(["workspace", *common, "--workers", "0", "--out", str(tmp_path / "local")]) == 0
    s = json.loads((tmp_path / "dask" / "summary.json").read_text())
    assert s["speed"]["workers"] == 2 and len(s["speed"]["worker_seconds"]) == 2  # both workers computed
    assert s["agreement"]["engines"] == {}  # pinocchio alone: nothing cross-checked
    a, b = _bytes(tmp_path / "dask"), _bytes(tmp_path / "local")
    assert set(a) == set(b) and all(a[k] == b[k] for k in a)


def _problem(path: Path, engine: str = "pinocchio", description=None, **kw):
    from icaro.workspace.problem import default_end, make_problem

    d = description or load_description(path)
    m = build_mechanism(d)
    lo, hi = m.limits()
    return m, make_problem(m, engine=engine, end=kw.pop("end", default_end(d)), velocity=0.0, acceleration=0.0,
                           lower=lo[m.structure.motors], upper=hi[m.structure.motors])


def test_the_cross_check_fails_on_a_broken_engine():
    """mujoco given a distal link 1 % heavier: the agreement gate fails (and passes unbroken)."""
    import dataclasses

    from icaro.check.run import perturbed
    from icaro.workspace.evaluate import evaluate_chunk
    from icaro.workspace.run import _agreement

    m, p = _problem(FIVE_BAR)
    pts = np.array([[0.6, -0.5], [0.7, -0.6], [0.8, -0.7]])
    ref = evaluate_chunk(p, pts, 0)
    good = evaluate_chunk(p.for_engine("mujoco"), pts, 0)
    assert _agreement(p, ref, good, "mujoco", 1e-9).passed
    broken_m = dataclasses.replace(m, description=perturbed(m.description, "distal1", 1.01))
    broken = dataclasses.replace(p, mechanism=broken_m).for_engine("mujoco")
    a = _agreement(p, ref, evaluate_chunk(broken, pts, 0), "mujoco", 1e-9)
    assert not a.passed and a.max_error > 1e-4


def test_payload_against_the_closed_form():
    """A point mass at the five-bar's end-effector adds m g · dP/dq_i to motor i's static torque
    (the closed-form P of tests/test_workspace_loci.py, differentiated by central differences)."""
    from icaro.workspace.evaluate import evaluate_chunk
    from icaro.workspace.problem import with_payload

    from .test_workspace_loci import _generator, closed_form

    gen = _generator()
    d = load_description(SYM)
    mass = 0.7
    _, plain = _problem(SYM, description=d)
    _, loaded = _problem(SYM, description=with_payload(d, "hub", mass))
    pts = np.array([[0.5, -0.6], [0.9, -0.2], [0.3, -0.9]])
    extra = (evaluate_chunk(loaded, pts, 0)[["tau_m1_Nm", "tau_m2_Nm"]].to_numpy()
             - evaluate_chunk(plain, pts, 0)[["tau_m1_Nm", "tau_m2_Nm"]].to_numpy())
    h = 1e-6
    for i in range(2):
        dq = np.zeros(2)
        dq[i] = h
        dz = (closed_form(*(pts + dq).T, gen)["P"][:, 1] - closed_form(*(pts - dq).T, gen)["P"][:, 1]) / (2 * h)
        assert np.allclose(extra[:, i], mass * 9.81 * dz, rtol=1e-6, atol=1e-9)
    assert np.abs(extra).max() > 0.05


def test_sampling_chunks_are_the_whole_sequence():
    from icaro.workspace.sampling import Sampling

    lo, hi = np.array([0.0, -1.0, 2.0]), np.array([1.0, 1.0, 3.0])
    s = Sampling("sobol", 200, 0, lo, hi, ("--ranges",) * 3)
    whole = s.points(0, 200)
    assert np.array_equal(np.concatenate([s.points(0, 77), s.points(77, 123)]), whole)
    assert np.all(whole >= lo) and np.all(whole <= hi)
    g = Sampling("grid", 27, 3, lo, hi, ("--ranges",) * 3).points(0, 27)
    assert np.array_equal(g[1], [0.0, -1.0, 2.5]) and np.array_equal(g[-1], hi)


def test_close_or_none_agrees_with_close_and_gives_up_beyond_reach():
    from icaro.multibody import closed_chain as cc
    from icaro.multibody.mechanism import tree_model

    m = build_mechanism(load_description(FIVE_BAR))
    tree, s = tree_model(m), m.structure
    q_c = m.home[s.coordinates] + np.array([0.05, -0.04])
    q, J, err = cc.close(tree, s, m.home, q_c)
    got = cc.close_or_none(tree, s, m.home, q_c)
    assert got is not None and np.allclose(got[0], q, atol=1e-12) and got[2] < cc.ASSEMBLY_TOLERANCE
    far = m.home[s.coordinates] + np.array([1.5, -1.5])  # the legs cannot reach each other there
    with pytest.raises(Exception):
        cc.close(tree, s, m.home, far)
    assert cc.close_or_none(tree, s, m.home, far) is None


def test_a_scheduler_address_runs_the_same_dataset(tmp_path):
    """A Dask scheduler and one worker started as ``dask scheduler`` / ``dask worker`` would be, the
    run sent there with --scheduler: the same bytes as in this process."""
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    address = f"tcp://127.0.0.1:{port}"
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", str(port), "--no-dashboard"], env=env, stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL)
    worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                               "--no-dashboard"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        common = [str(FIVE_BAR), "--grid", "8", "--chunk", "20", "--engines", "pinocchio", "--quiet", "--no-reports"]
        deadline = time.time() + 60
        while True:  # the scheduler takes a moment to listen
            r = subprocess.run(_cli(*common, "--scheduler", address, "--out", str(tmp_path / "remote")), env=env,
                               capture_output=True, text=True, timeout=300)
            if r.returncode != 2 or time.time() > deadline:
                break
            time.sleep(1)
        assert r.returncode == 0, r.stdout + r.stderr
        assert main(["workspace", *common, "--workers", "0", "--out", str(tmp_path / "local")]) == 0
        s = json.loads((tmp_path / "remote" / "summary.json").read_text())
        assert s["speed"]["runner"] == f"Dask cluster at {address}" and s["speed"]["workers"] == 1
        a, b = _bytes(tmp_path / "remote"), _bytes(tmp_path / "local")
        assert set(a) == set(b) and all(a[k] == b[k] for k in a)
    finally:
        for proc in (worker, scheduler):
            proc.terminate()
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()


def test_the_workspace_bench_records_its_figures_and_machine(tmp_path, monkeypatch, capsys):
    """tools/workspace_bench.py's run (make workspace-bench), its measurements stubbed: the figures
    and the machine (with Pinocchio's version) land in the JSON file, signed."""
    from icaro.workspace import bench

    rates = {"five_bar": {"static": {"samples_per_second": 1000.0}}}
    monkeypatch.setattr(bench, "per_worker_rates", lambda samples: rates)
    monkeypatch.setattr(bench, "cluster_figures", lambda samples, tasks: {"overhead_ms_per_task": 2.0})
    out = tmp_path / "bench.json"
    assert bench.run(bench.WorkspaceBenchOptions(json=out, million=0)) == 0
    data = json.loads(out.read_text())
    assert data["written_by"] == "icaro workspace bench" and data["rates"] == rates and "million" not in data
    assert set(data["machine"]["versions"]) == {"pinocchio"} and data["projection"]["robot"] == "five_bar"
    assert f"figures in {out}" in capsys.readouterr().out


@pytest.mark.parametrize("kind", ["sobol", "grid"])
def test_points_at_any_indices_are_the_sequences_own(kind):
    """Sampling.points_at (one generator, in order, in blocks: what a run's chunks and cross-checks
    are made from) gives bitwise the samples points(start, count) gives, for consecutive and for
    scattered indices."""
    from icaro.workspace.sampling import Sampling

    s = Sampling(kind, 30000 if kind == "sobol" else 31 ** 3, 31, np.array([-1.0, 0.0, 2.0]), np.array([1.0, 3.0, 5.0]),
                 ())
    whole = np.concatenate([s.points(k, min(4000, s.count - k)) for k in range(0, s.count, 4000)])
    assert np.array_equal(s.points_at(np.arange(s.count), block=1024), whole)
    some = np.sort(np.random.default_rng(3).choice(s.count, 500, replace=False))
    assert np.array_equal(s.points_at(some, block=700), whole[some])
