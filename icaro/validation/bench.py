"""``icaro bench``: how fast the paper's model is, against every multibody engine's constrained dynamics, in one run.

Every figure is measured in this process on the same harmonic trajectory (the motion law of
``validation/harmonic.toml``), as the median of repeated runs with their min and max, so the
ratios compare like with like on whatever machine runs it. Nothing here asserts a time: a shared
machine is noisy, and the benchmark prints and records, it does not judge.

Figures (keys of the JSON file; times in microseconds per sample unless said otherwise):

- ``paper_full_batch_us``, ``paper_no_coriolis_batch_us``, ``paper_diagonal_mass_batch_us``:
  :func:`icaro.paper.dynamics.inverse_dynamics` on a batch of ``--samples`` samples;
- ``paper_full_single_us``: the same on one sample per call (a 1 kHz control loop's call);
- ``<engine>_us`` for every engine run (``engines``; default every installed one):
  ``icaro.icaro_robot.engine(name).inverse_dynamics`` on ``pinocchio_samples`` of the trajectory's
  samples (evenly spaced along the harmonic case), after one untimed call that builds the model;
- ``<engine>_ratio_batch``, ``<engine>_ratio_single``: that engine per sample over the paper model
  per sample; ``ratio_batch``, ``ratio_single``: the same for Pinocchio, the reference;
- ``seconds_1e6``, ``peak_mib_1e6``: wall time and peak memory (tracemalloc, the allocations made
  during the call: outputs and temporaries) of the full model on 1 000 000 samples;
- ``agreement_max_rel``: per axis, max |τ_engine − τ_paper| / max |τ_paper| over ``agreement_samples``
  random states (p uniform in the workspace cube, |q̇_a| ≤ 0.6 m/s, |q̈_a| ≤ 4 m/s²; seed fixed);
  ``round_trip_max_abs``: max |q̈_a − q̈_a'| (m/s²) where q̈_a' is the engine's forward dynamics of
  the paper model's τ on the same states (both of the reference engine; ``<engine>_agreement_max_rel``
  and ``<engine>_round_trip_max_abs`` of every engine);
- ``validate_seconds``: wall time of ``icaro validate`` on every case, run as a separate process
  (``--no-validate`` skips it);
- ``machine``: what the times were measured on (:func:`icaro._machine.machine`): ``cpus``, ``processor``,
  ``cpu_model`` (``/proc/cpuinfo``'s model name, where there is one), ``python``, ``numpy``,
  ``versions`` of the engines run, and ``load_average`` (the 1-minute load at the start and at
  the end of these measurements: how shared the machine was).

``icaro bench`` adds, in the same run, the control loop's cost (``control``, :mod:`icaro.control.bench`)
and the generated C's figures (``codegen_single_us``, ``codegen_batch_us``,
``codegen_binding_single_us``, ``codegen_flops``, ...: :mod:`icaro.codegen.bench`; or
``codegen_skipped`` with the reason, without the extra codegen or a C compiler).
"""

from __future__ import annotations

import functools
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..paper import dynamics as paper_dynamics
from . import metrics, trajectories
from .._machine import load_average, machine
from .._numbers import fmt_bytes
from .._resources import available_memory
from .._timing import put_timing, range_cell, timing_stats
from ..errors import InputError
from ..params import Params
from ..multibody.registry import REFERENCE_ENGINE, distributions, display_name


BYTES_PER_SAMPLE = 512
"""Memory a batch sample of the benchmark costs: its trajectory (10 floats) and the paper model's
four force arrays, about 180 B as measured (105 MiB for 1e6 samples), taken almost three times over."""

JSON_SIGNATURE = '"written_by": "icaro bench"'
"""What opens every JSON file ``icaro bench --json`` writes (and lets it replace one it wrote)."""


def _time_per_sample(fn: Callable[[], object], n_samples: int, repeats: int) -> dict[str, float]:
    """Median, min and max over ``repeats`` runs of ``fn`` of its wall time per sample, µs."""
    fn()  # warm-up: imports, caches, page faults
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        runs.append((time.perf_counter() - t0) / n_samples * 1e6)
    return timing_stats(runs)


def harmonic_trajectory(params: Params, samples: int) -> trajectories.Trajectory:
    """The motion of ``validation/harmonic.toml`` resampled at ``samples`` instants over its duration."""
    from .cases import load_cases

    (case,) = load_cases(["harmonic"])
    return case.trajectory(params, samples=samples)


