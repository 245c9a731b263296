"""``icaro workspace``'s speed and scale, measured, printed and written as JSON (``make
workspace-bench``; ``python tools/workspace_bench.py --json FILE``, :func:`run`). Figures, not gates:

1. **Samples per second per worker** (one process, no Dask): :func:`~.evaluate.evaluate_chunk` on
   ``rate_samples`` Sobol samples over the motors' limits, static forces only and with the force
   bounds (``--velocity 0.5 --acceleration 1``), on I.Ca.Ro. (``urdf/icaro.urdf``, its gravity), the
   five-bar ``robots/five_bar_3d``, the leg ``robots/leg`` (15 joints) and the Delta ``robots/delta``
   (27 joints, the largest test robot).
2. **Speed-up from one to two workers**: the same ``speedup_samples`` five-bar samples by a local
   cluster of one worker process, then of two (the wall time of the tasks, the cluster's start
   excluded).
3. **The scheduler's overhead per task**: ``overhead_tasks`` tasks that do nothing on the
   two-worker cluster, wall time per task; with the per-sample cost t and a chunk of C samples a
   task is C t of work, so a scheduler keeps at most C t / overhead workers busy.
4. **1e6 five-bar samples on this machine**: the command itself (a two-worker local cluster, the
   cross-check of 1 % included, ``--no-reports``), in a child process: wall time, the peak resident
   memory of the command and its workers together (sampled every 0.2 s), the dataset's size on disk.
5. **The projection to 6.4e7 samples** (a six-motor leg, 20 points per motor) from the measured
   per-worker rate of the slowest robot: CPU-hours, and hours on W workers when the scheduler is not
   the limit (W below the bound of 3).
"""

from __future__ import annotations

import dataclasses
import json
import os
import sys
import tempfile
import threading
import time
from pathlib import Path

from ..multibody.registry import REFERENCE_ENGINE

JSON_SIGNATURE = '"written_by": "icaro workspace bench"'
ROOT = Path(__file__).resolve().parents[2]
ICARO_GRAVITY = (-5.663806141,) * 3
ROBOTS = {"icaro": ("urdf/icaro.urdf", "platform", ICARO_GRAVITY), "five_bar": ("robots/five_bar_3d.urdf", None, None),
          "leg": ("robots/leg.urdf", "sole", None), "delta": ("robots/delta.urdf", None, None)}


def _problem(name: str, velocity: float = 0.0, acceleration: float = 0.0):
    from ..multibody.description import DEFAULT_GRAVITY, load_description
    from ..multibody.mechanism import build_mechanism, tree_model
    from .problem import default_end, make_problem
    from .sampling import motor_ranges

    path, end, gravity = ROBOTS[name]
    d = load_description(ROOT / path, gravity=DEFAULT_GRAVITY if gravity is None else gravity)
    m = build_mechanism(d)
    lo, hi, src = motor_ranges(m, tree_model(d), {})
    p = make_problem(m, engine=REFERENCE_ENGINE, end=end or default_end(d), velocity=velocity, acceleration=acceleration,
                     lower=lo, upper=hi)
    return m, p, lo, hi, src


def per_worker_rates(samples: int) -> dict:
    from .evaluate import evaluate_chunk
    from .sampling import Sampling

    out = {}
    for name in ROBOTS:
        row = {}
        for label, (v, a) in (("static", (0.0, 0.0)), ("bounds", (0.5, 1.0))):
            m, p, lo, hi, src = _problem(name, v, a)
            s = Sampling("sobol", samples, 0, lo, hi, src)
            pts = s.points(0, samples)
            evaluate_chunk(p, pts[:5], 0)  # the engine's models loaded first
            start = time.perf_counter()
            frame = evaluate_chunk(p, pts, 0)
            dt = time.perf_counter() - start
            row[label] = {"samples_per_second": samples / dt, "us_per_sample": dt / samples * 1e6,
                          "assembled": float((frame["status"] == 0).mean())}
        row["joints"] = m.nv
        row["motors"] = len(m.motor_names)
        out[name] = row
        print(f"{name:9s} {m.nv:2d} joints: {row['static']['samples_per_second']:7.0f} samples/s static, "
              f"{row['bounds']['samples_per_second']:7.0f} with bounds (per worker)", flush=True)
    return out


def _warm(problem, points) -> None:
    from .evaluate import evaluate_chunk

    evaluate_chunk(problem, points, 0)


def _noop(x: int) -> int:
    return x


def cluster_figures(samples: int, tasks: int) -> dict:
    from distributed import wait

    from .cluster import Runner, local_cluster
    from .dataset import WorkFolder
    from .run import run_workspace
    from .sampling import Sampling

    m, p, lo, hi, src = _problem("five_bar")
    s = Sampling("sobol", samples, 0, lo, hi, src)
    out: dict = {"samples": samples}
    for n in (1, 2):
        with local_cluster(n) as client:
            with tempfile.TemporaryDirectory() as tmp:
                with WorkFolder(Path(tmp) / "out", {"bench": n}) as work:
                    client.run(_warm, p, s.points(0, 2))  # every worker loads the engine's models first
                    result = run_workspace(p, s, [], Runner(client, f"{n} workers"), work, chunk=500, progress=False)
            out[f"wall_seconds_{n}"] = result.timing["wall_seconds"]
            out[f"cpu_seconds_{n}"] = result.timing["task_cpu_seconds"]["part"]
            out[f"load_average_{n}"] = os.getloadavg()[0]
            if n == 2:
                futures = client.map(_noop, range(10), pure=False)
                wait(futures)
                start = time.perf_counter()
                futures = client.map(_noop, range(tasks), pure=False)
                wait(futures)
                out["overhead_ms_per_task"] = (time.perf_counter() - start) / tasks * 1e3
    out["speedup"] = out["wall_seconds_1"] / out["wall_seconds_2"]
    print(f"five-bar, {samples} samples: {out['wall_seconds_1']:.1f} s on 1 worker, {out['wall_seconds_2']:.1f} s on 2 "
          f"(speed-up {out['speedup']:.2f}; load average {out['load_average_1']:.1f} and {out['load_average_2']:.1f} on "
          f"{os.cpu_count()} cores); tasks' CPU time {out['cpu_seconds_1']:.1f} s and {out['cpu_seconds_2']:.1f} s; "
          f"scheduler overhead {out['overhead_ms_per_task']:.2f} ms per task", flush=True)
    return out


