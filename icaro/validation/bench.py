"""``icaro bench``: how fast the paper's model is, against Pinocchio's constrained dynamics, in one run.

Every figure is measured in this process on the same harmonic trajectory (the motion law of
``validation/harmonic.toml``), as the median of repeated runs with their min and max, so the
ratios compare like with like on whatever machine runs it. Nothing here asserts a time: a shared
machine is noisy, and the benchmark prints and records, it does not judge.

Figures (keys of the JSON file; times in microseconds per sample unless said otherwise):

- ``paper_full_batch_us``, ``paper_no_coriolis_batch_us``, ``paper_diagonal_mass_batch_us``:
  :func:`icaro.paper_dynamics.inverse_dynamics` on a batch of ``--samples`` samples;
- ``paper_full_single_us``: the same on one sample per call (a 1 kHz control loop's call);
- ``pinocchio_us``: :func:`icaro.pinocchio_engine.inverse_dynamics` on ``pinocchio_samples`` of
  the trajectory's samples (evenly spaced: the Newton closure warm-starts from the previous one);
- ``ratio_batch``, ``ratio_single``: Pinocchio per sample over the paper model per sample;
- ``seconds_1e6``, ``peak_mib_1e6``: wall time and peak memory (tracemalloc, the allocations made
  during the call: outputs and temporaries) of the full model on 1 000 000 samples;
- ``agreement_max_rel``: per axis, max |τ_engine − τ_paper| / max |τ_paper| over ``agreement_samples``
  random states (p uniform in the workspace cube, |q̇_a| ≤ 0.6 m/s, |q̈_a| ≤ 4 m/s²; seed fixed);
  ``round_trip_max_abs``: max |q̈_a − q̈_a'| (m/s²) where q̈_a' is the engine's forward dynamics of
  the paper model's τ on the same states. The headline result, printed where users read it;
- ``validate_seconds``: wall time of ``icaro validate`` on every case, run as a separate process
  (``--no-validate`` skips it).
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path
from typing import Callable

import numpy as np

from ..paper import dynamics as paper_dynamics
from . import trajectories
from .._files import write_atomic
from ..errors import InputError
from ..params import Params


JSON_SIGNATURE = '"written_by": "icaro bench"'
"""What opens every JSON file ``icaro bench --json`` writes (and lets it replace one it wrote)."""


def _stats(samples: list[float]) -> dict[str, float]:
    return {"median": statistics.median(samples), "min": min(samples), "max": max(samples)}


def _time_per_sample(fn: Callable[[], object], n_samples: int, repeats: int) -> dict[str, float]:
    """Median, min and max over ``repeats`` runs of ``fn`` of its wall time per sample, µs."""
    fn()  # warm-up: imports, caches, page faults
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        runs.append((time.perf_counter() - t0) / n_samples * 1e6)
    return _stats(runs)


def harmonic_trajectory(params: Params, samples: int) -> trajectories.Trajectory:
    """The motion of ``validation/harmonic.toml`` resampled at ``samples`` instants over its duration."""
    from .cases import load_cases

    (case,) = load_cases(["harmonic"])
    return case.trajectory(params, samples=samples)


def run(params: Params, *, samples: int = 100_000, repeats: int = 7, pinocchio_samples: int = 500,
        big_samples: int = 1_000_000, agreement_samples: int = 1000, validate: bool = True,
        progress: Callable[[str], None] = lambda s: None) -> dict:
    """Measure every figure of the module docstring; returns them as a dict (see the JSON keys).

    ``big_samples`` is the size of the large batch behind ``seconds_1e6`` and ``peak_mib_1e6``
    (1 000 000 unless a test asks for less; the JSON records it as ``big_samples``).
    """
    from ..multibody import pinocchio as pinocchio_engine  # only the benchmark needs both models in one process

    if min(samples, pinocchio_samples, repeats, big_samples) < 2:
        raise InputError("--samples, --pinocchio-samples, --big-samples and --repeats: expected integers >= 2")
    traj = harmonic_trajectory(params, samples)
    qa, qda, qdda = traj.qa, traj.qda, traj.qdda
    out: dict = {"samples": samples, "repeats": repeats}
    for variant in paper_dynamics.VARIANTS:
        progress(f"paper model, {variant}, batch of {samples}")
        s = _time_per_sample(lambda: paper_dynamics.inverse_dynamics(params, qa, qda, qdda, variant=variant),
                             samples, repeats)
        out[f"paper_{variant}_batch_us"] = s["median"]
        out[f"paper_{variant}_batch_us_range"] = [s["min"], s["max"]]

    n_single = min(samples, 2000)
    rows = [(qa[k], qda[k], qdda[k]) for k in range(n_single)]

    def single_loop():
        for a, ad, add in rows:
            paper_dynamics.inverse_dynamics(params, a, ad, add)

    progress(f"paper model, full, one sample per call x {n_single}")
    s = _time_per_sample(single_loop, n_single, repeats)
    out["paper_full_single_us"] = s["median"]
    out["paper_full_single_us_range"] = [s["min"], s["max"]]
    out["single_calls"] = n_single

    n_pin = min(samples, pinocchio_samples)
    idx = np.linspace(0, samples - 1, n_pin).round().astype(int)
    progress(f"Pinocchio, {n_pin} samples")
    s = _time_per_sample(lambda: pinocchio_engine.inverse_dynamics(params, qa[idx], qda[idx], qdda[idx]),
                         n_pin, max(3, repeats // 2))
    out["pinocchio_us"] = s["median"]
    out["pinocchio_us_range"] = [s["min"], s["max"]]
    out["pinocchio_samples"] = n_pin
    out["ratio_batch"] = out["pinocchio_us"] / out["paper_full_batch_us"]
    out["ratio_single"] = out["pinocchio_us"] / out["paper_full_single_us"]

    progress(f"paper model, full, {big_samples} samples")
    out["big_samples"] = big_samples
    big = harmonic_trajectory(params, big_samples)
    runs = []
    for _ in range(3):
        t0 = time.perf_counter()
        paper_dynamics.inverse_dynamics(params, big.qa, big.qda, big.qdda)
        runs.append(time.perf_counter() - t0)
    out["seconds_1e6"] = statistics.median(runs)
    out["seconds_1e6_range"] = [min(runs), max(runs)]
    tracemalloc.start()
    base = tracemalloc.get_traced_memory()[0]
    paper_dynamics.inverse_dynamics(params, big.qa, big.qda, big.qdda)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    out["peak_mib_1e6"] = (peak - base) / 2**20
    out["input_mib_1e6"] = (big.qa.nbytes + big.qda.nbytes + big.qdda.nbytes) / 2**20
    del big

    progress(f"agreement with the Pinocchio engine, {agreement_samples} random states")
    rng = np.random.default_rng(20130185)
    lo, hi = params.workspace_bounds
    ra = rng.uniform(lo, hi, (agreement_samples, 3)) + params.c
    rd, rdd = rng.uniform(-0.6, 0.6, (agreement_samples, 3)), rng.uniform(-4.0, 4.0, (agreement_samples, 3))
    tau_paper = paper_dynamics.inverse_dynamics(params, ra, rd, rdd).total
    tau_engine = pinocchio_engine.inverse_dynamics(params, ra, rd, rdd)
    out["agreement_samples"] = agreement_samples
    out["agreement_max_rel"] = (np.max(np.abs(tau_engine - tau_paper), axis=0) / np.max(np.abs(tau_paper), axis=0)).tolist()
    back = pinocchio_engine.forward_dynamics(params, ra, rd, tau_paper)
    out["round_trip_max_abs"] = float(np.max(np.abs(back - rdd)))

    if validate:
        progress("icaro validate, every case (separate process)")
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            proc = subprocess.run([sys.executable, "-m", "icaro.cli", "validate", "--out", str(Path(tmp) / "r")],
                                  capture_output=True, text=True)
            out["validate_seconds"] = time.perf_counter() - t0
            out["validate_exit_code"] = proc.returncode
    out["machine"] = {
        "cpus": os.cpu_count(),
        "processor": platform.processor() or platform.machine(),
        "python": platform.python_version(),
        "numpy": np.__version__,
    }
    return out


def format_table(r: dict) -> str:
    """The figures as a Markdown table (what the README's Performance section shows)."""
    def rng(key):
        lo, hi = r[key + "_range"]
        return f"{lo:.3g} – {hi:.3g}"

    lines = [
        "| measurement | median | min – max |",
        "|---|---|---|",
    ]
    for variant in paper_dynamics.VARIANTS:
        k = f"paper_{variant}_batch_us"
        lines.append(f"| paper model, {variant}, batch of {r['samples']} (µs/sample) | {r[k]:.3g} | {rng(k)} |")
    lines.append(f"| paper model, full, one sample per call (µs/call) | {r['paper_full_single_us']:.3g} | "
                 f"{rng('paper_full_single_us')} |")
    lines.append(f"| Pinocchio constrained inverse dynamics, {r['pinocchio_samples']} samples (µs/sample) | "
                 f"{r['pinocchio_us']:.4g} | {rng('pinocchio_us')} |")
    lines.append(f"| ratio Pinocchio / paper model, batch | {r['ratio_batch']:.0f} | |")
    lines.append(f"| ratio Pinocchio / paper model, single sample | {r['ratio_single']:.1f} | |")
    lines.append(f"| paper model, full, {r['big_samples']} samples (s) | {r['seconds_1e6']:.3g} | {rng('seconds_1e6')} |")
    lines.append(f"| peak memory of those {r['big_samples']} samples (MiB; inputs {r['input_mib_1e6']:.0f} MiB) | "
                 f"{r['peak_mib_1e6']:.0f} | |")
    lines.append(f"| largest disagreement with Pinocchio, {r['agreement_samples']} random states (of max |τ|, "
                 f"axes 1/2/3) | {' / '.join(f'{x:.2g}' for x in r['agreement_max_rel'])} | |")
    lines.append(f"| forward-dynamics round trip, max |q̈ error| (m/s²) | {r['round_trip_max_abs']:.2g} | |")
    if "validate_seconds" in r:
        lines.append(f"| `icaro validate`, every case, wall time (s; exit {r['validate_exit_code']}) | "
                     f"{r['validate_seconds']:.1f} | |")
    return "\n".join(lines)