def run(params: Params, *, samples: int = 100_000, repeats: int = 7, pinocchio_samples: int = 500,
        big_samples: int = 1_000_000, agreement_samples: int = 1000, validate: bool = True,
        engines: Sequence[str] | None = None, progress: Callable[[str], None] = lambda s: None) -> dict:
    """Measure every figure of the module docstring; returns them as a dict (see the JSON keys).

    ``big_samples`` is the size of the large batch behind ``seconds_1e6`` and ``peak_mib_1e6``
    (1 000 000 unless a test asks for less; the JSON records it as ``big_samples``).
    ``pinocchio_samples``: the samples of the harmonic case given to each engine. ``engines``: as
    :func:`icaro.validation.engines.resolve_engines` (default every installed one; the reference
    always runs).
    """
    from .. import icaro_robot  # only the benchmark needs the models in one process
    from .engines import resolve_engines

    names = resolve_engines(engines)

    if min(samples, pinocchio_samples, repeats, big_samples) < 2:
        raise InputError("--samples, --pinocchio-samples, --big-samples and --repeats: expected integers >= 2")
    largest = max(samples, big_samples)
    available = available_memory()
    if largest * BYTES_PER_SAMPLE > 0.6 * available:
        raise InputError(f"--samples / --big-samples: {largest} samples need about {fmt_bytes(largest * BYTES_PER_SAMPLE)}, "
                         f"and {fmt_bytes(available)} is available; ask for fewer")
    traj = harmonic_trajectory(params, samples)
    qa, qda, qdda = traj.qa, traj.qda, traj.qdda
    out: dict = {"samples": samples, "repeats": repeats}
    load_start = load_average()
    for variant in paper_dynamics.VARIANTS:
        progress(f"paper model, {variant}, batch of {samples}")
        s = _time_per_sample(lambda: paper_dynamics.inverse_dynamics(params, qa, qda, qdda, variant=variant),
                             samples, repeats)
        put_timing(out, f"paper_{variant}_batch_us", s)

    n_single = min(samples, 2000)
    rows = [(qa[k], qda[k], qdda[k]) for k in range(n_single)]

    def single_loop():
        for a, ad, add in rows:
            paper_dynamics.inverse_dynamics(params, a, ad, add)

    progress(f"paper model, full, one sample per call x {n_single}")
    s = _time_per_sample(single_loop, n_single, repeats)
    put_timing(out, "paper_full_single_us", s)
    out["single_calls"] = n_single

    n_pin = min(samples, pinocchio_samples)
    idx = np.linspace(0, samples - 1, n_pin).round().astype(int)
    out["engines"] = list(names)
    out["pinocchio_samples"] = n_pin
    for name in names:
        eng = icaro_robot.engine(name)
        progress(f"{name}, {n_pin} samples")
        eng.inverse_dynamics(params, qa[:1], qda[:1], qdda[:1])  # builds and caches the model: not timed
        s = _time_per_sample(lambda: eng.inverse_dynamics(params, qa[idx], qda[idx], qdda[idx]),
                             n_pin, max(3, repeats // 2))
        put_timing(out, f"{name}_us", s)
        out[f"{name}_ratio_batch"] = out[f"{name}_us"] / out["paper_full_batch_us"]
        out[f"{name}_ratio_single"] = out[f"{name}_us"] / out["paper_full_single_us"]
    out["ratio_batch"] = out[f"{REFERENCE_ENGINE}_ratio_batch"]
    out["ratio_single"] = out[f"{REFERENCE_ENGINE}_ratio_single"]

    progress(f"paper model, full, {big_samples} samples")
    out["big_samples"] = big_samples
    big = harmonic_trajectory(params, big_samples)
    runs = []
    for _ in range(3):
        t0 = time.perf_counter()
        paper_dynamics.inverse_dynamics(params, big.qa, big.qda, big.qdda)
        runs.append(time.perf_counter() - t0)
    put_timing(out, "seconds_1e6", timing_stats(runs))
    tracemalloc.start()
    base = tracemalloc.get_traced_memory()[0]
    paper_dynamics.inverse_dynamics(params, big.qa, big.qda, big.qdda)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    out["peak_mib_1e6"] = (peak - base) / 2**20
    out["input_mib_1e6"] = (big.qa.nbytes + big.qda.nbytes + big.qdda.nbytes) / 2**20
    del big

    progress(f"agreement with the engines, {agreement_samples} random states")
    rng = np.random.default_rng(20130185)
    lo, hi = params.workspace_bounds
    ra = rng.uniform(lo, hi, (agreement_samples, 3)) + params.c
    rd, rdd = rng.uniform(-0.6, 0.6, (agreement_samples, 3)), rng.uniform(-4.0, 4.0, (agreement_samples, 3))
    tau_paper = paper_dynamics.inverse_dynamics(params, ra, rd, rdd).total
    out["agreement_samples"] = agreement_samples
    for name in names:
        eng = icaro_robot.engine(name)
        tau_engine = eng.inverse_dynamics(params, ra, rd, rdd)
        # eq. 48 with the paper model as the reference: max_t |τ_e − τ_p| / max_t |τ_p| per axis
        out[f"{name}_agreement_max_rel"] = np.max(metrics.eq48_error(tau_paper, tau_engine), axis=0).tolist()
        back = eng.forward_dynamics(params, ra, rd, tau_paper)
        out[f"{name}_round_trip_max_abs"] = float(np.max(np.abs(back - rdd)))
    out["agreement_max_rel"] = out[f"{REFERENCE_ENGINE}_agreement_max_rel"]
    out["round_trip_max_abs"] = out[f"{REFERENCE_ENGINE}_round_trip_max_abs"]

    if validate:
        progress("icaro validate, every case (separate process)")
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            proc = subprocess.run([sys.executable, "-m", "icaro.cli", "validate", "--out", str(Path(tmp) / "r")],
                                  capture_output=True, text=True)
            out["validate_seconds"] = time.perf_counter() - t0
            out["validate_exit_code"] = proc.returncode
    out["machine"] = machine(distributions(names), load_start)
    return out


def format_table(r: dict) -> str:
    """The figures as a Markdown table (what the README's Performance section shows)."""
    rng = functools.partial(range_cell, r)
    lines = [
        "| measurement | median | min – max |",
        "|---|---|---|",
    ]
    for variant in paper_dynamics.VARIANTS:
        k = f"paper_{variant}_batch_us"
        lines.append(f"| paper model, {variant}, batch of {r['samples']} (µs/sample) | {r[k]:.3g} | {rng(k)} |")
    lines.append(f"| paper model, full, one sample per call (µs/call) | {r['paper_full_single_us']:.3g} | "
                 f"{rng('paper_full_single_us')} |")
    for name in r.get("engines", [REFERENCE_ENGINE]):
        who = display_name(name)
        lines.append(f"| {who} constrained inverse dynamics, {r['pinocchio_samples']} samples of the harmonic "
                     f"(µs/sample) | {r[name + '_us']:.4g} | {rng(name + '_us')} |")
        lines.append(f"| ratio {who} / paper model, batch | {r[name + '_ratio_batch']:.0f} | |")
        lines.append(f"| ratio {who} / paper model, single sample | {r[name + '_ratio_single']:.1f} | |")
    lines.append(f"| paper model, full, {r['big_samples']} samples (s) | {r['seconds_1e6']:.3g} | {rng('seconds_1e6')} |")
    lines.append(f"| peak memory of those {r['big_samples']} samples (MiB; inputs {r['input_mib_1e6']:.0f} MiB) | "
                 f"{r['peak_mib_1e6']:.0f} | |")
    for name in r.get("engines", [REFERENCE_ENGINE]):
        lines.append(f"| largest disagreement of {display_name(name)} with the paper model, {r['agreement_samples']} random "
                     f"states (of max |τ|, axes 1/2/3) | "
                     f"{' / '.join(f'{x:.2g}' for x in r[name + '_agreement_max_rel'])} | |")
        lines.append(f"| {display_name(name)} forward-dynamics round trip, max |q̈ error| (m/s²) | "
                     f"{r[name + '_round_trip_max_abs']:.2g} | |")
    if "validate_seconds" in r:
        lines.append(f"| `icaro validate`, every case, wall time (s; exit {r['validate_exit_code']}) | "
                     f"{r['validate_seconds']:.1f} | |")
    return "\n".join(lines)