def million(samples: int) -> dict:
    import subprocess

    import psutil

    peak = {"rss": 0}
    stop = threading.Event()

    def sample() -> None:
        me = psutil.Process(proc.pid)
        while not stop.is_set():
            total = 0
            for child in [me] + me.children(recursive=True):
                try:
                    total += child.memory_info().rss
                except psutil.Error:
                    pass
            peak["rss"] = max(peak["rss"], total)
            stop.wait(0.2)

    with tempfile.TemporaryDirectory(dir=ROOT / "reports" if (ROOT / "reports").is_dir() else None) as tmp:
        out = Path(tmp) / "million"
        start = time.perf_counter()
        proc = subprocess.Popen([sys.executable, "-c", "import sys; from icaro.cli import main; sys.exit(main())",
                                 "workspace", str(ROOT / "robots" / "five_bar_3d.urdf"), "--points", str(samples),
                                 "--workers", "2", "--chunk", "2000", "--no-reports", "--quiet", "--out", str(out)],
                                stdout=subprocess.DEVNULL)
        watcher = threading.Thread(target=sample, daemon=True)
        watcher.start()
        code = proc.wait()
        wall = time.perf_counter() - start
        stop.set()
        watcher.join()
        summary = json.loads((out / "summary.json").read_text())
        size = sum(f.stat().st_size for f in (out / "dataset").glob("*.parquet"))
    res = {"samples": samples, "exit_code": code, "wall_seconds": wall, "peak_rss_bytes": peak["rss"],
           "dataset_bytes": size, "bytes_per_sample": size / samples, "summary_speed": summary["speed"],
           "fractions": summary["fractions"], "agreement": summary["agreement"]}
    print(f"five-bar, {samples:.0e} samples on 2 workers: {wall:.0f} s, peak memory {peak['rss'] / 2**30:.2f} GiB "
          f"(client + workers), dataset {size / 2**20:.1f} MiB on disk", flush=True)
    return res


def projection(rates: dict, cluster: dict, target: float = 6.4e7, chunk: int = 500) -> dict:
    slowest = min(rates, key=lambda k: rates[k]["static"]["samples_per_second"])
    rate = rates[slowest]["static"]["samples_per_second"]
    cpu_hours = target / rate / 3600
    task_seconds = chunk / rate
    max_workers = task_seconds / (cluster["overhead_ms_per_task"] / 1e3)
    res = {"target_samples": target, "robot": slowest, "samples_per_second_per_worker": rate, "cpu_hours": cpu_hours,
           "chunk": chunk, "task_seconds": task_seconds, "workers_before_the_scheduler_limits": max_workers,
           "hours_on": {str(w): cpu_hours / w for w in (16, 64, 256)}}
    print(f"projection: {target:.1e} samples at {rate:.0f} samples/s per worker ({slowest}) = {cpu_hours:.1f} CPU-hours; "
          f"chunks of {chunk} are {task_seconds:.2f} s of work, so the scheduler ({cluster['overhead_ms_per_task']:.2f} "
          f"ms per task) keeps about {max_workers:.0f} workers busy; "
          + ", ".join(f"{w} workers: {h:.2f} h" for w, h in res["hours_on"].items()), flush=True)
    return res


@dataclasses.dataclass(frozen=True)
class WorkspaceBenchOptions:
    """What :func:`run` measures: the samples of each figure (``million`` 0: skip the scale run) and
    where the figures go (``json``; None: printed only)."""

    json: Path | None = None
    rate_samples: int = 2000
    speedup_samples: int = 20000
    overhead_tasks: int = 2000
    million: int = 10**6


def run(options: WorkspaceBenchOptions) -> int:
    """Measure the figures of the module docstring, print them (and write them to ``options.json``)."""
    from .._machine import machine
    from ..multibody.registry import distributions

    if options.json:
        from .._output import check_output_file

        check_output_file(options.json, signature=JSON_SIGNATURE, flag="--json")
    result: dict = {"written_by": "icaro workspace bench", "machine": machine(distributions((REFERENCE_ENGINE,)))}
    result["rates"] = per_worker_rates(options.rate_samples)
    result["cluster"] = cluster_figures(options.speedup_samples, options.overhead_tasks)
    result["projection"] = projection(result["rates"], result["cluster"])
    if options.million:
        result["million"] = million(options.million)
    if options.json:
        from .._files import to_json
        from .._output import write_output_file

        write_output_file(options.json, to_json(result), signature=JSON_SIGNATURE, flag="--json")
        print(f"figures in {options.json}")
    return 0
